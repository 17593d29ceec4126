<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ornithopter</name>
  <version>0.1.0</version>
  <description>
    The ornithopter node suite for ROS 2: the Rust node binaries (built by cargo, installed
    under lib/ornithopter so that `ros2 run ornithopter motor_node` finds them), the
    `ornithopter` command, the parameter file, the launch file, the URDF and the RViz view.
  </description>
  <maintainer email="maintainers@example.invalid">Ornithopter maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>

  <!-- Run time: rclpy tests import the interfaces; the launch file starts these. -->
  <exec_depend>ornithopter_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
