# The ROS bag tests write bags with rosbag::Bag: they need the ROS headers and libraries too, and
# C++17 for ROS 1's message headers (cmake/FednavDependencies.cmake).
target_link_libraries(${target} PRIVATE fednav_rosbag)
if(FEDNAV_HAVE_ROSBAG)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/io/rosbag_test.cpp PROPERTIES COMPILE_OPTIONS "${FEDNAV_ROSBAG_CXX_OPTIONS}"
                                                                                SKIP_PRECOMPILE_HEADERS ON)
endif()
