# The body's own loads and energies at the step time (tail and fuselage drag)
# (mirror of ornithopter_msgs::bonds::BodyState; field order is the wire format).
# Published on /body/state. header.stamp = the step time (integer ns);
# header.frame_id = base_link (loads in the REP-103 body frame at the CG).
std_msgs/Header header
# Tail force at the CG, body frame, N.
float64[3] tail_force_n
# Tail moment about the CG, body frame, N*m.
float64[3] tail_torque_nm
# Fuselage parasite drag force, body frame, N.
float64[3] drag_force_n
# Roll, pitch, yaw (world = Yaw*Pitch*Roll*body, paper eq 31-37), rad.
float64[3] euler_rad
# Translational + rotational kinetic energy, J.
float64 kinetic_energy_j
# Gravitational potential energy m*g*z, J.
float64 potential_energy_j
# Work done on the body by all external loads except gravity since t = 0, J.
float64 external_work_j
