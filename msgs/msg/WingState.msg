# Aerodynamic and elastic state of one half-wing at the step time
# (mirror of ornithopter_msgs::bonds::WingState; field order is the wire format).
# Published on /{side}/wing/state. header.stamp = the step time (integer ns).
# Strip arrays run root to tip: 5 inner-section strips, then 10 outer-section strips.
std_msgs/Header header
# Angle of attack of each strip, rad.
float64[15] alpha_rad
# Elastic twist of each strip (nose-up positive), rad.
float64[15] twist_rad
# Angle of attack of the tip strip, rad.
float64 alpha_tip_rad
# Elastic twist at the tip (s = b), rad.
float64 twist_tip_rad
# Power delivered by the mechanism to the air, P_flap = -(Q1*dgamma1 + Q2*dgamma2), W.
float64 flap_power_w
# Modal coordinates Yj of the 3 torsion modes, rad.
float64[3] modal_rad
# Modal rates dYj/dt, rad/s.
float64[3] modal_rate_radps
# Kinetic + elastic energy of the torsion modes, J.
float64 torsion_energy_j
# Integral of the modal damping power, J.
float64 torsion_damping_loss_j
# Integral of aerodynamic torque * twist rate (work of the air on the twist), J.
float64 torsion_aero_work_j
# Attached fraction of the tip strip's flow: 1 attached, 0 separated (the static value of
# eq 45-46 at the tip's angle of attack, or the lagged state with aero.separation_lag_chords > 0).
float64 attached_tip
