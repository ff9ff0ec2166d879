# fednav_add_test_suites(TARGET PREFIX NAME [TIMEOUT SECONDS] [SLOW SUITE...]): one CTest entry per
# GoogleTest test suite of TARGET, named NAME.Suite, run as `TARGET --gtest_filter=Suite.*`. The
# SLOW suites, longest first, get a CTest COST in that order, so that a parallel run starts them
# first instead of ending on one of them (without a previous run, CTest knows no test's duration).
#
# Why not gtest_discover_tests: it starts a process per test, and a test program that links the io
# module loads ~200 shared libraries (PCL, VTK, OpenCV, ROS) before its first test: 0.17 s a
# process, 0.5 s under ASan, which for 420 tests was a third of the test run. A suite's tests share
# one process instead. The suites are listed after each build (the list changes with the sources),
# like gtest_discover_tests does. A suite in which a test skipped exits with 77
# (tests/support/main.cpp), which CTest reports as skipped.
set(FEDNAV_LIST_TEST_SUITES_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/FednavListTestSuites.cmake")

function(fednav_add_test_suites target)
  cmake_parse_arguments(ARG "" "PREFIX;TIMEOUT" "SLOW" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  string(REPLACE ";" "," slow "${ARG_SLOW}")  # one argument of the command below
  set(suites_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  set(include_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake")
  add_custom_command(
    TARGET ${target} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" "-DTEST_EXECUTABLE=$<TARGET_FILE:${target}>" "-DTEST_PREFIX=${ARG_PREFIX}"
            "-DTEST_TIMEOUT=${ARG_TIMEOUT}" "-DWORKING_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}"
            "-DSLOW_SUITES=${slow}" "-DSUITES_FILE=${suites_file}" -P "${FEDNAV_LIST_TEST_SUITES_SCRIPT}"
    BYPRODUCTS "${suites_file}"
    VERBATIM)
  # Read by CTest: the suites once the program is built, else one failing entry that says so.
  file(WRITE "${include_file}"
       "if(EXISTS \"${suites_file}\")\n  include(\"${suites_file}\")\nelse()\n"
       "  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${include_file}")
endfunction()
