//! `body_node`: see `docs/ros.md` and `body_node --help`.

use ornithopter_ros::node_binary;
use ornithopter_ros::roster::Binary;

fn main() {
    std::process::exit(node_binary::run(Binary::Body));
}
