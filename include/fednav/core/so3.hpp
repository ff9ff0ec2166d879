#pragma once
/// @file
/// SO(3), the group of 3D rotations, on Eigen.
///
/// Conventions (written once, used everywhere):
/// - Quaternions are Hamilton, as Eigen's: q = w + xi + yj + zk, R(q) v = q v q*.
/// - `exp` maps a rotation vector (axis * angle, rad) to a rotation; `log` is its inverse with the
///   angle in [0, π].
/// - Perturbations are on the right unless a name says otherwise: R ⊕ δ = R · exp(δ).
/// - A rotation named `R_a_b` takes vectors from frame b to frame a: v_a = R_a_b v_b.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fednav {

/// The skew-symmetric matrix [v×] such that [v×] w = v × w.
[[nodiscard]] Eigen::Matrix3d hat(const Eigen::Vector3d& v);

/// The vector of a skew-symmetric matrix: vee(hat(v)) = v.
[[nodiscard]] Eigen::Vector3d vee(const Eigen::Matrix3d& S);

/// A rotation in 3D, stored as a unit Hamilton quaternion.
class SO3 {
 public:
  /// The identity rotation.
  SO3() = default;
  /// From a quaternion; it is normalised.
  explicit SO3(const Eigen::Quaterniond& q);
  /// From a rotation matrix (orthonormalised through the quaternion).
  explicit SO3(const Eigen::Matrix3d& R);

  /// exp: rotation vector (rad) → rotation. Exact near zero (Taylor series below 1e-8 rad).
  [[nodiscard]] static SO3 exp(const Eigen::Vector3d& omega);
  /// Rotation about a unit axis by an angle (rad).
  [[nodiscard]] static SO3 from_axis_angle(const Eigen::Vector3d& axis, double angle);
  /// Rotations about the coordinate axes (rad).
  [[nodiscard]] static SO3 rot_x(double angle);
  [[nodiscard]] static SO3 rot_y(double angle);
  [[nodiscard]] static SO3 rot_z(double angle);

  /// log: rotation → rotation vector with |ω| in [0, π]. Stable near 0 and near π.
  [[nodiscard]] Eigen::Vector3d log() const;
  /// The inverse (transpose) rotation.
  [[nodiscard]] SO3 inverse() const;
  /// The rotation matrix.
  [[nodiscard]] Eigen::Matrix3d matrix() const;
  /// The unit quaternion (w ≥ 0 is not enforced; q and −q are the same rotation).
  [[nodiscard]] const Eigen::Quaterniond& quaternion() const { return q_; }
  /// The rotation angle in [0, π] (rad).
  [[nodiscard]] double angle() const;

  /// Composition: (a * b) v = a (b v).
  [[nodiscard]] SO3 operator*(const SO3& other) const;
  /// Rotates a vector.
  [[nodiscard]] Eigen::Vector3d operator*(const Eigen::Vector3d& v) const;

  /// Geodesic interpolation: a · exp(s · log(a⁻¹ b)), s in [0, 1] (slerp).
  [[nodiscard]] static SO3 interpolate(const SO3& a, const SO3& b, double s);

 private:
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
};

/// Left Jacobian of SO(3): exp(ω + δ) ≈ exp(J_l(ω) δ) exp(ω).
[[nodiscard]] Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& omega);
/// Inverse of the left Jacobian.
[[nodiscard]] Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& omega);
/// Right Jacobian of SO(3): exp(ω + δ) ≈ exp(ω) exp(J_r(ω) δ); J_r(ω) = J_l(−ω).
[[nodiscard]] Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& omega);
/// Inverse of the right Jacobian.
[[nodiscard]] Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& omega);

}  // namespace fednav
