#pragma once
/// @file
/// SE(3), rigid-body motions, on Eigen. A pose named `T_a_b` takes points from frame b to frame a:
/// p_a = T_a_b p_b, and T_a_c = T_a_b * T_b_c.
///
/// The tangent vector is ordered ξ = [ρ; φ] (translation part first, then rotation), and
/// exp(ξ) = [exp(φ), J_l(φ) ρ; 0, 1] as in Sophus. The constructor `SE3(R, t)` is the usual way to
/// build a pose; `exp` is for perturbations and interpolation.

#include <fednav/core/so3.hpp>

#include <Eigen/Core>

namespace fednav {

/// 6-vector of se(3): translation part (m) first, then rotation vector (rad).
using Vector6d = Eigen::Matrix<double, 6, 1>;
/// 6x6 matrix (covariances, adjoints, Jacobians on SE(3)).
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A rigid-body motion: rotation then translation, p' = R p + t.
class SE3 {
 public:
  /// The identity motion.
  SE3() = default;
  SE3(const SO3& rotation, const Eigen::Vector3d& translation) : rotation_(rotation), translation_(translation) {}
  /// From a 4x4 homogeneous matrix (its rotation block is orthonormalised).
  explicit SE3(const Eigen::Matrix4d& T);

  /// exp: ξ = [ρ; φ] → motion.
  [[nodiscard]] static SE3 exp(const Vector6d& xi);
  /// log: motion → ξ = [ρ; φ]; log(exp(ξ)) = ξ for |φ| < π.
  [[nodiscard]] Vector6d log() const;

  [[nodiscard]] SE3 inverse() const;
  [[nodiscard]] Eigen::Matrix4d matrix() const;
  /// The 3x4 matrix [R | t] (KITTI pose format).
  [[nodiscard]] Eigen::Matrix<double, 3, 4> matrix3x4() const;
  /// Adjoint: Ad(T) ξ = log(T exp(ξ) T⁻¹).
  [[nodiscard]] Matrix6d adjoint() const;

  [[nodiscard]] const SO3& rotation() const { return rotation_; }
  [[nodiscard]] const Eigen::Vector3d& translation() const { return translation_; }
  SO3& rotation() { return rotation_; }
  Eigen::Vector3d& translation() { return translation_; }

  [[nodiscard]] SE3 operator*(const SE3& other) const;
  [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3d& p) const;

  /// Interpolation on the group: a · exp(s · log(a⁻¹ b)), s in [0, 1].
  [[nodiscard]] static SE3 interpolate(const SE3& a, const SE3& b, double s);

 private:
  SO3 rotation_;
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
};

}  // namespace fednav
