# zmpctl-bench (Google Benchmark): speed is measured here, never asserted in tests.
file(GLOB ZMPCTL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(zmpctl-bench ${ZMPCTL_BENCH_SOURCES})
target_link_libraries(zmpctl-bench PRIVATE zmpctl::core benchmark::benchmark ode::ode)
target_compile_definitions(zmpctl-bench PRIVATE
  ZMPCTL_PLUGIN_DIR="${ZMPCTL_PLUGIN_OUTPUT_DIR}" ZMPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(zmpctl-bench PROPERTIES BUILD_RPATH "${PROJECT_BINARY_DIR}/lib")
zmpctl_warnings(zmpctl-bench)
