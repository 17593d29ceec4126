# Lock-step: node `node` has published every output of step `step` and advanced past it.
# header.stamp = t_step = step * h (integer ns).
std_msgs/Header header
# Fully qualified node name, e.g. /left/motor.
string node
# Step index completed.
uint64 step
