"""Names the static checks hold the files to: the DDS contract (docs/architecture.md
and docs/ros.md), written once here."""

#: Fully qualified node name -> the binary that runs it.
SUITE_NODES = {
    "/left/motor": "motor_node",
    "/right/motor": "motor_node",
    "/left/wing": "wing_node",
    "/right/wing": "wing_node",
    "/body": "body_node",
    "/aggregator": "aggregator_node",
    "/sim_clock": "sim_clock_node",
}
#: Every binary the ament package `ornithopter` installs under lib/ornithopter: the nodes',
#: `suite_launcher` (every node from one command, without ros2 launch) and the CLI.
BINARIES = sorted(set(SUITE_NODES.values())) + ["suite_launcher", "ornithopter"]
#: Wing sides, left first (their namespaces).
SIDES = ("left", "right")
#: The TF tree: child frame -> (parent frame, joint). `odom -> base_link` comes from the
#: body node and is not in the URDF, whose root is base_link.
WING_FRAMES = {
    f"{side}_{section}": (parent, f"{side}_{joint}")
    for side in SIDES
    for section, parent, joint in (
        ("inner", "base_link", "root_joint"),
        ("outer", f"{side}_inner", "mid_joint"),
    )
}
#: Joint names of `/{side}/wing/joint_states` as the motor node publishes them, in order:
#: the root and mid hinge angles (gamma1, gamma2) and the crank angle (lambda).
JOINT_STATE_NAMES = {
    side: [f"{side}_root_joint", f"{side}_mid_joint", f"{side}_crank_joint"] for side in SIDES
}
#: RMW of the container's ROS 2 side when none is chosen (Jazzy's default), and the option.
RMW_DEFAULT = "rmw_fastrtps_cpp"
RMW_OPTIONS = ("rmw_cyclonedds_cpp",)
