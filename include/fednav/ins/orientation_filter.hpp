#pragma once
/// @file
/// Attitude-only estimation from a 9-axis IMU: an explicit complementary filter on SO(3) (Mahony,
/// Hamel, Pflimlin, IEEE TAC 2008). The gyro rate is integrated; the accelerometer's direction
/// (taken as "up" when |f| is near g) corrects the tilt and the tilt-compensated magnetometer the
/// heading only; a slow integral term estimates the gyro bias:
///     ω_corr = k_a (a × v̂_up) + k_m Rᵀ [0, 0, (m̂_h × n)_z],   R ← R exp((ω − b̂ + ω_corr) dt),
///     b̂̇ = −k_i ω_corr,
/// with a the measured and v̂_up = Rᵀ e_z the predicted up direction in body axes, m̂_h the
/// horizontal magnetometer direction in nav axes and n = [0, 1, 0] magnetic north (ENU).
/// With both gains zero it is pure gyro dead reckoning (strapdown attitude).

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/ins/alignment.hpp>

#include <Eigen/Core>

#include <optional>

namespace fednav::ins {

/// Gains and gates of the complementary filter.
struct OrientationFilterConfig {
  // Defaults: one common set for the four BROAD trials in ../shared/data/imu/broad (docs/ins.md).
  double accel_gain = 0.1;   ///< k_a, rad/s per unit error; higher → faster tilt correction, more acceleration leak
  double mag_gain = 0.01;    ///< k_m, rad/s per unit error; 0 = no magnetometer
  double bias_gain = 0.0;    ///< k_i, 1/s²; 0 = keep the initial gyro bias (from a still window)
  double accel_gate = 0.2;   ///< m/s²: the accelerometer corrects only when | |f| − g | is below this
  double gravity = 9.80665;  ///< m/s²
  MagCalibration mag_calibration;  ///< applied to every magnetometer reading
};

/// The filter.
class OrientationFilter {
 public:
  OrientationFilter(const OrientationFilterConfig& config, const SO3& R_nav_body,
                    const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero());

  /// Advances to the sample's time (the first call only stores the sample). `mag` (optional) is the
  /// magnetometer reading at that time. Samples that do not move forward in time or are not finite
  /// are ignored; returns false for them.
  bool update(const ImuSample& imu, const MagnetometerSample* mag = nullptr);

  [[nodiscard]] const SO3& R_nav_body() const { return R_; }
  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return bias_; }

 private:
  OrientationFilterConfig config_;
  SO3 R_;
  Eigen::Vector3d bias_;
  std::optional<ImuSample> previous_;
};

/// The initial attitude from the mean accelerometer and magnetometer over `interval` (levelling and
/// tilt-compensated heading, alignment.hpp); throws fednav::Error when the interval holds no sample.
[[nodiscard]] SO3 attitude_from_accel_mag(const std::vector<ImuSample>& imu, const std::vector<MagnetometerSample>& mag,
                                          const TimeInterval& interval, const MagCalibration& calibration = {});

}  // namespace fednav::ins
