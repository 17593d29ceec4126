#!/bin/bash
# Entry point of the ornithopter images: source ROS 2 and the ornithopter install tree
# (ornithopter_msgs for rclpy, `ros2 run/launch ornithopter ...`), then run the command.
# Official ROS images (ROS_FROM=apt): /opt/ros/$ROS_DISTRO and colcon's setup.bash; the
# wheels image (ROS_FROM=wheels): the env.sh of tests/docker/build_interfaces.sh.
set -e
if [ -f "/opt/ros/${ROS_DISTRO}/setup.bash" ]; then
  # shellcheck source=/dev/null
  source "/opt/ros/${ROS_DISTRO}/setup.bash"
  # shellcheck source=/dev/null
  source /opt/ornithopter/setup.bash
else
  # shellcheck source=/dev/null
  source /opt/ornithopter/env.sh
fi
exec "$@"
