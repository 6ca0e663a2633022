# zmpctl_discover_tests(<target> LABEL <label>... [SUFFIX <text>] [TIMEOUT <s>] [SLOW_TIMEOUT <s>]
#                       [ENVIRONMENT <VAR=value>...])
#
# Registers every doctest case of <target> as its own ctest test, named as the case (plus
# SUFFIX), run as `<target> --test-case=<name>`. Like doctest's own doctest_discover_tests()
# (/usr/lib/cmake/doctest/doctest.cmake) the list is read from the built executable after each
# link and included by ctest (TEST_INCLUDE_FILES), so adding a case needs no reconfigure; unlike
# it, one `--list-test-cases --reporters=xml` call gives every case with its test suite, and a
# case can carry several labels:
#
#   labels = LABEL + the words of the case's doctest test suite, split at '+'.
#
# So `TEST_CASE("..." * doctest::test_suite("slow"))` in an e2e file is labelled `e2e;slow`, and
# `doctest::test_suite("realtime+slow")` gives `e2e;realtime;slow`. Cases labelled `slow` get
# SLOW_TIMEOUT instead of TIMEOUT. ENVIRONMENT is set on every test.
function(zmpctl_discover_tests target)
  cmake_parse_arguments(ARG "" "SUFFIX;TIMEOUT;SLOW_TIMEOUT" "LABEL;ENVIRONMENT" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 1200)
  endif()
  if(NOT ARG_SLOW_TIMEOUT)
    set(ARG_SLOW_TIMEOUT 3000)
  endif()
  string(SHA1 key "${ARG_LABEL}|${ARG_SUFFIX}|${ARG_ENVIRONMENT}")
  string(SUBSTRING ${key} 0 8 key)
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_include-${key}.cmake")
  set(tests_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_tests-${key}.cmake")
  string(REPLACE ";" "+" labels "${ARG_LABEL}")  # a ';' would not survive the custom command
  add_custom_command(
    TARGET ${target} POST_BUILD
    BYPRODUCTS "${tests_file}"
    COMMAND "${CMAKE_COMMAND}"
            -D "TEST_EXECUTABLE=$<TARGET_FILE:${target}>"
            -D "TEST_WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}"
            -D "TEST_LABEL=${labels}"
            -D "TEST_SUFFIX=${ARG_SUFFIX}"
            -D "TEST_TIMEOUT=${ARG_TIMEOUT}"
            -D "TEST_SLOW_TIMEOUT=${ARG_SLOW_TIMEOUT}"
            -D "TEST_ENV_VAR=zmpctl_test_env_${key}"
            -D "CTEST_FILE=${tests_file}"
            -P "${ZMPCTL_DISCOVER_TESTS_SCRIPT}"
    VERBATIM)
  # The environment is a list: the include file defines it for the generated tests file.
  file(WRITE "${include_file}"
    "set(zmpctl_test_env_${key} [==[${ARG_ENVIRONMENT}]==])\n"
    "if(EXISTS \"${tests_file}\")\n"
    "  include(\"${tests_file}\")\n"
    "else()\n"
    "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()

set(ZMPCTL_DISCOVER_TESTS_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/ZmpctlDiscoverTestsScript.cmake)
