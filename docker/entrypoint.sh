#!/bin/bash
# Entry point of the ornithopter images: source ROS 2 and the ornithopter install tree
# (ornithopter_msgs for rclpy, `ros2 run/launch ornithopter ...`), then run the command.
set -e
# shellcheck source=/dev/null
source "/opt/ros/${ROS_DISTRO}/setup.bash"
# shellcheck source=/dev/null
source /opt/ornithopter/setup.bash
exec "$@"
