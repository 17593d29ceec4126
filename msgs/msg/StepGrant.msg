# Lock-step: the sim clock allows the nodes to compute up to and including step `step`
# (the bounded run-ahead window). Published by /sim_clock.
# header.stamp = t_step = step * h (integer ns).
std_msgs/Header header
# Last step index the nodes may compute (inclusive).
uint64 step
# Run this grant belongs to (every participant of one suite run carries the same id;
# samples of another run on the domain are ignored).
uint64 run_id
# Rollback epoch: 0 from the start, +1 at every rollback. Participants act only on the
# grants and bond windows of their epoch.
uint32 epoch
# First step of the epoch: every participant starts it from its checkpoint of step
# resume_step - 1 (from its initial state when 0).
uint64 resume_step
# Checkpoint interval, steps (0 = no checkpoints): each participant saves its state after
# every step k with (k + 1) % checkpoint_every == 0.
uint64 checkpoint_every
# Latest checkpoint step every participant has (2^64-1: none yet); older ones may go.
uint64 checkpoint_common
# While an epoch is admitted (step = resume_step - 1): the incarnations (StepDone) of the
# processes it admits; a participant joins only if its own is listed, so a restarted
# process never joins an epoch that began before it. Empty otherwise.
uint64[] admitted
