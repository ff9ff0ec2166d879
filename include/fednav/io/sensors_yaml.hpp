#pragma once
/// @file
/// `DIR/sensors.yaml` of a fednav dataset: for each sensor its rate, extrinsics T_body_sensor
/// (takes points from the sensor frame to the body frame), intrinsics and noise figures. Also reads
/// the per-sensor `sensor.yaml` files of EuRoC MAV recordings (`T_BS`, `rate_hz`, `intrinsics`, ...).
///
/// fednav layout (every key optional except `rate_hz` and `T_body_sensor` of a listed sensor):
///
///     imu0:   {rate_hz, T_body_sensor: [16 row-major], model, gravity,
///              gyroscope_noise_density, gyroscope_random_walk, gyroscope_bias_instability,
///              accelerometer_noise_density, accelerometer_random_walk, accelerometer_bias_instability}
///     mag0:   {rate_hz, T_body_sensor, noise_sigma}
///     cam0:   {rate_hz, T_body_sensor, resolution: [w, h], intrinsics: [fx, fy, cx, cy],
///              distortion_model: radial-tangential, distortion_coefficients: [k1, k2, p1, p2],
///              line_delay}
///     lidar0: {rate_hz, T_body_sensor, beams, elevation_min_deg, elevation_max_deg,
///              azimuth_step_deg, min_range, max_range, range_noise_sigma}
///     odometry0: {T_body_sensor}   # the wheel odometry's child frame (base_link) in the body frame
///     gnss0:     {T_body_sensor}   # the GNSS antenna (its translation is the lever arm)

#include <fednav/core/se3.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace fednav::io {

/// IMU: rate, mounting and the noise figures (continuous-time densities, as Kalibr and EuRoC).
struct ImuInfo {
  double rate_hz = 200.0;
  SE3 T_body_sensor;
  std::string model;                            ///< the part the figures come from
  double gravity = 9.81;                        ///< |g| used by the recording, m/s²
  double gyroscope_noise_density = 0.0;         ///< rad/s/√Hz (white noise)
  double gyroscope_random_walk = 0.0;           ///< rad/s²/√Hz (bias diffusion)
  double gyroscope_bias_instability = 0.0;      ///< rad/s (Gauss–Markov bias σ)
  double accelerometer_noise_density = 0.0;     ///< m/s²/√Hz
  double accelerometer_random_walk = 0.0;       ///< m/s³/√Hz
  double accelerometer_bias_instability = 0.0;  ///< m/s²
};

/// Magnetometer.
struct MagInfo {
  double rate_hz = 100.0;
  SE3 T_body_sensor;
  double noise_sigma = 0.0;  ///< µT per sample
};

/// Pinhole camera with radial-tangential (OpenCV plumb-bob k1, k2, p1, p2) distortion. Camera frame:
/// z forward, x right, y down.
struct CameraInfo {
  double rate_hz = 30.0;
  SE3 T_body_sensor;
  int width = 640;
  int height = 480;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;         ///< px
  std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};  ///< k1, k2, p1, p2
  double line_delay = 0.0;  ///< s between consecutive rows (rolling shutter; 0 = global shutter)
  /// Photometric calibration, when the recording gives one (TUM mono pcalib.txt, vignette.png;
  /// applied by vision::PhotometricCalibration; not part of sensors.yaml):
  std::vector<double> inverse_response;  ///< G⁻¹ of grey levels 0..255 (256 values); empty = not given
  std::vector<float> vignette;           ///< width · height attenuations, row-major, max 1; empty = not given
};

/// Spinning multi-beam LiDAR; points follow eq. 1 (docs/paper.md §1): azimuth from the +y axis.
struct LidarInfo {
  double rate_hz = 10.0;
  SE3 T_body_sensor;
  int beams = 16;
  double elevation_min_deg = -15.0;
  double elevation_max_deg = 15.0;
  double azimuth_step_deg = 0.2;
  double min_range = 0.3;           ///< m
  double max_range = 100.0;         ///< m
  double range_noise_sigma = 0.02;  ///< m
};

/// A sensor known only by where it sits: a wheel odometry's child frame, a GNSS antenna.
struct MountingInfo {
  SE3 T_body_sensor;
};

/// The sensors of one dataset; absent sensors are empty.
struct SensorsInfo {
  std::optional<ImuInfo> imu;
  std::optional<MagInfo> mag;
  std::optional<CameraInfo> camera;
  std::optional<LidarInfo> lidar;
  std::optional<MountingInfo> odometry;  ///< wheel odometry (odometry0)
  std::optional<MountingInfo> gnss;      ///< GNSS antenna (gnss0)
};

/// Reads a fednav `sensors.yaml` (strict: unknown keys are errors naming file and key).
[[nodiscard]] SensorsInfo read_sensors_yaml(const std::string& path);
/// Writes a fednav `sensors.yaml` (full precision). Throws FileError.
void write_sensors_yaml(const std::string& path, const SensorsInfo& sensors);

/// Reads a EuRoC `imu0/sensor.yaml` (tolerant of extra keys, `%YAML:1.0` header).
[[nodiscard]] ImuInfo read_euroc_imu_yaml(const std::string& path);
/// Reads a EuRoC `cam0/sensor.yaml`.
[[nodiscard]] CameraInfo read_euroc_camera_yaml(const std::string& path);

}  // namespace fednav::io
