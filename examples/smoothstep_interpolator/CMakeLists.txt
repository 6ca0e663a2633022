# An out-of-tree zmpctl interpolator plugin, built against an installed zmpctl SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<zmpctl prefix> && cmake --build build
#   ctest --test-dir build        # runs a scenario with it and checks the logged reference
cmake_minimum_required(VERSION 3.20)
project(smoothstep_interpolator LANGUAGES CXX)

find_package(zmpctl 1 REQUIRED)

zmpctl_add_plugin(smoothstep KIND interpolator SOURCES smoothstep.cpp)

# The check: the shipped weight-shift scenario (installed under share/zmpctl) with its CoP
# reference drawn by smoothstep; the logged cop_ref must follow the cubic in closed form.
enable_testing()
add_executable(check_reference check_reference.cpp)
target_link_libraries(check_reference PRIVATE zmpctl::core)
find_program(ZMPCTL_EXE zmpctl HINTS ${zmpctl_DIR}/../../../bin REQUIRED)
add_test(NAME smoothstep_reference_is_the_cubic
  COMMAND ${CMAKE_COMMAND} -E env ZMPCTL_PLUGIN_PATH=${CMAKE_BINARY_DIR}/zmpctl_plugins
          ${CMAKE_CURRENT_SOURCE_DIR}/run_check.sh ${ZMPCTL_EXE} $<TARGET_FILE:check_reference>
          ${zmpctl_DATA_DIR}/configs/scenarios/weight_shift.json ${CMAKE_BINARY_DIR}/run)
