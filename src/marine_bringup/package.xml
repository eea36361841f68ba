<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>marine_bringup</name>
  <version>0.1.0</version>
  <description>Runs the marine control graph end to end without launch: scenario files, the orchestrator, an MCAP recorder built on rosbags, bag reading, metrics and the paper's figures.</description>
  <maintainer email="maintainers@marine-control.org">Marine control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>marine_common</exec_depend>
  <exec_depend>marine_msgs</exec_depend>
  <exec_depend>marine_sim</exec_depend>
  <exec_depend>ship_controller</exec_depend>
  <exec_depend>thrust_allocator</exec_depend>
  <exec_depend>marine_operator</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
