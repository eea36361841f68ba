cmake_minimum_required(VERSION 3.16)
project(marine_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ThrusterSetpoint.msg"
  "msg/ThrusterSetpoints.msg"
  "msg/ThrusterState.msg"
  "msg/ThrusterStates.msg"
  "msg/AllocationStatus.msg"
  "msg/AllocationCapacity.msg"
  "msg/ControllerState.msg"
  "msg/GuidanceAlarm.msg"
  "msg/Guidance.msg"
  "msg/LoopSnapshot.msg"
  "msg/ConsequenceCase.msg"
  "msg/ConsequenceAnalysis.msg"
  "srv/SetThrusterState.srv"
  "srv/SetMode.srv"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
