# fednav_node (docs/ros.md), built when cmake/FednavDependencies.cmake found ROS 1's roscpp and
# tf2_ros (FEDNAV_HAVE_ROS). The files that include ROS message headers are C++17 (as the bag
# reader's); navigator_bridge.cpp, which includes the pipeline, is C++20.
add_executable(fednav_node fednav_node.cpp message_checks.cpp navigator_bridge.cpp)
target_include_directories(fednav_node PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(fednav_node PRIVATE fednav_pipeline fednav_io fednav_rosbag fednav_options
                                          PkgConfig::FEDNAV_ROSCPP)
target_include_directories(fednav_node SYSTEM PRIVATE ${FEDNAV_ROS_DIAGNOSTIC_MSGS_INCLUDE_DIR})
set_source_files_properties(fednav_node.cpp message_checks.cpp PROPERTIES COMPILE_OPTIONS "${FEDNAV_ROSBAG_CXX_OPTIONS}")
set_target_properties(fednav_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
