# One GoogleTest executable per module: tests/<module>/*.cpp -> fednav_<module>_tests.
# Tests that read the real recordings in ../shared/data skip with a message when they are absent.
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
  # A suite links its own module (and so the modules below it); tests/<module>/CMakeLists.txt may add
  # more (io to read files, PCL as a reference implementation). Suites build independently.
  target_link_libraries(${target} PRIVATE fednav_${module} GTest::gtest GTest::gtest_main GTest::gmock)
  if(EXISTS "${dir}/CMakeLists.txt")
    include("${dir}/CMakeLists.txt")
  endif()
  # Test files are compiled one by one: batches of them took longer than the files alone (their
  # Eigen-heavy bodies optimise worse in one big unit), and they reuse helper names.
  if(NOT first_suite)
    set(first_suite ${target})
    fednav_speed_up(${target} NO_UNITY HEADERS ${FEDNAV_PCH_HEADERS} <gtest/gtest.h> <gmock/gmock.h>)
  else()
    fednav_speed_up(${target} NO_UNITY PCH_FROM ${first_suite})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
if(FEDNAV_HAVE_ROS)
  include("${CMAKE_CURRENT_SOURCE_DIR}/ros/CMakeLists.txt")
endif()
