# bench_registration_sweep: the peers of the paper's registration experiment (Figs. 7-9), run in the
# same process: PCL's ICP, GICP, NDT and FPFH + SampleConsensusPrerejective, and, when Debian's
# libopen3d-dev is installed (scripts/install_deps.sh --with-peers), Open3D's FPFH + RANSAC +
# point-to-plane ICP. Without Open3D the benchmark builds and skips those rows.
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common kdtree search features registration filters keypoints)
target_include_directories(bench_${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(bench_${name} PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES}
                                            ${PCL_FEATURES_LIBRARIES} ${PCL_REGISTRATION_LIBRARIES}
                                            ${PCL_FILTERS_LIBRARIES} ${PCL_KEYPOINTS_LIBRARIES} fmt::fmt)
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_link_libraries(bench_${name} PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_${name} PRIVATE FEDNAV_HAVE_OPEN3D=1)
else()
  message(STATUS "bench_${name}: Open3D not found, its rows will be skipped")
endif()
# GCC 12 reports false array-bounds / maybe-uninitialized warnings inside PCL's and Eigen's
# templates instantiated here (not in fednav code).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # clang has no maybe-uninitialized / stringop-overflow
  target_compile_options(bench_${name} PRIVATE -Wno-array-bounds -Wno-maybe-uninitialized -Wno-stringop-overflow)
endif()
