# An out-of-tree zmpctl law plugin, built against an installed zmpctl SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<zmpctl prefix> && cmake --build build
#   ctest --test-dir build        # runs the scenario and checks it against the closed form
cmake_minimum_required(VERSION 3.20)
project(cop_track_law LANGUAGES CXX)

find_package(zmpctl 1 REQUIRED)

zmpctl_add_plugin(cop_track KIND law SOURCES cop_track.cpp)

# The check: run scenario.json with the installed zmpctl (the plugin found on
# ZMPCTL_PLUGIN_PATH), then compare the settled posture and CoP with the closed form.
enable_testing()
add_executable(check_settled check_settled.cpp)
target_link_libraries(check_settled PRIVATE zmpctl::core)
find_program(ZMPCTL_EXE zmpctl HINTS ${zmpctl_DIR}/../../../bin REQUIRED)
add_test(NAME cop_track_settles_to_closed_form
  COMMAND ${CMAKE_COMMAND} -E env ZMPCTL_PLUGIN_PATH=${CMAKE_BINARY_DIR}/zmpctl_plugins
          ${CMAKE_CURRENT_SOURCE_DIR}/run_check.sh ${ZMPCTL_EXE} $<TARGET_FILE:check_settled>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenario.json ${CMAKE_BINARY_DIR}/run)
