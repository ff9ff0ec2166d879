# Mountings of robot_localization's test1.bag (Clearpath Husky, Microstrain 3DM-GX2 IMU), which has
# no /tf_static. From robot_localization's test/test_ekf_localization_node_bag1.test (ROS 1
# branches): static_transform_publisher "0 -0.3 0.52 -1.570796327 0 1.570796327 base_link imu_link",
# i.e. the IMU at (0, -0.3, 0.52) m in base_link, turned by Rz(-90 deg) Rx(+90 deg). The body frame
# of a bag is its IMU's frame, so odometry0 is base_link in imu_link: the inverse of that transform.
# Use: fednav run --dataset .../test1.bag --sensors configs/husky_rl_test1.sensors.yaml
odometry0:
  T_body_sensor: [0, -1, 0, -0.3,
                  0, 0, 1, -0.52,
                  -1, 0, 0, 0,
                  0, 0, 0, 1]
