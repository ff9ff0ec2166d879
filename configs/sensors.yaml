# The simulated robot's sensors (TurtleBot2 as in the paper), in the dataset `sensors.yaml` layout
# (io/sensors_yaml.hpp). `fednav simulate` uses these values by default (they are compiled in:
# sim::default_sensor_suite()); pass an edited copy with `--sensors FILE` to change rates,
# intrinsics, mounting or noise figures; leave a sensor out to simulate without it.
# T_body_sensor takes points from the sensor frame to the body (= IMU) frame, 4x4 row-major.
# Noise densities are continuous-time (Kalibr / EuRoC convention).
imu0:
  # InvenSense MPU-9250, product specification PS-MPU-9250A-01 rev 1.1: gyro 0.01 deg/s/sqrt(Hz),
  # accel 300 ug/sqrt(Hz); random walk and bias instability are typical Allan figures of the part.
  rate_hz: 200
  T_body_sensor: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  model: "InvenSense MPU-9250 (PS-MPU-9250A-01 rev 1.1), simulated"
  gravity: 9.81
  gyroscope_noise_density: 0.0001745       # rad/s/sqrt(Hz)
  gyroscope_random_walk: 2e-05             # rad/s^2/sqrt(Hz)
  gyroscope_bias_instability: 4.8e-05      # rad/s
  accelerometer_noise_density: 0.002943    # m/s^2/sqrt(Hz)
  accelerometer_random_walk: 0.0004        # m/s^3/sqrt(Hz)
  accelerometer_bias_instability: 0.00039  # m/s^2
mag0:
  # AK8963 inside the MPU-9250, 0.15 uT/LSB.
  rate_hz: 100
  T_body_sensor: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
  noise_sigma: 0.6  # uT
cam0:
  # 640x480 pinhole looking forward, 0.12 m ahead of and 0.20 m above the IMU; camera z = body x.
  rate_hz: 30
  T_body_sensor: [0, 0, 1, 0.12, -1, 0, 0, 0, 0, -1, 0, 0.2, 0, 0, 0, 1]
  resolution: [640, 480]
  intrinsics: [460, 460, 319.5, 239.5]  # fx, fy, cx, cy
  distortion_model: radial-tangential
  distortion_coefficients: [-0.12, 0.02, 0.0005, -0.0003]  # k1, k2, p1, p2
  line_delay: 3e-05  # s per row: rolling shutter, 14.4 ms readout (0: global, fednav simulate --global-shutter)
lidar0:
  # 16 beams over +-15 deg (R-Fans-16 / VLP-16), 0.45 m above the IMU, axes as the body's.
  rate_hz: 10
  T_body_sensor: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.45, 0, 0, 0, 1]
  beams: 16
  elevation_min_deg: -15
  elevation_max_deg: 15
  azimuth_step_deg: 0.2
  min_range: 0.3
  max_range: 100
  range_noise_sigma: 0.02
