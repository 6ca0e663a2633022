# libzmpctl_replay: what `zmpctl replay` needs — a recorded run read back and checked, its
# sensor frames played through the controller (controller mode) and its commands through the
# simulators (open-loop mode). A tool: only the command line and the tests link it.
file(GLOB ZMPCTL_REPLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_replay STATIC ${ZMPCTL_REPLAY_SOURCES})
target_include_directories(zmpctl_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zmpctl_replay PUBLIC zmpctl::core zmpctl_compare)
zmpctl_warnings(zmpctl_replay)
