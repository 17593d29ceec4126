//! `wing_node`: see `docs/ros.md` and `wing_node --help`.

fn main() {
    std::process::exit(ornithopter_ros::main_support::node_main(
        ornithopter_ros::main_support::Binary::Wing,
    ));
}
