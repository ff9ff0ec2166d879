# The vision tests render short sequences with the simulator, read the shared recordings with io,
# and score trajectories with eval.
target_link_libraries(${target} PRIVATE fednav_io fednav_sim fednav_eval)
