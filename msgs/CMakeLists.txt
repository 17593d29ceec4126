cmake_minimum_required(VERSION 3.8)
project(ornithopter_msgs)

# This directory is also the Rust crate `ornithopter_msgs` (Cargo.toml, src/): colcon
# builds only the ROS interfaces below; the Rust mirrors live in src/ros/ and are
# checked against these files by tests/ros_interfaces.rs.

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/MotorState.msg"
  "msg/WingState.msg"
  "msg/BodyState.msg"
  "msg/PerformanceMetrics.msg"
  "msg/PowerFlow.msg"
  "msg/StepGrant.msg"
  "msg/StepDone.msg"
  "msg/BondWindow.msg"
  DEPENDENCIES std_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
