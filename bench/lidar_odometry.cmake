# bench_lidar_odometry: KISS-ICP's C++ core as an optional peer, built OUTSIDE this tree
# (../peers/kiss-build beside the checkout, see docs/lidar.md). Without it the benchmark builds and
# skips its rows.
set(FEDNAV_KISS_ICP_PEER "${PROJECT_SOURCE_DIR}/../peers/kiss-build" CACHE PATH "KISS-ICP peer build (optional)")
find_package(TBB QUIET)
if(EXISTS "${FEDNAV_KISS_ICP_PEER}/build/libkiss_icp_peer.a" AND TBB_FOUND)
  target_include_directories(bench_${name} SYSTEM PRIVATE "${FEDNAV_KISS_ICP_PEER}/../kiss-icp-src/cpp"
                             "${FEDNAV_KISS_ICP_PEER}/../sophus" "${FEDNAV_KISS_ICP_PEER}/../robin-map/include")
  target_compile_definitions(bench_${name} PRIVATE FEDNAV_HAVE_KISS_ICP=1 SOPHUS_USE_BASIC_LOGGING)
  target_link_libraries(bench_${name} PRIVATE "${FEDNAV_KISS_ICP_PEER}/build/libkiss_icp_peer.a" TBB::tbb)
else()
  message(STATUS "bench_${name}: KISS-ICP peer not found at ${FEDNAV_KISS_ICP_PEER}, its rows will be skipped")
endif()
