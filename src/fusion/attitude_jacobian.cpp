#include <fednav/fusion/attitude_jacobian.hpp>

#include <fednav/core/euler.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::fusion {

Eigen::Vector3d euler_zyx_vector(const SO3& R) {
  const EulerZYX a = to_euler_zyx(R);
  return {a.yaw, a.pitch, a.roll};
}

Eigen::Matrix3d J_euler_wrt_left_rotation(const SO3& R) {
  const Eigen::Matrix3d C = R.matrix();
  const double c11 = C(0, 0);
  const double c21 = C(1, 0);
  const double c31 = C(2, 0);
  const double cos2 = std::max(c11 * c11 + c21 * c21, 1e-12);  // cos²θ
  const double cos_pitch = std::sqrt(cos2);
  Eigen::Matrix3d J;
  J << -c31 * c11 / cos2, -c31 * c21 / cos2, 1.0,  // δψ
      -c21 / cos_pitch, c11 / cos_pitch, 0.0,      // δθ
      c11 / cos2, c21 / cos2, 0.0;                 // δγ
  return J;
}

Eigen::Matrix3d J_euler_error_wrt_misalignment(const SO3& R_nav_body) { return -J_euler_wrt_left_rotation(R_nav_body); }

}  // namespace fednav::fusion
