# Script mode (cmake -P), run after a test program is built (cmake/FednavTestSuites.cmake): writes
# SUITES_FILE with one CTest entry per test suite that TEST_EXECUTABLE lists.
# In: TEST_EXECUTABLE, TEST_PREFIX, TEST_TIMEOUT, WORKING_DIRECTORY, SUITES_FILE, and SLOW_SUITES
# (comma-separated, longest first).
execute_process(
  COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
  WORKING_DIRECTORY "${WORKING_DIRECTORY}"
  OUTPUT_VARIABLE listing
  ERROR_VARIABLE errors
  RESULT_VARIABLE status
  TIMEOUT 60)
if(NOT status EQUAL 0)
  file(REMOVE "${SUITES_FILE}")
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${status}):\n${listing}${errors}")
endif()

# The listing has a suite per unindented line ("Suite." or "Prefix/Suite/0.  # TypeParam = ..."),
# its tests indented below it. Keep the suite lines, without their comments.
string(REGEX REPLACE "\n  [^\n]*" "" suite_lines "\n${listing}")
string(REGEX REPLACE "  #[^\n]*" "" suite_lines "${suite_lines}")
string(REGEX MATCHALL "[^\n]+" lines "${suite_lines}")

string(REPLACE "," ";" slow_suites "${SLOW_SUITES}")
set(entries "")
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^([A-Za-z_][A-Za-z0-9_/]*)\\.$")
    continue()  # not a suite line: something the program printed
  endif()
  set(suite "${CMAKE_MATCH_1}")
  set(name "${TEST_PREFIX}.${suite}")
  list(FIND slow_suites "${suite}" rank)
  set(cost "")
  if(rank GREATER_EQUAL 0)
    math(EXPR cost_value "1000 - 10 * ${rank}")
    set(cost " COST ${cost_value}")
  endif()
  string(APPEND entries
         "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[--gtest_filter=${suite}.*]==])\n"
         "set_tests_properties([==[${name}]==] PROPERTIES TIMEOUT ${TEST_TIMEOUT} SKIP_RETURN_CODE 77"
         " WORKING_DIRECTORY [==[${WORKING_DIRECTORY}]==]${cost})\n")
endforeach()
if(entries STREQUAL "")
  message(FATAL_ERROR "${TEST_EXECUTABLE} lists no test suite")
endif()
file(WRITE "${SUITES_FILE}" "${entries}")
