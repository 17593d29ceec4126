//! Conversions between the bond structs of [`crate::bonds`] and their ROS mirrors.

use super::{msg, std_msgs};
use crate::bonds;

impl From<bonds::MotorState> for msg::MotorState {
    fn from(b: bonds::MotorState) -> Self {
        Self {
            header: std_msgs::Header::stamped(b.stamp_ns, ""),
            voltage_v: b.voltage_v,
            current_a: b.current_a,
            motor_speed_radps: b.motor_speed_radps,
            motor_torque_nm: b.motor_torque_nm,
            electrical_power_w: b.electrical_power_w,
            drive_power_w: b.drive_power_w,
            crank_angle_rad: b.crank_angle_rad,
            crank_rate_radps: b.crank_rate_radps,
            energy_in_j: b.energy_in_j,
            resistive_loss_j: b.resistive_loss_j,
            friction_loss_j: b.friction_loss_j,
            stored_energy_j: b.stored_energy_j,
            flap_work_j: b.flap_work_j,
        }
    }
}

impl From<&msg::MotorState> for bonds::MotorState {
    fn from(m: &msg::MotorState) -> Self {
        Self {
            stamp_ns: m.header.stamp_ns(),
            voltage_v: m.voltage_v,
            current_a: m.current_a,
            motor_speed_radps: m.motor_speed_radps,
            motor_torque_nm: m.motor_torque_nm,
            electrical_power_w: m.electrical_power_w,
            drive_power_w: m.drive_power_w,
            crank_angle_rad: m.crank_angle_rad,
            crank_rate_radps: m.crank_rate_radps,
            energy_in_j: m.energy_in_j,
            resistive_loss_j: m.resistive_loss_j,
            friction_loss_j: m.friction_loss_j,
            stored_energy_j: m.stored_energy_j,
            flap_work_j: m.flap_work_j,
        }
    }
}

impl From<bonds::WingState> for msg::WingState {
    fn from(b: bonds::WingState) -> Self {
        Self {
            header: std_msgs::Header::stamped(b.stamp_ns, ""),
            alpha_rad: b.alpha_rad,
            twist_rad: b.twist_rad,
            alpha_tip_rad: b.alpha_tip_rad,
            twist_tip_rad: b.twist_tip_rad,
            flap_power_w: b.flap_power_w,
            modal_rad: b.modal_rad,
            modal_rate_radps: b.modal_rate_radps,
            torsion_energy_j: b.torsion_energy_j,
            torsion_damping_loss_j: b.torsion_damping_loss_j,
            torsion_aero_work_j: b.torsion_aero_work_j,
        }
    }
}

impl From<&msg::WingState> for bonds::WingState {
    fn from(m: &msg::WingState) -> Self {
        Self {
            stamp_ns: m.header.stamp_ns(),
            alpha_rad: m.alpha_rad,
            twist_rad: m.twist_rad,
            alpha_tip_rad: m.alpha_tip_rad,
            twist_tip_rad: m.twist_tip_rad,
            flap_power_w: m.flap_power_w,
            modal_rad: m.modal_rad,
            modal_rate_radps: m.modal_rate_radps,
            torsion_energy_j: m.torsion_energy_j,
            torsion_damping_loss_j: m.torsion_damping_loss_j,
            torsion_aero_work_j: m.torsion_aero_work_j,
        }
    }
}

impl From<bonds::BodyState> for msg::BodyState {
    fn from(b: bonds::BodyState) -> Self {
        Self {
            header: std_msgs::Header::stamped(b.stamp_ns, msg::BODY_FRAME),
            tail_force_n: b.tail_force_n,
            tail_torque_nm: b.tail_torque_nm,
            drag_force_n: b.drag_force_n,
            euler_rad: b.euler_rad,
            kinetic_energy_j: b.kinetic_energy_j,
            potential_energy_j: b.potential_energy_j,
            external_work_j: b.external_work_j,
        }
    }
}

impl From<&msg::BodyState> for bonds::BodyState {
    fn from(m: &msg::BodyState) -> Self {
        Self {
            stamp_ns: m.header.stamp_ns(),
            tail_force_n: m.tail_force_n,
            tail_torque_nm: m.tail_torque_nm,
            drag_force_n: m.drag_force_n,
            euler_rad: m.euler_rad,
            kinetic_energy_j: m.kinetic_energy_j,
            potential_energy_j: m.potential_energy_j,
            external_work_j: m.external_work_j,
        }
    }
}

impl From<bonds::PowerFlow> for msg::PowerFlow {
    fn from(b: bonds::PowerFlow) -> Self {
        Self {
            header: std_msgs::Header::stamped(b.stamp_ns, ""),
            electrical_in_w: b.electrical_in_w,
            resistive_loss_w: b.resistive_loss_w,
            friction_loss_w: b.friction_loss_w,
            drive_w: b.drive_w,
            hinge_w: b.hinge_w,
            wrench_w: b.wrench_w,
            tail_w: b.tail_w,
            drag_w: b.drag_w,
            useful_w: b.useful_w,
            energy_audit_residual: b.energy_audit_residual,
            coupling_energy_j: b.coupling_energy_j,
        }
    }
}

impl From<&msg::PowerFlow> for bonds::PowerFlow {
    fn from(m: &msg::PowerFlow) -> Self {
        Self {
            stamp_ns: m.header.stamp_ns(),
            electrical_in_w: m.electrical_in_w,
            resistive_loss_w: m.resistive_loss_w,
            friction_loss_w: m.friction_loss_w,
            drive_w: m.drive_w,
            hinge_w: m.hinge_w,
            wrench_w: m.wrench_w,
            tail_w: m.tail_w,
            drag_w: m.drag_w,
            useful_w: m.useful_w,
            energy_audit_residual: m.energy_audit_residual,
            coupling_energy_j: m.coupling_energy_j,
        }
    }
}

impl msg::PerformanceMetrics {
    /// The message of cycle `c`, stamped `stamp_ns` (the step at which the cycle closed;
    /// [`bonds::CycleMetrics`] carries no stamp of its own).
    pub fn from_cycle(stamp_ns: i64, c: &bonds::CycleMetrics) -> Self {
        Self {
            header: std_msgs::Header::stamped(stamp_ns, ""),
            cycle: c.cycle,
            t_start_s: c.t_start_s,
            t_end_s: c.t_end_s,
            frequency_hz: c.frequency_hz,
            mean_fx_n: c.mean_fx_n,
            mean_fz_n: c.mean_fz_n,
            mean_my_nm: c.mean_my_nm,
            p_flap_w: c.p_flap_w,
            p_useful_w: c.p_useful_w,
            efficiency: c.efficiency,
            p_elec_w: c.p_elec_w,
            drivetrain_efficiency: c.drivetrain_efficiency,
            energy_audit_residual: c.energy_audit_residual,
            steady: c.steady,
        }
    }
}

/// The cycle's metrics (the header's stamp is dropped).
impl From<&msg::PerformanceMetrics> for bonds::CycleMetrics {
    fn from(m: &msg::PerformanceMetrics) -> Self {
        Self {
            cycle: m.cycle,
            t_start_s: m.t_start_s,
            t_end_s: m.t_end_s,
            frequency_hz: m.frequency_hz,
            mean_fx_n: m.mean_fx_n,
            mean_fz_n: m.mean_fz_n,
            mean_my_nm: m.mean_my_nm,
            p_flap_w: m.p_flap_w,
            p_useful_w: m.p_useful_w,
            efficiency: m.efficiency,
            p_elec_w: m.p_elec_w,
            drivetrain_efficiency: m.drivetrain_efficiency,
            energy_audit_residual: m.energy_audit_residual,
            steady: m.steady,
        }
    }
}

/// By-value forms of the `&msg::T → bonds::T` conversions.
macro_rules! from_owned {
    ($($ty:ident),*) => {$(
        impl From<msg::$ty> for bonds::$ty {
            fn from(m: msg::$ty) -> Self {
                Self::from(&m)
            }
        }
    )*};
}

from_owned!(MotorState, WingState, BodyState, PowerFlow);
