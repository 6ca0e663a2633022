# doctest suites, run by ctest. Each folder is one executable; plugins under test are the
# real shared libraries, loaded through the real loader from the build tree.
set(ZMPCTL_TEST_ENV
  "ZMPCTL_PLUGIN_PATH=${ZMPCTL_PLUGIN_OUTPUT_DIR}"
  "ZMPCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "ZMPCTL_BROKEN_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/broken_plugins"
  "ZMPCTL_FAKE_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/fake_plugins"
  "ZMPCTL_BIN=${PROJECT_BINARY_DIR}/bin/zmpctl")

add_library(zmpctl_test_main STATIC support/test_main.cpp support/test_support.cpp)
target_link_libraries(zmpctl_test_main PUBLIC zmpctl_doctest zmpctl::core)
target_include_directories(zmpctl_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(zmpctl_test_main PUBLIC
  ZMPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ZMPCTL_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(plugins_broken)
add_subdirectory(plugins_fake)

function(zmpctl_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE zmpctl_test_main ${ARGN})
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${PROJECT_BINARY_DIR}/lib")
  zmpctl_warnings(${name})
  # The suites load the real plugin libraries and run the real command line.
  get_property(plugin_targets GLOBAL PROPERTY ZMPCTL_PLUGIN_TARGETS)
  add_dependencies(${name} zmpctl ${plugin_targets})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${ZMPCTL_TEST_ENV}" TIMEOUT 1200)
endfunction()

zmpctl_test_suite(zmpctl-unit-tests unit zmpctl_compare zmpctl_robot_wire zmpctl_law_math)
zmpctl_test_suite(zmpctl-conformance-tests conformance)
zmpctl_test_suite(zmpctl-e2e-tests e2e zmpctl_compare zmpctl_emulator)
zmpctl_test_suite(zmpctl-analyze-tests analyze zmpctl::analyze)
