# The real-keyframe tests read a folder of PCD scans through io/.
target_link_libraries(${target} PRIVATE fednav_io)
