#pragma once
/// @file
/// The simulated robot's sensors (a TurtleBot2 as in the paper): their descriptions (rates,
/// intrinsics, mounting T_body_sensor) and error models. Body frame = IMU frame: x forward, y left,
/// z up, 0.10 m above the floor. Mounting: LiDAR 0.45 m above the IMU, axes as the body's (so its
/// azimuth 0, the +y axis, points left); camera 0.12 m ahead and 0.20 m up, looking forward
/// (camera z = body x, camera x = −body y, camera y = −body z).

#include <fednav/io/sensors_yaml.hpp>
#include <fednav/sim/calibration_errors.hpp>
#include <fednav/sim/camera_renderer.hpp>
#include <fednav/sim/imu_model.hpp>
#include <fednav/sim/lidar_model.hpp>

namespace fednav::sim {

/// All sensors of one simulation; `use_*` false leaves a sensor out of the dataset. `camera` and
/// `lidar` hold the nominal calibration (written to sensors.yaml); `calibration` the errors of the
/// true one the data are made with.
struct SensorSuite {
  bool use_imu = true, use_mag = true, use_camera = true, use_lidar = true;
  ImuModelConfig imu;
  MagModelConfig mag;
  io::CameraInfo camera;  ///< set by default_sensor_suite()
  CameraRenderConfig render;
  io::LidarInfo lidar;  ///< set by default_sensor_suite()
  LidarModelConfig lidar_model;
  CalibrationErrorConfig calibration;
};

/// The default suite: MPU-9250 IMU at 200 Hz, AK8963 magnetometer at 100 Hz, 640x480 camera at
/// 30 Hz (fx = fy = 460 px, mild barrel distortion, rolling shutter 30 µs per row), 16-beam LiDAR at 10 Hz
/// (±15°, 0.2° steps, σ 2 cm, 0.3–100 m).
[[nodiscard]] SensorSuite default_sensor_suite();

/// The description written to the dataset's sensors.yaml.
[[nodiscard]] io::SensorsInfo describe(const SensorSuite& suite);

/// Overrides rates, intrinsics, mounting and noise figures of a suite from a sensors.yaml
/// description (configs/sensors.yaml has the defaults); sensors it lacks are switched off.
void apply(const io::SensorsInfo& info, SensorSuite& suite);

}  // namespace fednav::sim
