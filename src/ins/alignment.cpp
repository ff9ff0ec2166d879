#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/ins/alignment.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace fednav::ins {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d stack(const ImuSample& s) {
  Vector6d v;
  v << s.angular_velocity, s.specific_force;
  return v;
}

}  // namespace

std::vector<TimeInterval> detect_still_intervals(const std::vector<ImuSample>& imu, const StillDetectorConfig& c) {
  if (!(c.window > 0.0)) throw Error("still detector: window must be positive, got " + std::to_string(c.window));
  std::vector<TimeInterval> intervals;
  const std::size_t n = imu.size();
  if (n < 2) return intervals;
  // Prefix sums of the six channels and their squares: each window's mean and variance in O(1).
  std::vector<Vector6d> sum(n + 1, Vector6d::Zero());
  std::vector<Vector6d> sum2(n + 1, Vector6d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Vector6d v = stack(imu[i]);
    sum[i + 1] = sum[i] + v;
    sum2[i + 1] = sum2[i] + v.cwiseProduct(v);
  }
  if (!(c.mean_shift_max > 0.0)) throw Error("still detector: mean_shift_max must be positive");
  Eigen::Vector3d first_mean = Eigen::Vector3d::Zero();  // mean f of the current interval's first window
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    j = std::max(j, i);
    while (j < n && imu[j].time - imu[i].time < c.window) ++j;
    if (j == n) break;  // no full window left
    const double count = static_cast<double>(j - i + 1);
    const Vector6d mean = (sum[j + 1] - sum[i]) / count;
    const Vector6d var = ((sum2[j + 1] - sum2[i]) / count - mean.cwiseProduct(mean)).cwiseMax(0.0);
    const Vector6d sd = var.cwiseSqrt();
    const bool still = sd.head<3>().maxCoeff() <= c.gyro_std_max && sd.tail<3>().maxCoeff() <= c.accel_std_max &&
                       std::abs(mean.tail<3>().norm() - c.gravity) <= c.gravity_tolerance;
    if (!still) continue;
    const TimeInterval w{imu[i].time, imu[j].time};
    const bool continues = !intervals.empty() && w.begin <= intervals.back().end;
    if (continues && (mean.tail<3>() - first_mean).norm() > c.mean_shift_max) continue;
    if (continues) {
      intervals.back().end = std::max(intervals.back().end, w.end);
    } else {
      intervals.push_back(w);
      first_mean = mean.tail<3>();
    }
  }
  return intervals;
}

LevellingResult level(const std::vector<ImuSample>& imu, const TimeInterval& interval) {
  LevellingResult r;
  for (const ImuSample& s : imu) {
    if (s.time < interval.begin || s.time > interval.end) continue;
    r.mean_specific_force += s.specific_force;
    r.mean_angular_velocity += s.angular_velocity;
    ++r.samples;
  }
  if (r.samples == 0) {
    throw Error("levelling: no IMU sample in [" + std::to_string(interval.begin) + ", " + std::to_string(interval.end) +
                "] s");
  }
  r.mean_specific_force /= static_cast<double>(r.samples);
  r.mean_angular_velocity /= static_cast<double>(r.samples);
  const Eigen::Vector3d& f = r.mean_specific_force;
  if (f.norm() < 1.0) throw Error("levelling: mean specific force is near zero (free fall or no data)");
  // At rest f_b = Rᵀ [0, 0, g] = g [−sin θ, cos θ sin φ, cos θ cos φ] (Z-Y-X angles).
  r.roll = std::atan2(f.y(), f.z());
  r.pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  return r;
}

MagCalibration fit_mag_calibration_planar(const std::vector<MagnetometerSample>& mag) {
  if (mag.size() < 10) {
    throw Error("magnetometer calibration: need at least 10 readings, got " + std::to_string(mag.size()));
  }
  // Conic A x² + B xy + C y² + D x + E y = 1 by least squares, on readings centred for conditioning.
  Eigen::Vector2d centre0 = Eigen::Vector2d::Zero();
  for (const auto& m : mag) centre0 += m.field.head<2>();
  centre0 /= static_cast<double>(mag.size());
  double scale = 0.0;
  for (const auto& m : mag) scale = std::max(scale, (m.field.head<2>() - centre0).norm());
  if (!(scale > 0.0)) throw Error("magnetometer calibration: the readings do not vary (no rotation)");
  Eigen::MatrixXd M(static_cast<Eigen::Index>(mag.size()), 5);
  for (std::size_t i = 0; i < mag.size(); ++i) {
    const Eigen::Vector2d p = (mag[i].field.head<2>() - centre0) / scale;
    M.row(static_cast<Eigen::Index>(i)) << p.x() * p.x(), p.x() * p.y(), p.y() * p.y(), p.x(), p.y();
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(M.rows());
  const Eigen::VectorXd k = M.colPivHouseholderQr().solve(ones);
  Eigen::Matrix2d Q;
  Q << k(0), 0.5 * k(1), 0.5 * k(1), k(2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(Q);
  if (!(eig.eigenvalues().minCoeff() > 1e-6 * eig.eigenvalues().maxCoeff()) || !(eig.eigenvalues().minCoeff() > 0)) {
    throw Error(
        "magnetometer calibration: the readings do not lie on an ellipse (turn through at least half a circle)");
  }
  const Eigen::Vector2d c = -0.5 * Q.ldlt().solve(Eigen::Vector2d(k(3), k(4)));
  const double level = 1.0 + c.dot(Q * c);  // (p − c)ᵀ Q (p − c) = level
  if (!(level > 0.0)) throw Error("magnetometer calibration: degenerate ellipse fit");
  // Shape S = Q/level: semi-axes 1/√λ. The soft iron √S · r maps the ellipse to a circle of radius
  // r = √(a₁a₂), the geometric mean of the semi-axes (area preserved).
  const Eigen::Vector2d lambda = eig.eigenvalues() / level;
  const double r = 1.0 / std::sqrt(std::sqrt(lambda(0) * lambda(1)));
  const Eigen::Matrix2d sqrtS = eig.eigenvectors() * lambda.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  MagCalibration cal;
  cal.hard_iron.head<2>() = centre0 + scale * c;
  cal.soft_iron.topLeftCorner<2, 2>() = r * sqrtS;  // scale-free: r and √S both carry 1/scale
  return cal;
}

double heading_from_magnetometer(const Eigen::Vector3d& mag_body, double roll, double pitch, double declination) {
  // Remove the tilt: m_level = Ry(pitch) Rx(roll) m_body = Rz(yaw)ᵀ m_nav.
  const Eigen::Vector3d m = SO3::rot_y(pitch) * (SO3::rot_x(roll) * mag_body);
  if (std::hypot(m.x(), m.y()) < 1e-9) throw Error("magnetometer heading: no horizontal field component");
  // Magnetic north points at (sin D, cos D) in ENU, at angle π/2 − D from East.
  return wrap_angle(std::numbers::pi / 2.0 - declination - std::atan2(m.y(), m.x()));
}

AlignmentResult align_static(const std::vector<ImuSample>& imu, const std::vector<MagnetometerSample>& mag,
                             const AlignmentConfig& config) {
  const std::vector<TimeInterval> still = detect_still_intervals(imu, config.still);
  if (still.empty()) throw Error("static alignment: no still interval in the IMU data");
  AlignmentResult r;
  r.window = still.front();
  r.levelling = level(imu, r.window);
  if (config.initial_yaw) {
    r.yaw = *config.initial_yaw;
  } else {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    for (const auto& m : mag) {
      if (m.time < r.window.begin || m.time > r.window.end) continue;
      sum += config.mag_calibration.apply(m.field);
      ++count;
    }
    if (count == 0) throw Error("static alignment: no magnetometer reading inside the still interval");
    r.yaw = heading_from_magnetometer(sum / static_cast<double>(count), r.levelling.roll, r.levelling.pitch,
                                      config.declination);
    r.heading_from_magnetometer = true;
  }
  r.state.time = r.window.end;
  r.state.R_nav_body = from_euler_zyx({r.yaw, r.levelling.pitch, r.levelling.roll});
  if (config.estimate_gyro_bias) r.state.gyro_bias = r.levelling.mean_angular_velocity;
  return r;
}

}  // namespace fednav::ins
