//! The `ornithopter_msgs/msg/*` types: the mirror of every bond with its own interface and
//! of the lock-step messages, each with its [`RosMessage`](super::RosMessage) field list,
//! all derived from the message table (`messages.rs`).

messages!(ros_mirrors);
