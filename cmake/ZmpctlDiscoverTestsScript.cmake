# Run by zmpctl_discover_tests() after each link (cmake -P): lists the doctest cases of
# TEST_EXECUTABLE with their test suites and writes CTEST_FILE, one add_test() per case.
cmake_minimum_required(VERSION 3.20)
if(NOT EXISTS "${TEST_EXECUTABLE}")
  message(FATAL_ERROR "zmpctl_discover_tests: ${TEST_EXECUTABLE} does not exist")
endif()
execute_process(
  COMMAND "${TEST_EXECUTABLE}" --list-test-cases --reporters=xml --no-version
  OUTPUT_VARIABLE xml
  ERROR_VARIABLE err
  RESULT_VARIABLE rc
  WORKING_DIRECTORY "${TEST_WORKING_DIR}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "zmpctl_discover_tests: '${TEST_EXECUTABLE} --list-test-cases' failed (${rc}):\n${xml}\n${err}")
endif()

# A ';' would split the CMake list of lines: every ';' (of the XML entities and of the names) is
# "<semi>" until the entities are undone ('<' cannot occur raw in doctest's XML). A ';' in a case
# name becomes ',' in the ctest name and '?' (any one character) in the doctest filter.
string(REPLACE ";" "<semi>" xml "${xml}")
# An unbalanced '[' or ']' (a name such as "in [0, 1)") would make CMake's list splitting join
# every following line into one element, and those cases would silently not be registered: the
# brackets are "<lb>" / "<rb>" until a name is taken out of its line.
string(REPLACE "[" "<lb>" xml "${xml}")
string(REPLACE "]" "<rb>" xml "${xml}")
string(REGEX MATCHALL "<TestCase " listed "${xml}")
list(LENGTH listed listed_count)
string(REPLACE "\n" ";" lines "${xml}")

# Undo doctest's XmlEncode for attribute values (&amp; last), and the bracket placeholders.
function(xml_unescape out text)
  string(REPLACE "<lb>" "[" text "${text}")
  string(REPLACE "<rb>" "]" text "${text}")
  string(REPLACE "&lt<semi>" "<" text "${text}")
  string(REPLACE "&gt<semi>" ">" text "${text}")
  string(REPLACE "&quot<semi>" "\"" text "${text}")
  string(REPLACE "&amp<semi>" "&" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

set(script "")
set(names "")
set(count 0)
foreach(line IN LISTS lines)
  if(NOT line MATCHES "<TestCase name=\"([^\"]*)\"")
    continue()
  endif()
  xml_unescape(name "${CMAKE_MATCH_1}")
  set(suite "")  # doctest leaves the attribute out when the case has no test suite
  if(line MATCHES " testsuite=\"([^\"]*)\"")
    xml_unescape(suite "${CMAKE_MATCH_1}")
  endif()
  string(REPLACE "<semi>" "," test_name "${name}${TEST_SUFFIX}")
  string(REPLACE "<semi>" "?" filter "${name}")
  string(REPLACE "," "\\," filter "${filter}")  # ',' separates doctest filters
  string(REPLACE "+" ";" labels "${TEST_LABEL}")
  if(NOT suite STREQUAL "")
    string(REPLACE "+" ";" words "${suite}")
    list(APPEND labels ${words})
  endif()
  set(timeout ${TEST_TIMEOUT})
  if("slow" IN_LIST labels)
    set(timeout ${TEST_SLOW_TIMEOUT})
  endif()
  # Timing-sensitive cases (real-time loop, UDP deadlines) never share the machine with another
  # test of this ctest run.
  set(serial "")
  if("realtime" IN_LIST labels)
    set(serial " RUN_SERIAL TRUE")
  endif()
  if(test_name IN_LIST names)
    message(FATAL_ERROR "zmpctl_discover_tests: two doctest cases named '${test_name}' in ${TEST_EXECUTABLE}")
  endif()
  list(APPEND names "${test_name}")
  # Its own working directory, so that cases running in parallel never share relative outputs.
  string(MAKE_C_IDENTIFIER "${name}" dir)
  string(SUBSTRING "${dir}" 0 60 dir)
  string(SHA1 hash "${test_name}")
  string(SUBSTRING "${hash}" 0 8 hash)
  set(work_dir "${TEST_WORKING_DIR}/cases/${dir}-${hash}")
  file(MAKE_DIRECTORY "${work_dir}")
  string(APPEND script
    "add_test([==[${test_name}]==] [==[${TEST_EXECUTABLE}]==] [==[--test-case=${filter}]==])\n"
    "set_tests_properties([==[${test_name}]==] PROPERTIES WORKING_DIRECTORY [==[${work_dir}]==]"
    " LABELS [==[${labels}]==] TIMEOUT ${timeout}${serial} ENVIRONMENT \"\${${TEST_ENV_VAR}}\""
    # A filter that matches no case makes doctest exit 0: that must fail, not pass. A case that
    # could not run here (a backend without a capability it needs) prints "zmpctl-skip: <why>"
    # (tests/support/test_support.hpp skip_case): ctest then shows it as skipped, not passed.
    " FAIL_REGULAR_EXPRESSION [==[test cases: +0 +[|]]==] SKIP_REGULAR_EXPRESSION [==[zmpctl-skip: ]==])\n")
  math(EXPR count "${count} + 1")
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "zmpctl_discover_tests: no test cases found in ${TEST_EXECUTABLE}:\n${xml}")
endif()
if(NOT count EQUAL listed_count)
  message(FATAL_ERROR "zmpctl_discover_tests: ${TEST_EXECUTABLE} lists ${listed_count} test cases, ${count} were "
                      "registered: a case name this script cannot parse (see the XML of --list-test-cases)")
endif()
file(WRITE "${CTEST_FILE}" "${script}")
