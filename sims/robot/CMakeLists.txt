# Robot backend: zmpctl_robot.so, the hardware bridge over UDP (docs/robot_protocol.md). The wire
# protocol itself lives in core (zmpctl/robot_protocol.hpp) because `zmpctl emulate` speaks it too.
zmpctl_add_plugin(robot
  SOURCES
    robot_backend.cpp
    robot_params.cpp
    robot_plugin.cpp)
