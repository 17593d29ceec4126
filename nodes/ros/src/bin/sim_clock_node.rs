//! `sim_clock_node`: see `docs/ros.md` and `sim_clock_node --help`.

fn main() {
    std::process::exit(ornithopter_ros::main_support::node_main(
        ornithopter_ros::main_support::Binary::SimClock,
    ));
}
