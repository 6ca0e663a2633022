# Run by zmpctl_discover_tests() after each link (cmake -P): lists the doctest cases of
# TEST_EXECUTABLE with their test suites and writes CTEST_FILE, one add_test() per case.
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

# Undo doctest's XmlEncode for attribute values (&amp; last).
function(xml_unescape out text)
  string(REPLACE "&lt;" "<" text "${text}")
  string(REPLACE "&gt;" ">" text "${text}")
  string(REPLACE "&quot;" "\"" text "${text}")
  string(REPLACE "&amp;" "&" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# A list separator inside a name would split it: the ctest file gets ';' as-is inside a
# bracket argument, the doctest filter a '?' (any one character); ',' separates doctest
# filters and is escaped.
string(REPLACE ";" "&#59;" xml "${xml}")
string(REPLACE "\n" ";" lines "${xml}")
set(script "")
set(names "")
set(count 0)
foreach(line IN LISTS lines)
  if(NOT line MATCHES "<TestCase name=\"([^\"]*)\" testsuite=\"([^\"]*)\"")
    continue()
  endif()
  xml_unescape(name "${CMAKE_MATCH_1}")
  xml_unescape(suite "${CMAKE_MATCH_2}")
  string(REPLACE "&#59;" ";" test_name "${name}${TEST_SUFFIX}")
  string(REPLACE "&#59;" "?" filter "${name}")
  string(REPLACE "," "\\," filter "${filter}")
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
  set(work_dir "${TEST_WORKING_DIR}/work/${dir}-${hash}")
  file(MAKE_DIRECTORY "${work_dir}")
  string(APPEND script
    "add_test([==[${test_name}]==] [==[${TEST_EXECUTABLE}]==] [==[--test-case=${filter}]==])\n"
    "set_tests_properties([==[${test_name}]==] PROPERTIES WORKING_DIRECTORY [==[${work_dir}]==]"
    " LABELS [==[${labels}]==] TIMEOUT ${timeout}${serial} ENVIRONMENT \"\${${TEST_ENV_VAR}}\")\n")
  math(EXPR count "${count} + 1")
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "zmpctl_discover_tests: no test cases found in ${TEST_EXECUTABLE}:\n${xml}")
endif()
file(WRITE "${CTEST_FILE}" "${script}")
