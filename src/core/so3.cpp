#include <fednav/core/so3.hpp>

#include <cmath>

namespace fednav {
namespace {
constexpr double kSmallAngle = 1e-8;
}

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return S;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

SO3::SO3(const Eigen::Quaterniond& q) : q_(q.normalized()) {}

SO3::SO3(const Eigen::Matrix3d& R) : q_(Eigen::Quaterniond(R).normalized()) {}

SO3 SO3::exp(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const double half = 0.5 * theta;
  double w = 0.0;
  double k = 0.0;  // sin(θ/2)/θ
  if (theta < kSmallAngle) {
    const double theta2 = theta * theta;
    w = 1.0 - theta2 / 8.0;
    k = 0.5 - theta2 / 48.0;
  } else {
    w = std::cos(half);
    k = std::sin(half) / theta;
  }
  return SO3(Eigen::Quaterniond(w, k * omega.x(), k * omega.y(), k * omega.z()));
}

SO3 SO3::from_axis_angle(const Eigen::Vector3d& axis, double angle) { return exp(axis.normalized() * angle); }
SO3 SO3::rot_x(double angle) { return exp(Eigen::Vector3d::UnitX() * angle); }
SO3 SO3::rot_y(double angle) { return exp(Eigen::Vector3d::UnitY() * angle); }
SO3 SO3::rot_z(double angle) { return exp(Eigen::Vector3d::UnitZ() * angle); }

Eigen::Vector3d SO3::log() const {
  // Use the hemisphere w >= 0 so that the angle is in [0, π]; atan2 keeps precision near 0 and π.
  Eigen::Quaterniond q = q_;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < kSmallAngle) {
    return 2.0 * v / q.w() * (1.0 - s * s / (3.0 * q.w() * q.w()));
  }
  const double theta = 2.0 * std::atan2(s, q.w());
  return v * (theta / s);
}

SO3 SO3::inverse() const { return SO3(q_.conjugate()); }
Eigen::Matrix3d SO3::matrix() const { return q_.toRotationMatrix(); }
double SO3::angle() const { return log().norm(); }
SO3 SO3::operator*(const SO3& other) const { return SO3(q_ * other.q_); }
Eigen::Vector3d SO3::operator*(const Eigen::Vector3d& v) const { return q_ * v; }

SO3 SO3::interpolate(const SO3& a, const SO3& b, double s) { return a * exp(s * (a.inverse() * b).log()); }

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = hat(omega);
  if (theta < 1e-5) {
    return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  }
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = hat(omega);
  if (theta < 1e-5) {
    return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  }
  const double half = 0.5 * theta;
  const double cot_half = std::cos(half) / std::sin(half);
  return Eigen::Matrix3d::Identity() - 0.5 * W + (1.0 - half * cot_half) / (theta * theta) * W * W;
}

Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& omega) { return so3_left_jacobian(-omega); }
Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& omega) { return so3_left_jacobian_inverse(-omega); }

}  // namespace fednav
