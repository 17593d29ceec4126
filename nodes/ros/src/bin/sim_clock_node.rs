//! `sim_clock_node`: see `docs/ros.md` and `sim_clock_node --help`.

use ornithopter_ros::node_binary;
use ornithopter_ros::roster::Binary;

fn main() {
    std::process::exit(node_binary::run(Binary::SimClock));
}
