#pragma once
/// @file
/// Calibration errors the filters are not told. A real robot's extrinsics and sensor time offsets
/// come from a calibration with residual errors; the simulator draws such errors per seed,
/// generates the data with the TRUE values and writes the NOMINAL ones (the suite's) to the
/// dataset's sensors.yaml, so that a method reading sensors.yaml sees a calibration as wrong as a
/// real one. The true values go to `OUT/truth/calibration.yaml` for the evaluation only.
///
/// Defaults: residuals of a target-based camera–IMU calibration (Kalibr reports ~0.1–0.5° and
/// ~1 cm on MEMS rigs) and of a hand–eye LiDAR–IMU calibration, time offsets of a few ms as left
/// by USB and Ethernet driver stamping without hardware synchronisation.

#include <fednav/core/se3.hpp>

#include <cstdint>
#include <string>

namespace fednav::sim {

/// Sizes of the drawn errors (σ of each axis; 0 = exact).
struct CalibrationErrorConfig {
  bool enabled = true;                                     ///< false: the true calibration is the nominal one
  double rotation_sigma = 0.5 * 3.14159265358979 / 180.0;  ///< rad, per axis of the extrinsic rotation error
  double translation_sigma = 0.01;                         ///< m, per axis of the extrinsic translation error
  double camera_time_offset_sigma = 3e-3;                  ///< s
  double lidar_time_offset_sigma = 2e-3;                   ///< s
};

/// The true calibration of the camera and the LiDAR (the IMU defines the body frame and its
/// clock). A sensor's data stamped t were taken at t + its time offset (Kalibr's timeshift
/// convention, t_imu = t_sensor + offset).
struct TrueCalibration {
  SE3 T_body_camera, T_body_lidar;
  double camera_time_offset = 0.0, lidar_time_offset = 0.0;  ///< s
};

/// Draws the true calibration around the nominal extrinsics: T_true = T_nominal · exp(δ), with the
/// rotation and translation parts of δ and the time offsets drawn with the configured σ (all
/// zero when switched off); deterministic per seed.
[[nodiscard]] TrueCalibration draw_calibration(const CalibrationErrorConfig& config, const SE3& T_body_camera,
                                               const SE3& T_body_lidar, std::uint64_t seed);

/// Writes `truth/calibration.yaml`: for cam0 and lidar0 the true T_body_sensor (16 numbers,
/// row-major), time_offset (s) and, for reading, the error against the nominal extrinsic
/// (rotation_error_deg, translation_error_m). Throws FileError.
void write_true_calibration(const std::string& path, const TrueCalibration& truth, const SE3& T_body_camera,
                            const SE3& T_body_lidar);

/// Reads a file written by write_true_calibration; errors name the file and the key.
[[nodiscard]] TrueCalibration read_true_calibration(const std::string& path);

}  // namespace fednav::sim
