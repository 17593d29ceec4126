# One node's samples of a bond over one exchange step (H = M*h): the values of each step of
# the window, step-major. `kind` names the layout (docs/ros.md, "Bond windows").
# header.stamp = t of the window's first step = first_step * h (integer ns).
std_msgs/Header header
# Index k of the window's first step.
uint64 first_step
# Layout of the values: flow, odometry, effort, motor_record, body_record.
string kind
# Values per step.
uint32 width
# steps * width values: step j's at [j * width, (j + 1) * width).
float64[] values
# Run and rollback epoch of the sender (see StepGrant): a reader takes only the windows of
# its own run and epoch.
uint64 run_id
uint32 epoch
