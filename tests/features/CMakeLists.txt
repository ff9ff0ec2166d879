# The features suite reads real clouds (io), scans the simulated office (sim) and compares with PCL's
# keypoint detectors, whose headers stay inside pcl_reference_test.cpp.
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common io search kdtree features keypoints)
target_link_libraries(${target} PRIVATE fednav_io fednav_sim ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_SEARCH_LIBRARIES}
                      ${PCL_KDTREE_LIBRARIES} ${PCL_FEATURES_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES})
target_include_directories(${target} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
