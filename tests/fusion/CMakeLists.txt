# The real-IMU test reads the EuRoC IMU log and ground truth through io/.
target_link_libraries(${target} PRIVATE fednav_io)
