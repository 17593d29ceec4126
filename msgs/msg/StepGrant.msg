# Lock-step: the sim clock allows the nodes to compute up to and including step `step`
# (the bounded run-ahead window). Published by /sim_clock.
# header.stamp = t_step = step * h (integer ns).
std_msgs/Header header
# Last step index the nodes may compute (inclusive).
uint64 step
