//! Every message of the suite, declared once: its fields in wire order, their units and
//! types. `messages!(generator)` hands this table to one of the generators of `declare.rs`,
//! which derive from it the bond structs ([`crate::bonds`]), their bond-window layouts
//! ([`crate::window`]), the ROS mirrors and their field lists ([`crate::ros::msg`]) and the
//! conversions between them. `tests/ros_interfaces.rs` holds the field lists to the
//! `msg/*.msg` files, the interface the ROS side generates its code from.
//!
//! Frames and units: SI, REP-103 body frame (x forward, y left, z up) at the body CG,
//! world frame ENU. Angles in radians.

/// Calls `$gen!` with every message declaration (the grammar: `declare.rs`).
macro_rules! messages {
    ($gen:ident) => {
        $gen! {
            /// Flow bond mechanism → wing: the joint angles and rates at the step time.
            ///
            /// `gamma_rad[0]` = γ1, inner section's flapping angle about body x (up positive on each
            /// side, the right wing mirrored); `gamma_rad[1]` = γ2, outer section relative to the inner.
            bond JointFlow {
                /// [γ1, γ2], rad.
                gamma_rad: [f64; 2],
                /// [γ̇1, γ̇2], rad/s.
                dgamma_radps: [f64; 2],
                /// Crank angle λ (unwrapped), rad.
                lambda_rad: f64,
                /// Crank rate λ̇, rad/s.
                dlambda_radps: f64,
            }

            /// Effort bond wing → mechanism: aerodynamic generalised forces on γ1 and γ2.
            ///
            /// Q1 = Σ_all strips dF·∂r/∂γ1, Q2 = Σ_outer strips dF·∂r/∂γ2, so that
            /// Q1·γ̇1 + Q2·γ̇2 is the power the air delivers to the mechanism.
            bond HingeEffort {
                /// [Q1, Q2], N·m.
                q_nm: [f64; 2],
            }

            /// Effort bond wing → body: force and moment of one wing's air loads at the body CG, body frame.
            bond Wrench {
                /// Force, N.
                force_n: [f64; 3],
                /// Moment about the CG, N·m.
                torque_nm: [f64; 3],
            }

            /// Flow bond body → wings: pose in the world frame and twist in the body frame.
            bond Odometry {
                /// CG position in the world (ENU) frame, m.
                position_m: [f64; 3],
                /// Attitude body → world as a unit quaternion [x, y, z, w].
                orientation_xyzw: [f64; 4],
                /// CG velocity in the body frame, m/s.
                velocity_mps: [f64; 3],
                /// Angular velocity in the body frame, rad/s.
                angular_velocity_radps: [f64; 3],
            }

            /// The body's own loads and energies at the step time (tail and fuselage drag).
            bond BodyState, msg BodyState, frame(crate::bonds::BODY_FRAME) {
                /// Tail force at the CG, body frame, N.
                tail_force_n: [f64; 3],
                /// Tail moment about the CG, body frame, N·m.
                tail_torque_nm: [f64; 3],
                /// Fuselage parasite drag force, body frame, N.
                drag_force_n: [f64; 3],
                /// Roll φ, pitch θ, yaw ψ (eq 31-37 convention: world = Ψ·Θ·Φ·body), rad.
                euler_rad: [f64; 3],
                /// Translational + rotational kinetic energy, J.
                kinetic_energy_j: f64,
                /// Gravitational potential energy m·g·z, J.
                potential_energy_j: f64,
                /// Work done on the body by all external loads except gravity since t = 0, J.
                external_work_j: f64,
            }

            /// Motor, gear and crank state of one wing's drivetrain, with its energy accounts.
            ///
            /// Balance: `energy_in_j` = `resistive_loss_j` + `friction_loss_j` plus
            /// (`stored_energy_j` − initial) plus `flap_work_j`, where `flap_work_j` is the work the
            /// mechanism did against the hinge efforts (= −∫(Q1·γ̇1 + Q2·γ̇2) dt as the mechanism saw them).
            bond MotorState, msg MotorState, frame("") {
                /// Terminal voltage, V.
                voltage_v: f64,
                /// Armature current, A.
                current_a: f64,
                /// Rotor speed ωm = N·λ̇, rad/s.
                motor_speed_radps: f64,
                /// Electromagnetic torque Kt·I at the rotor, N·m.
                motor_torque_nm: f64,
                /// Electrical input power V·I, W.
                electrical_power_w: f64,
                /// Mechanical power the drive delivers to the crank, W (flow-source power in `ideal`).
                drive_power_w: f64,
                /// Crank angle λ, rad.
                crank_angle_rad: f64,
                /// Crank rate λ̇, rad/s.
                crank_rate_radps: f64,
                /// ∫ input power dt (electrical; the flow source's in `ideal`), J.
                energy_in_j: f64,
                /// ∫ ra·I² dt, J.
                resistive_loss_j: f64,
                /// ∫ B·ωm² dt, J.
                friction_loss_j: f64,
                /// ½La·I² + ½Jeff(λ)·λ̇², J.
                stored_energy_j: f64,
                /// Work done by the mechanism on the air through the hinges, J.
                flap_work_j: f64,
            }

            /// Aerodynamic and elastic state of one half-wing at the step time.
            ///
            /// The per-strip arrays have [`STRIPS`](crate::bonds::STRIPS) entries, the modal ones
            /// [`TORSION_MODES`](crate::bonds::TORSION_MODES).
            bond WingState, msg WingState, frame("") {
                /// Angle of attack of each strip, root to tip, rad.
                alpha_rad: [f64; 15],
                /// Elastic twist of each strip (nose-up positive), rad.
                twist_rad: [f64; 15],
                /// Angle of attack of the tip strip, rad.
                alpha_tip_rad: f64,
                /// Elastic twist at the tip (s = b), rad.
                twist_tip_rad: f64,
                /// Power delivered by the mechanism to the air, P_flap = −(Q1·γ̇1 + Q2·γ̇2), W.
                flap_power_w: f64,
                /// Modal coordinates Yj, rad.
                modal_rad: [f64; 3],
                /// Modal rates Ẏj, rad/s.
                modal_rate_radps: [f64; 3],
                /// Kinetic + elastic energy of the torsion modes, J.
                torsion_energy_j: f64,
                /// ∫ modal damping power dt, J.
                torsion_damping_loss_j: f64,
                /// ∫ aerodynamic torque · twist rate dt (work of the air on the twist), J.
                torsion_aero_work_j: f64,
                /// Attached fraction of the tip strip's flow: 1 attached, 0 separated (the
                /// static value of eq 45-46 at the tip's α, or the lagged state with
                /// `aero.separation_lag_chords` > 0).
                attached_tip: f64,
            }

            /// Performance of one flapping cycle (eq 67-70), published on `/performance`.
            ///
            /// Means are time averages over the cycle [t_start_s, t_end_s), cut where the left crank
            /// angle crosses a multiple of 2π (interpolated).
            unstamped CycleMetrics, msg PerformanceMetrics {
                /// Cycle index, 0 for the first complete cycle.
                cycle: u32,
                /// Start of the cycle, s.
                t_start_s: f64,
                /// End of the cycle, s.
                t_end_s: f64,
                /// 1 / cycle duration, Hz.
                frequency_hz: f64,
                /// Mean net propulsive force along body x (wings + tail + body drag), N.
                mean_fx_n: f64,
                /// Mean vertical force along body z (wings + tail), N.
                mean_fz_n: f64,
                /// Mean pitch moment about body y (REP-103: + is nose-down), N·m.
                mean_my_nm: f64,
                /// Mean flapping power the mechanisms deliver to the air, both wings (eq 67), W.
                p_flap_w: f64,
                /// Mean useful power, mean(Fx·Vx) (eq 70), W.
                p_useful_w: f64,
                /// Propulsive efficiency P_useful / P_flap (eq 69).
                efficiency: f64,
                /// Mean electrical power of both motors (V·I), W.
                p_elec_w: f64,
                /// Drivetrain efficiency P_flap / P_elec.
                drivetrain_efficiency: f64,
                /// |energy in − losses − Δstored − flap work| / energy in, both drivetrains, since t = 0.
                energy_audit_residual: f64,
                /// The cycle's means moved less than `sim.steady_tolerance` from the previous cycle's.
                steady: bool,
            }

            /// Power on every bond at one step, W (positive in the direction named), and the audit.
            bond PowerFlow, msg PowerFlow, frame("") {
                /// Electrical power into each motor, V·I, [left, right].
                electrical_in_w: [f64; 2],
                /// Armature resistive loss ra·I², [left, right].
                resistive_loss_w: [f64; 2],
                /// Rotor friction loss B·ωm², [left, right].
                friction_loss_w: [f64; 2],
                /// Mechanical power delivered to the crank by the drive, [left, right].
                drive_w: [f64; 2],
                /// Mechanism → air through the hinges, P_flap = −(Q1·γ̇1 + Q2·γ̇2), [left, right].
                hinge_w: [f64; 2],
                /// Wing → body, F·V + M·ω, [left, right].
                wrench_w: [f64; 2],
                /// Tail → body, F·V + M·ω.
                tail_w: f64,
                /// Fuselage drag → body, F·V (≤ 0).
                drag_w: f64,
                /// Useful propulsive power Fx·Vx of the net x force (eq 70).
                useful_w: f64,
                /// Energy audit residual of both drivetrains since t = 0, relative to the energy in.
                energy_audit_residual: f64,
                /// Energy the exchange-step coupling created on the hinge bonds since t = 0, J
                /// (`docs/coupling.md`, "Energy").
                coupling_energy_j: f64,
            }

            /// `StepGrant.msg`: nodes may compute up to and including step `step`; stamp =
            /// `step`·h.
            #[derive(Eq)]
            msg StepGrant {
                /// Last step index the nodes may compute (inclusive).
                step: u64,
                /// Run this grant belongs to.
                run_id: u64,
                /// Rollback epoch (0 from the start).
                epoch: u32,
                /// First step of the epoch (participants start it from their checkpoint of
                /// the step before, or from their initial state when 0).
                resume_step: u64,
                /// Checkpoint interval, steps (0 = none).
                checkpoint_every: u64,
                /// Latest checkpoint step every participant has (`u64::MAX`: none).
                checkpoint_common: u64,
                /// While an epoch is admitted: the incarnations of the processes it admits.
                admitted: [u64],
            }

            /// `StepDone.msg`: node `node` has published every output of step `step`; stamp =
            /// `step`·h.
            #[derive(Eq)]
            msg StepDone {
                /// Fully qualified node name, e.g. `/left/motor`.
                node: String,
                /// Step index completed.
                step: u64,
                /// Run of the participant.
                run_id: u64,
                /// Epoch the participant is in (`u32::MAX`: not joined yet).
                epoch: u32,
                /// The participant's process (a new value after a restart).
                incarnation: u64,
                /// Latest step whose checkpoint the participant has written (`u64::MAX`: none).
                checkpoint: u64,
            }

            /// `BondWindow.msg`: one node's samples of a bond over one exchange step, step-major
            /// (layouts: [`crate::window`]); stamp = `first_step`·h.
            msg BondWindow {
                /// Index k of the window's first step.
                first_step: u64,
                /// Layout of `values` (a [`crate::window::Kind`] name).
                kind: String,
                /// Values per step.
                width: u32,
                /// steps × width values.
                values: [f64],
                /// Run of the sender.
                run_id: u64,
                /// Rollback epoch of the sender.
                epoch: u32,
            }
        }
    };
}
