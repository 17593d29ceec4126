# Performance of one flapping cycle (paper eq 67-70, docs/model.md "Performance")
# (mirror of ornithopter_msgs::bonds::CycleMetrics; field order is the wire format).
# Published on /performance once per cycle. header.stamp = the step time at which the
# cycle was closed (integer ns). Means are time averages over [t_start_s, t_end_s), cut
# where the left crank angle crosses a multiple of 2*pi (interpolated).
std_msgs/Header header
# Cycle index, 0 for the first complete cycle.
uint32 cycle
# Start of the cycle, s.
float64 t_start_s
# End of the cycle, s.
float64 t_end_s
# 1 / cycle duration, Hz.
float64 frequency_hz
# Mean net propulsive force along body x (wings + tail + body drag), N.
float64 mean_fx_n
# Mean vertical force along body z (wings + tail), N.
float64 mean_fz_n
# Mean pitch moment about body y (REP-103: + is nose-down), N*m.
float64 mean_my_nm
# Mean flapping power the mechanisms deliver to the air, both wings (eq 67), W.
float64 p_flap_w
# Mean useful power, mean(Fx*Vx) (eq 70), W.
float64 p_useful_w
# Propulsive efficiency p_useful_w / p_flap_w (eq 69), dimensionless.
float64 efficiency
# Mean electrical power of both motors (V*I), W.
float64 p_elec_w
# Drivetrain efficiency p_flap_w / p_elec_w, dimensionless.
float64 drivetrain_efficiency
# |energy in - losses - change of stored energy - flap work| / energy in, both
# drivetrains, since t = 0, dimensionless.
float64 energy_audit_residual
# True when the cycle's means moved less than sim.steady_tolerance from the previous cycle's.
bool steady
