# fednav_node's tests (built only with the node, FEDNAV_HAVE_ROS): the message checks as a GoogleTest
# suite, and the replay of a simulated bag into the node under a private roscore
# (run_node_test.sh), compared with `fednav run` on the same bag. The replay runs alone
# (RUN_SERIAL): it measures latency at real-time rate.
add_executable(fednav_node_tests ${CMAKE_CURRENT_LIST_DIR}/message_checks_test.cpp)
target_link_libraries(fednav_node_tests PRIVATE fednav_node_core GTest::gtest GTest::gtest_main GTest::gmock)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/message_checks_test.cpp PROPERTIES COMPILE_OPTIONS
                                                                                    "${FEDNAV_ROSBAG_CXX_OPTIONS}")
gtest_discover_tests(fednav_node_tests DISCOVERY_TIMEOUT 60)
add_test(NAME RosNode.ReplayMatchesFednavRun COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/run_node_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(RosNode.ReplayMatchesFednavRun PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
