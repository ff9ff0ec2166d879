#include <fednav/core/euler.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fednav {

SO3 from_euler_zyx(const EulerZYX& a) { return SO3::rot_z(a.yaw) * SO3::rot_y(a.pitch) * SO3::rot_x(a.roll); }

EulerZYX to_euler_zyx(const SO3& rotation) {
  const Eigen::Matrix3d R = rotation.matrix();
  EulerZYX a;
  const double sin_pitch = std::clamp(-R(2, 0), -1.0, 1.0);
  a.pitch = std::asin(sin_pitch);
  if (std::abs(sin_pitch) > 1.0 - 1e-12) {
    // Gimbal lock: yaw and roll turn about the same axis; put all of it into yaw.
    a.roll = 0.0;
    a.yaw = std::atan2(-R(0, 1), R(1, 1));
  } else {
    a.roll = std::atan2(R(2, 1), R(2, 2));
    a.yaw = std::atan2(R(1, 0), R(0, 0));
  }
  return a;
}

double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle + std::numbers::pi, two_pi);
  if (wrapped <= 0.0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

}  // namespace fednav
