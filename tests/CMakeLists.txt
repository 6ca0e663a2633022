# doctest suites, run by ctest. Each folder is one executable; plugins under test are the
# real shared libraries, loaded through the real loader from the build tree. Every doctest case
# is its own ctest test (cmake/ZmpctlDiscoverTests.cmake), labelled by its folder (unit,
# conformance, e2e) and by its doctest test suite (slow: more than ~20 s; realtime: needs
# real-time scheduling or UDP timing): `ctest -L unit`, `ctest -LE slow`, `ctest -N -V`.
include(ZmpctlDiscoverTests)
set(ZMPCTL_TEST_ENV
  "ZMPCTL_PLUGIN_PATH=${ZMPCTL_PLUGIN_OUTPUT_DIR}"
  "ZMPCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "ZMPCTL_BROKEN_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/broken_plugins"
  "ZMPCTL_FAKE_PLUGIN_DIR=${PROJECT_BINARY_DIR}/tests/fake_plugins"
  "ZMPCTL_BIN=${PROJECT_BINARY_DIR}/bin/zmpctl")
if(ZMPCTL_SANITIZE)
  # Inherited by the zmpctl processes the e2e tests spawn. Any finding fails the test.
  list(APPEND ZMPCTL_TEST_ENV
    "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
    # Plugins stay mapped after use, so that LeakSanitizer still sees their globals (plugin_loader.cpp).
    "ZMPCTL_KEEP_PLUGINS_MAPPED=1"
    # Known leaks of the engines themselves, on paths they do not clean up (tests/lsan.supp says each).
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endif()

add_library(zmpctl_test_main STATIC support/test_main.cpp support/test_support.cpp)
target_link_libraries(zmpctl_test_main PUBLIC zmpctl_doctest zmpctl::core)
target_include_directories(zmpctl_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(zmpctl_test_main PUBLIC
  ZMPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ZMPCTL_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(plugins_broken)
add_subdirectory(plugins_fake)

# The simulated backends this build produced: the conformance suite runs each case once per
# backend, as its own ctest test "<case> [<backend>]" (ZMPCTL_CONFORMANCE_BACKEND selects it).
set(ZMPCTL_CONFORMANCE_BACKENDS ode)
if(ZMPCTL_SIMBODY_FOUND)
  list(APPEND ZMPCTL_CONFORMANCE_BACKENDS simbody)
endif()
if(TARGET zmpctl_mujoco)
  list(APPEND ZMPCTL_CONFORMANCE_BACKENDS mujoco)
endif()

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
endfunction()

zmpctl_test_suite(zmpctl-unit-tests unit zmpctl_compare zmpctl_robot_wire zmpctl_law_math)
zmpctl_test_suite(zmpctl-conformance-tests conformance)
zmpctl_test_suite(zmpctl-e2e-tests e2e zmpctl_compare zmpctl_emulator)
zmpctl_test_suite(zmpctl-analyze-tests analyze zmpctl::analyze)
zmpctl_test_suite(zmpctl-sweep-tests sweep zmpctl_sweep)

zmpctl_discover_tests(zmpctl-unit-tests LABEL unit ENVIRONMENT ${ZMPCTL_TEST_ENV})
zmpctl_discover_tests(zmpctl-e2e-tests LABEL e2e ENVIRONMENT ${ZMPCTL_TEST_ENV})
# Every relative link (and #anchor) of the README and the docs resolves: a CMake script, so it
# needs nothing built (tests/e2e/doc_links.cmake).
add_test(NAME "docs: every relative link resolves"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/doc_links.cmake)
set_tests_properties("docs: every relative link resolves" PROPERTIES LABELS "e2e")
string(REPLACE ";" "," conformance_list "${ZMPCTL_CONFORMANCE_BACKENDS}")
target_compile_definitions(zmpctl-conformance-tests PRIVATE ZMPCTL_CONFORMANCE_BACKENDS="${conformance_list}")
foreach(backend IN LISTS ZMPCTL_CONFORMANCE_BACKENDS)
  zmpctl_discover_tests(zmpctl-conformance-tests LABEL conformance ${backend} SUFFIX " [${backend}]"
                        ENVIRONMENT ${ZMPCTL_TEST_ENV} "ZMPCTL_CONFORMANCE_BACKEND=${backend}")
endforeach()
if(NOT ZMPCTL_SIMBODY_FOUND)
  # Reported by ctest as skipped, with the reason, rather than silently absent.
  set(reason "conformance [simbody]: skipped: the simbody backend was not built (Simbody not found or ZMPCTL_WITH_SIMBODY=OFF)")
  add_test(NAME "conformance [simbody]" COMMAND ${CMAKE_COMMAND} -E echo "${reason}")
  set_tests_properties("conformance [simbody]" PROPERTIES LABELS "conformance;simbody" SKIP_REGULAR_EXPRESSION "skipped:")
endif()
if(NOT TARGET zmpctl_mujoco)
  set(reason "conformance [mujoco]: skipped: the mujoco backend was not built (MuJoCo not found or ZMPCTL_WITH_MUJOCO=OFF)")
  add_test(NAME "conformance [mujoco]" COMMAND ${CMAKE_COMMAND} -E echo "${reason}")
  set_tests_properties("conformance [mujoco]" PROPERTIES LABELS "conformance;mujoco" SKIP_REGULAR_EXPRESSION "skipped:")
endif()
# Backends that are optional at configure time: the suites run on them only when they were built.
if(TARGET zmpctl_mujoco)
  foreach(suite zmpctl-conformance-tests zmpctl-e2e-tests)
    if(TARGET ${suite})
      target_compile_definitions(${suite} PRIVATE ZMPCTL_TEST_MUJOCO=1)
    endif()
  endforeach()
endif()
zmpctl_discover_tests(zmpctl-analyze-tests LABEL analyze ENVIRONMENT ${ZMPCTL_TEST_ENV})
# The sweep tests run zmpctl sweep (with the fake backend for a crashing run) and, when it was
# built, zmpctl-sweep-mpi under mpirun.
add_dependencies(zmpctl-sweep-tests zmpctl_fake_backend)
if(TARGET zmpctl-sweep-mpi)
  add_dependencies(zmpctl-sweep-tests zmpctl-sweep-mpi)
  target_compile_definitions(zmpctl-sweep-tests PRIVATE ZMPCTL_SWEEP_MPI=1)
endif()
zmpctl_discover_tests(zmpctl-sweep-tests LABEL sweep ENVIRONMENT ${ZMPCTL_TEST_ENV})
if(NOT TARGET zmpctl-sweep-mpi)
  set(reason "sweep [mpi]: skipped: zmpctl-sweep-mpi was not built (Boost.MPI or MPI not found, or ZMPCTL_WITH_MPI=OFF)")
  add_test(NAME "sweep [mpi]" COMMAND ${CMAKE_COMMAND} -E echo "${reason}")
  set_tests_properties("sweep [mpi]" PROPERTIES LABELS "sweep" SKIP_REGULAR_EXPRESSION "skipped:")
endif()

# The viewer's pages in headless Debian chromium (label browser): zmpctl view on real runs and a
# comparison, the DOM read back and checked against the C++ kinematics; screenshots into
# tests/browser/screenshots/ of the build tree.
find_program(ZMPCTL_CHROMIUM chromium)
if(ZMPCTL_CHROMIUM)
  zmpctl_test_suite(zmpctl-browser-tests browser)
  add_dependencies(zmpctl-browser-tests zmpctl_fake_backend)  # the agreement map's crashing backend
  zmpctl_discover_tests(zmpctl-browser-tests LABEL browser ENVIRONMENT ${ZMPCTL_TEST_ENV} "ZMPCTL_CHROMIUM=${ZMPCTL_CHROMIUM}")
else()
  set(reason "browser: skipped: chromium not found (scripts/install-deps.sh installs it)")
  add_test(NAME "browser" COMMAND ${CMAKE_COMMAND} -E echo "${reason}")
  set_tests_properties("browser" PROPERTIES LABELS "browser" SKIP_REGULAR_EXPRESSION "skipped:")
endif()
