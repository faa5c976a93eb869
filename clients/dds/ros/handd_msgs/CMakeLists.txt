# handd_msgs for a ROS 2 workspace: the .msg files whose DDS types handd-dds publishes
# (clients/dds/idl/handd_msgs is what rosidl generates from them). Not part of handd's build.
cmake_minimum_required(VERSION 3.8)
project(handd_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SensorContact.msg"
  "msg/HandContacts.msg"
  "msg/ObjectGrasp.msg"
  "msg/ContactStates.msg"
  "msg/GraspEvent.msg"
  "msg/DeviceHealth.msg"
  "msg/Status.msg"
  "msg/SceneObject.msg"
  "msg/Scene.msg"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)
ament_export_dependencies(rosidl_default_runtime)
ament_package()
