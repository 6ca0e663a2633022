# The robot: the UDP wire protocol (wire/), the I/O-computer emulator behind `zmpctl emulate`
# (emulator/), and the backend plugin zmpctl_robot.so (docs/robot_protocol.md).

# libzmpctl_robot_wire: encode/decode of sensor and command frames (CRC-32). Static and
# position-independent: linked into the robot plugin, the emulator and the fuzz target.
add_library(zmpctl_robot_wire STATIC wire/protocol.cpp)
target_include_directories(zmpctl_robot_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/wire/include)
target_link_libraries(zmpctl_robot_wire PUBLIC zmpctl::core PRIVATE Boost::boost)
set_target_properties(zmpctl_robot_wire PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
zmpctl_warnings(zmpctl_robot_wire)

# libzmpctl_emulator: plays the robot's I/O computer over UDP, backed by a simulator loaded
# through the plugin loader. A tool of the command line and the tests.
add_library(zmpctl_emulator STATIC emulator/emulator.cpp)
target_include_directories(zmpctl_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/emulator/include)
target_link_libraries(zmpctl_emulator PUBLIC zmpctl::core zmpctl_robot_wire PRIVATE Threads::Threads)
zmpctl_warnings(zmpctl_emulator)

zmpctl_add_plugin(robot KIND backend
  SOURCES
    robot_backend.cpp
    robot_params.cpp
    robot_plugin.cpp
  LIBS zmpctl_robot_wire)

# `zmpctl emulate` lives beside the emulator; it is compiled into the zmpctl executable
# (core/app/commands.hpp declares add_emulate), so nothing under core/ includes sims/.
target_sources(zmpctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/emulator/cmd_emulate.cpp)
target_include_directories(zmpctl PRIVATE ${PROJECT_SOURCE_DIR}/core/app)
