# bench_icp_speed: PCL's IterativeClosestPoint and, when Debian's libopen3d-dev is installed,
# Open3D's point-to-plane ICP, run in the same process as ours (see bench/registration_sweep.cmake).
find_package(PCL 1.12 QUIET REQUIRED COMPONENTS common kdtree search registration)
target_include_directories(bench_${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(bench_${name} PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_KDTREE_LIBRARIES} ${PCL_SEARCH_LIBRARIES}
                                            ${PCL_REGISTRATION_LIBRARIES} fmt::fmt)
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_link_libraries(bench_${name} PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_${name} PRIVATE FEDNAV_HAVE_OPEN3D=1)
endif()
# GCC 12 false positives inside PCL's and Eigen's templates (not fednav code).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # clang has no maybe-uninitialized / stringop-overflow
  target_compile_options(bench_${name} PRIVATE -Wno-array-bounds -Wno-maybe-uninitialized -Wno-stringop-overflow)
endif()
