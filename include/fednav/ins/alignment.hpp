#pragma once
/// @file
/// Static alignment of the INS before it moves: a still-window detector, levelling (roll, pitch)
/// from the averaged specific force, the gyro bias from the averaged rate, and the heading from a
/// tilt-compensated magnetometer (with hard/soft-iron calibration) or given by the caller.
///
/// Frames as in ins_state.hpp: nav ENU, body the IMU's axes; Euler angles Z-Y-X (core/euler.hpp),
/// so yaw is measured counter-clockwise from East. At rest the accelerometer reads
/// f_b = R_nav_bodyᵀ [0, 0, g]: roll = atan2(f_y, f_z), pitch = atan2(−f_x, √(f_y² + f_z²)).
/// An accelerometer bias b tilts the result by about b/g rad (the levelling error bound).

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>
#include <fednav/ins/ins_state.hpp>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace fednav::ins {

/// A closed time interval [begin, end], s.
struct TimeInterval {
  Time begin = 0.0;
  Time end = 0.0;
  [[nodiscard]] double duration() const { return end - begin; }
};

/// When the IMU counts as still: over a sliding window, the standard deviations of each rate and
/// specific-force axis stay below the thresholds, |mean f| is near g and the mean f has not moved
/// from that of the interval's first window.
struct StillDetectorConfig {
  double window = 1.0;             ///< s, length of the test window (> 0)
  double gyro_std_max = 0.01;      ///< rad/s, per-axis std of the rate; higher → more permissive
  double accel_std_max = 0.08;     ///< m/s², per-axis std of the specific force; higher → more permissive
  double gravity_tolerance = 0.3;  ///< m/s², allowed | |mean f| − g |
  /// m/s², largest change of the window's mean specific force from that of the interval's first
  /// window. A gentle, steady acceleration (a ground robot pulling away at 0.25 m/s²) has no
  /// variance and keeps |f| ≈ g, but tilts the mean f: without this test a still interval would
  /// run on into the motion. Higher → more permissive.
  double mean_shift_max = 0.05;
  double gravity = 9.80665;  ///< m/s², the local g
};

/// Maximal intervals (each at least one window long) over which the IMU is still, in time order.
[[nodiscard]] std::vector<TimeInterval> detect_still_intervals(const std::vector<ImuSample>& imu,
                                                               const StillDetectorConfig& config = {});

/// Roll, pitch and gyro bias from a still interval.
struct LevellingResult {
  double roll = 0.0;                                                ///< rad
  double pitch = 0.0;                                               ///< rad
  Eigen::Vector3d mean_specific_force = Eigen::Vector3d::Zero();    ///< m/s², body
  Eigen::Vector3d mean_angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, body: the gyro bias
  std::size_t samples = 0;                                          ///< samples averaged
};

/// Levels on the samples with time in `interval`; throws fednav::Error when it holds none or the
/// mean specific force is near zero.
[[nodiscard]] LevellingResult level(const std::vector<ImuSample>& imu, const TimeInterval& interval);

/// Hard- and soft-iron model of a magnetometer: m_calibrated = soft_iron · (m_raw − hard_iron).
struct MagCalibration {
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();      ///< µT, offset of the raw reading
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< unitless, maps the ellipsoid to a sphere
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& raw) const { return soft_iron * (raw - hard_iron); }
};

/// Fits the horizontal part of a calibration from readings taken while the body turns about its
/// (level) z axis through at least a half turn: an ellipse fit of (m_x, m_y) gives the x, y hard
/// iron and a symmetric 2×2 soft-iron block that maps the ellipse to a circle of the mean radius.
/// The z offset is not observable from such data and stays 0. Throws fednav::Error with fewer than
/// 10 readings or a degenerate (e.g. non-rotating) set.
[[nodiscard]] MagCalibration fit_mag_calibration_planar(const std::vector<MagnetometerSample>& mag);

/// Yaw (Z-Y-X, rad, counter-clockwise from East) from a calibrated magnetometer reading in body
/// axes, tilt-compensated with roll and pitch; `declination` (rad, east positive) rotates magnetic
/// north to true north.
[[nodiscard]] double heading_from_magnetometer(const Eigen::Vector3d& mag_body, double roll, double pitch,
                                               double declination = 0.0);

/// Options of the whole static alignment.
struct AlignmentConfig {
  StillDetectorConfig still;  ///< still-window detection
  /// Heading given by the caller (rad, Z-Y-X yaw); when empty the magnetometer is used.
  std::optional<double> initial_yaw = 0.0;
  MagCalibration mag_calibration;  ///< applied to the magnetometer readings
  double declination = 0.0;        ///< rad, east positive
  bool estimate_gyro_bias = true;  ///< take the mean rate of the still window as the gyro bias
};

/// Result of `align_static`.
struct AlignmentResult {
  InsState state;             ///< attitude and gyro bias set, v = 0, p = 0, time = window end
  LevellingResult levelling;  ///< the averages used
  TimeInterval window;        ///< the still window used
  double yaw = 0.0;           ///< rad
  bool heading_from_magnetometer = false;
};

/// Aligns on the first still interval of `imu` (throws fednav::Error when there is none, or when the
/// magnetometer is asked for and `mag` holds no reading inside the window).
[[nodiscard]] AlignmentResult align_static(const std::vector<ImuSample>& imu,
                                           const std::vector<MagnetometerSample>& mag,
                                           const AlignmentConfig& config = {});

}  // namespace fednav::ins
