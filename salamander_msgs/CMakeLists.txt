cmake_minimum_required(VERSION 3.8)
project(salamander_msgs)

# Interfaces of the salamander ROS 2 graph (docs/INTERFACES.md).
# Builds with an apt ROS 2 Jazzy install and with the PyPI wheels in .venv (scripts/setup.sh).

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/GaitCommand.msg"
  "msg/PhaseVelocity.msg"
  "msg/PhaseState.msg"
  "msg/GirdlePositions.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
