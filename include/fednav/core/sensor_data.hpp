#pragma once
/// @file
/// The measurements that flow through fednav: one time-ordered stream of IMU samples, LiDAR scans
/// and camera frames (docs/design.md, "Data flow"). Plain data; no behaviour.

#include <fednav/core/time.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fednav {

/// One IMU reading, in the IMU's own frame.
struct ImuSample {
  Time time = 0.0;                                             ///< s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< gyroscope, rad/s
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    ///< accelerometer, m/s² (gravity included)
};

/// One magnetometer reading, in the magnetometer's frame.
struct MagnetometerSample {
  Time time = 0.0;                                  ///< s
  Eigen::Vector3d field = Eigen::Vector3d::Zero();  ///< µT
};

/// One LiDAR return in the sensor frame, as stored in the fednav `.bin` layout.
struct LidarPoint {
  float x = 0, y = 0, z = 0;  ///< m, sensor frame
  float intensity = 0;        ///< 0..1 (or the sensor's own unit)
  std::uint16_t ring = 0;     ///< beam index, 0 = lowest
  float time_offset = 0;      ///< s after the scan's start time (motion distortion)
};

/// One LiDAR sweep.
struct LidarScan {
  Time time = 0.0;  ///< s, start of the sweep
  std::vector<LidarPoint> points;
};

/// One 8-bit grey image, row-major.
struct CameraFrame {
  Time time = 0.0;  ///< s, exposure centre (of the first row with a rolling shutter)
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height bytes
  double exposure = 0.0;             ///< s, exposure time when the recording gives it; 0 = not given
};

}  // namespace fednav
