<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>origami_twin</name>
  <version>0.1.0</version>
  <description>The twin's orchestration: in-process trial comparison, the campaign, calibration, sweeps, the demo and the ROS-graph harness. Top of the stack: depends on origami_msgs_py, origami_sim and vicon_replay; nothing depends on it.</description>
  <maintainer email="maintainers@origami-twin.invalid">Origami twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>origami_msgs_py</exec_depend>
  <exec_depend>origami_sim</exec_depend>
  <exec_depend>vicon_replay</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-emcee-pip</exec_depend>
  <exec_depend>python3-corner-pip</exec_depend>
  <exec_depend>python3-rerun-sdk-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
