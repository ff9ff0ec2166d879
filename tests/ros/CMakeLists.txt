# fednav_node's tests (built only with the node, FEDNAV_HAVE_ROS): the message checks as a GoogleTest
# suite here. The replay of a simulated bag into the node under a private roscore
# (run_node_test.sh, compared with `fednav run` on the same bag) is a CI step of its own,
# `make ros-test`: it runs alone, at real-time rate, for about a minute.
add_executable(fednav_node_tests ${CMAKE_CURRENT_LIST_DIR}/message_checks_test.cpp)
target_link_libraries(fednav_node_tests PRIVATE fednav_node_core fednav_test_main GTest::gmock)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/message_checks_test.cpp PROPERTIES COMPILE_OPTIONS
                                                                                    "${FEDNAV_ROSBAG_CXX_OPTIONS}")
fednav_add_test_suites(fednav_node_tests PREFIX node)
