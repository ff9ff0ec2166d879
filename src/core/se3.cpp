#include <fednav/core/se3.hpp>

namespace fednav {

SE3::SE3(const Eigen::Matrix4d& T)
    : rotation_(Eigen::Matrix3d(T.topLeftCorner<3, 3>())), translation_(T.topRightCorner<3, 1>()) {}

SE3 SE3::exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return {SO3::exp(phi), so3_left_jacobian(phi) * rho};
}

Vector6d SE3::log() const {
  const Eigen::Vector3d phi = rotation_.log();
  Vector6d xi;
  xi.head<3>() = so3_left_jacobian_inverse(phi) * translation_;
  xi.tail<3>() = phi;
  return xi;
}

SE3 SE3::inverse() const {
  const SO3 R_inv = rotation_.inverse();
  return {R_inv, -(R_inv * translation_)};
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation_.matrix();
  T.topRightCorner<3, 1>() = translation_;
  return T;
}

Eigen::Matrix<double, 3, 4> SE3::matrix3x4() const { return matrix().topRows<3>(); }

Matrix6d SE3::adjoint() const {
  const Eigen::Matrix3d R = rotation_.matrix();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = hat(translation_) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  return Ad;
}

SE3 SE3::operator*(const SE3& other) const {
  return {rotation_ * other.rotation_, rotation_ * other.translation_ + translation_};
}

Eigen::Vector3d SE3::operator*(const Eigen::Vector3d& p) const { return rotation_ * p + translation_; }

SE3 SE3::interpolate(const SE3& a, const SE3& b, double s) { return a * exp(s * (a.inverse() * b).log()); }

}  // namespace fednav
