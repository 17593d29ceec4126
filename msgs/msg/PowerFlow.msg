# Power on every bond of the suite at one step, and the energy audit
# (mirror of ornithopter_msgs::bonds::PowerFlow; field order is the wire format).
# Published on /power_flow. header.stamp = the step time (integer ns).
# Per-side arrays are [left, right]; powers are positive in the direction named.
std_msgs/Header header
# Electrical power into each motor, V*I, W.
float64[2] electrical_in_w
# Armature resistive loss ra*I^2, W.
float64[2] resistive_loss_w
# Rotor friction loss B*wm^2, W.
float64[2] friction_loss_w
# Mechanical power delivered to the crank by the drive, W.
float64[2] drive_w
# Mechanism -> air through the hinges, P_flap = -(Q1*dgamma1 + Q2*dgamma2), W.
float64[2] hinge_w
# Wing -> body, F.V + M.w (body frame), W.
float64[2] wrench_w
# Tail -> body, F.V + M.w, W.
float64 tail_w
# Fuselage drag -> body, F.V (<= 0), W.
float64 drag_w
# Useful propulsive power Fx*Vx of the net x force (eq 70), W.
float64 useful_w
# Energy audit residual of both drivetrains since t = 0, relative to the energy in,
# dimensionless.
float64 energy_audit_residual
# Energy the exchange-step coupling created on the hinge bonds since t = 0: the work the
# air received as the wings saw the bonds, less the work the mechanisms did, J
# (docs/coupling.md, "Energy"). 0 with the bonds exchanged every step.
float64 coupling_energy_j
