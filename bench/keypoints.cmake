# bench_keypoints compares with PCL's keypoint detectors (ISS, SIFT, Harris 3D), run in the same process.
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common search kdtree features keypoints)
target_link_libraries(bench_keypoints PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
                      ${PCL_FEATURES_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES})
target_include_directories(bench_keypoints SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_keypoints PRIVATE FEDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
