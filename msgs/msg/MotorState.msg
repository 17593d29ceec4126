# Motor, gear and crank state of one wing's drivetrain, with its energy accounts
# (mirror of ornithopter_msgs::bonds::MotorState; field order is the wire format).
# Published on /{side}/motor/state. header.stamp = the step time (integer ns).
# Balance: energy_in_j = resistive_loss_j + friction_loss_j
#          + (stored_energy_j - initial) + flap_work_j.
std_msgs/Header header
# Terminal voltage, V.
float64 voltage_v
# Armature current, A.
float64 current_a
# Rotor speed = gear ratio * crank rate, rad/s.
float64 motor_speed_radps
# Electromagnetic torque Kt*I at the rotor, N*m.
float64 motor_torque_nm
# Electrical input power V*I, W.
float64 electrical_power_w
# Mechanical power the drive delivers to the crank, W (flow-source power in drive.mode ideal).
float64 drive_power_w
# Crank angle (unwrapped), rad.
float64 crank_angle_rad
# Crank rate, rad/s.
float64 crank_rate_radps
# Integral of the input power (electrical; the flow source's in ideal mode), J.
float64 energy_in_j
# Integral of ra*I^2, J.
float64 resistive_loss_j
# Integral of B*wm^2, J.
float64 friction_loss_j
# 0.5*La*I^2 + 0.5*Jeff(crank angle)*crank rate^2, J.
float64 stored_energy_j
# Work done by the mechanism on the air through the hinges, J.
float64 flap_work_j
