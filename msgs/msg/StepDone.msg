# Lock-step: node `node` has published every output of step `step` and advanced past it.
# header.stamp = t_step = step * h (integer ns).
std_msgs/Header header
# Fully qualified node name, e.g. /left/motor.
string node
# Step index completed.
uint64 step
# Run of the participant (see StepGrant.run_id).
uint64 run_id
# Epoch the participant is in (2^32-1: not joined yet).
uint32 epoch
# Identifies the participant's process: a new value after a restart.
uint64 incarnation
# Latest step whose checkpoint the participant has written (2^64-1: none).
uint64 checkpoint
