<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ship_controller</name>
  <version>0.1.0</version>
  <description>Adaptive RBF neural-network backstepping controller with limit-aware anti-windup (paper section 2), publishing /tau.</description>
  <maintainer email="maintainers@marine-control.org">Marine control maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>marine_common</exec_depend>
  <exec_depend>marine_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>marine_sim</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
