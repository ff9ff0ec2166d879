#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/ins/orientation_filter.hpp>

#include <cmath>

namespace fednav::ins {

OrientationFilter::OrientationFilter(const OrientationFilterConfig& config, const SO3& R_nav_body,
                                     const Eigen::Vector3d& gyro_bias)
    : config_(config), R_(R_nav_body), bias_(gyro_bias) {}

bool OrientationFilter::update(const ImuSample& imu, const MagnetometerSample* mag) {
  if (!std::isfinite(imu.time) || !imu.angular_velocity.allFinite() || !imu.specific_force.allFinite()) return false;
  if (!previous_) {
    previous_ = imu;
    return true;
  }
  const double dt = imu.time - previous_->time;
  if (!(dt > 0.0)) return false;

  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d Rt = R_.matrix().transpose();
  const double f_norm = imu.specific_force.norm();
  if (config_.accel_gain > 0.0 && std::abs(f_norm - config_.gravity) < config_.accel_gate) {
    const Eigen::Vector3d up_measured = imu.specific_force / f_norm;
    const Eigen::Vector3d up_predicted = Rt.col(2);  // Rᵀ e_z
    correction += config_.accel_gain * up_measured.cross(up_predicted);
  }
  if (mag != nullptr && config_.mag_gain > 0.0 && mag->field.allFinite()) {
    const Eigen::Vector3d m_nav = R_ * config_.mag_calibration.apply(mag->field);
    const double horizontal = std::hypot(m_nav.x(), m_nav.y());
    if (horizontal > 1e-9) {
      // (m̂_h × n)_z with n = [0, 1, 0]: the heading error, turned about nav z only.
      const double e_z = m_nav.x() / horizontal;
      correction += config_.mag_gain * (Rt * Eigen::Vector3d(0.0, 0.0, e_z));
    }
  }
  bias_ -= config_.bias_gain * correction * dt;
  const Eigen::Vector3d w = 0.5 * (previous_->angular_velocity + imu.angular_velocity) - bias_;
  R_ = R_ * SO3::exp((w + correction) * dt);
  previous_ = imu;
  return true;
}

SO3 attitude_from_accel_mag(const std::vector<ImuSample>& imu, const std::vector<MagnetometerSample>& mag,
                            const TimeInterval& interval, const MagCalibration& calibration) {
  const LevellingResult lv = level(imu, interval);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (const auto& m : mag) {
    if (m.time < interval.begin || m.time > interval.end) continue;
    sum += calibration.apply(m.field);
    ++count;
  }
  if (count == 0) throw Error("attitude from accelerometer and magnetometer: no magnetometer reading in the interval");
  const double yaw = heading_from_magnetometer(sum / static_cast<double>(count), lv.roll, lv.pitch);
  return from_euler_zyx({yaw, lv.pitch, lv.roll});
}

}  // namespace fednav::ins
