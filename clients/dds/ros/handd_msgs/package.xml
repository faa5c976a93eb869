<?xml version="1.0"?>
<!-- handd_msgs: handd-dds's own message types, for a ROS 2 workspace (colcon build). -->
<package format="3">
  <name>handd_msgs</name>
  <version>0.1.0</version>
  <description>Contact states, grasp events, scene and device status published by handd-dds</description>
  <maintainer email="handd@example.org">handd maintainers</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
