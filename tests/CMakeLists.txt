# One GoogleTest executable per module: tests/<module>/*.cpp -> fednav_<module>_tests, and one CTest
# entry per test suite in it (cmake/FednavTestSuites.cmake). Tests that read the real recordings in
# ../shared/data skip with a message when they are absent, and CTest lists their suite as skipped.
include(FednavTestSuites)
# The suites that take longest (tens of seconds, minutes under the sanitizers): started first.
set(slow_suites DirectScale Navigator FederationMembers RosbagRun Rules/OnlineNavigatorRelease Run Vision/Odometry RealKeyframes EurocRealImu)
# GoogleTest's main, with the exit status that marks a suite with a skipped test (support/main.cpp).
add_library(fednav_test_main STATIC "${CMAKE_CURRENT_SOURCE_DIR}/support/main.cpp")
target_link_libraries(fednav_test_main PUBLIC GTest::gtest PRIVATE fednav_options)

file(GLOB test_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS test_dirs)
  if(NOT IS_DIRECTORY "${dir}")
    continue()
  endif()
  get_filename_component(module "${dir}" NAME)
  if(module STREQUAL "support" OR module STREQUAL "ros")  # ros: fednav_node's, below
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS "${dir}/*.cpp")
  if(NOT sources)
    continue()
  endif()
  set(target fednav_${module}_tests)
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/src")
  target_compile_definitions(${target} PRIVATE
    FEDNAV_SHARED_DATA_DIR="${FEDNAV_SHARED_DATA_DIR}"
    FEDNAV_BINARY_DIR="${CMAKE_BINARY_DIR}"
    FEDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A test program links its own module (and so the modules below it); tests/<module>/CMakeLists.txt
  # may add more (io to read files, PCL as a reference implementation). Programs build independently.
  target_link_libraries(${target} PRIVATE fednav_${module} fednav_test_main GTest::gmock)
  if(EXISTS "${dir}/CMakeLists.txt")
    include("${dir}/CMakeLists.txt")
  endif()
  # A program's files compile in unity batches, so file-local helpers need names of their own.
  if(NOT first_suite)
    set(first_suite ${target})
    fednav_speed_up(${target} HEADERS ${FEDNAV_PCH_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)
  else()
    fednav_speed_up(${target} PCH_FROM ${first_suite})
  endif()
  fednav_add_test_suites(${target} PREFIX ${module} SLOW ${slow_suites})
endforeach()
if(FEDNAV_HAVE_ROS)
  include("${CMAKE_CURRENT_SOURCE_DIR}/ros/CMakeLists.txt")
endif()
