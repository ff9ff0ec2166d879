# fednav_node (docs/ros.md), built when cmake/FednavDependencies.cmake found ROS 1's roscpp and
# tf2_ros (FEDNAV_HAVE_ROS). The files that include ROS message headers are C++17 (as the bag
# reader's); navigator_bridge.cpp, which includes the pipeline, is C++20.
add_library(fednav_node_core STATIC message_checks.cpp navigator_bridge.cpp)
target_include_directories(fednav_node_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" PRIVATE "${PROJECT_SOURCE_DIR}/src")
target_include_directories(fednav_node_core SYSTEM PUBLIC ${FEDNAV_ROS_DIAGNOSTIC_MSGS_INCLUDE_DIR})
target_link_libraries(fednav_node_core PUBLIC fednav_pipeline fednav_io fednav_rosbag fednav_options
                                              PkgConfig::FEDNAV_ROSCPP)
# The federation's messages (msg/*.msg, docs/ros.md) as C++ headers in the build tree, by gencpp.
set(message_dir "${CMAKE_CURRENT_SOURCE_DIR}/msg")
set(message_include "${CMAKE_BINARY_DIR}/ros_messages")
set(message_headers "")
foreach(message NavigationState LocalSolution FusionReset)
  set(header "${message_include}/fednav/${message}.h")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${FEDNAV_ROS_PYTHON}" "${FEDNAV_GENCPP}" "${message_dir}/${message}.msg" -p fednav -o
            "${message_include}/fednav" -e "${FEDNAV_GENCPP_TEMPLATES}" -I "fednav:${message_dir}" >/dev/null
    DEPENDS "${message_dir}/${message}.msg" "${message_dir}/NavigationState.msg"
    COMMENT "gencpp: fednav/${message}.msg")
  list(APPEND message_headers "${header}")
endforeach()
add_custom_target(fednav_ros_messages DEPENDS ${message_headers})

add_executable(fednav_node fednav_node.cpp)
add_dependencies(fednav_node fednav_ros_messages)
target_include_directories(fednav_node SYSTEM PRIVATE "${message_include}")
target_link_libraries(fednav_node PRIVATE fednav_node_core)
set_source_files_properties(fednav_node.cpp message_checks.cpp PROPERTIES COMPILE_OPTIONS "${FEDNAV_ROSBAG_CXX_OPTIONS}")
set_target_properties(fednav_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

# A ROS package in the build tree (build/ros/fednav: package.xml, the launch file and the node), so
# that `roslaunch fednav fednav_node.launch` finds the node with ROS_PACKAGE_PATH=build/ros.
set(package_dir "${CMAKE_BINARY_DIR}/ros/fednav")
configure_file(package.xml "${package_dir}/package.xml" COPYONLY)
configure_file(launch/fednav_node.launch "${package_dir}/launch/fednav_node.launch" COPYONLY)
configure_file(launch/fednav_federation.launch "${package_dir}/launch/fednav_federation.launch" COPYONLY)
add_custom_command(TARGET fednav_node POST_BUILD COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:fednav_node>
                                                         "${package_dir}/fednav_node")
