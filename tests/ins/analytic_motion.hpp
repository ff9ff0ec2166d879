#pragma once
// Analytic trajectories for the INS tests: position and Z-Y-X Euler angles are sums of sines with
// closed-form derivatives, so the perfect IMU (body rate and specific force) is exact at any time.

#include <fednav/core/euler.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/ins/ins_state.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace fednav::test {

/// a·sin(w t + phase) + rate·t + offset, with its first and second derivatives.
struct Wave {
  double a = 0, w = 0, phase = 0, rate = 0, offset = 0;
  [[nodiscard]] double value(double t) const { return a * std::sin(w * t + phase) + rate * t + offset; }
  [[nodiscard]] double d1(double t) const { return a * w * std::cos(w * t + phase) + rate; }
  [[nodiscard]] double d2(double t) const { return -a * w * w * std::sin(w * t + phase); }
};

/// A body moving along x/y/z waves with yaw/pitch/roll waves, under gravity g (ENU, z up).
struct AnalyticMotion {
  std::array<Wave, 3> position;  // E, N, U
  Wave yaw, pitch, roll;
  double gravity = 9.80665;

  [[nodiscard]] ins::InsState state(double t) const {
    ins::InsState s;
    s.time = t;
    s.R_nav_body = from_euler_zyx({yaw.value(t), pitch.value(t), roll.value(t)});
    for (int i = 0; i < 3; ++i) {
      s.p_nav(i) = position[static_cast<std::size_t>(i)].value(t);
      s.v_nav(i) = position[static_cast<std::size_t>(i)].d1(t);
    }
    return s;
  }

  [[nodiscard]] ImuSample imu(double t) const {
    const double y = yaw.value(t), p = pitch.value(t), r = roll.value(t);
    const double yd = yaw.d1(t), pd = pitch.d1(t), rd = roll.d1(t);
    ImuSample s;
    s.time = t;
    // Body rate of R = Rz(yaw) Ry(pitch) Rx(roll).
    s.angular_velocity = Eigen::Vector3d(rd - yd * std::sin(p), pd * std::cos(r) + yd * std::cos(p) * std::sin(r),
                                         -pd * std::sin(r) + yd * std::cos(p) * std::cos(r));
    Eigen::Vector3d a_nav;
    for (int i = 0; i < 3; ++i) a_nav(i) = position[static_cast<std::size_t>(i)].d2(t);
    const SO3 R = from_euler_zyx({y, p, r});
    s.specific_force = R.inverse() * (a_nav + Eigen::Vector3d(0, 0, gravity));  // f = Rᵀ (a − g)
    return s;
  }
};

/// A smooth test trajectory with rotation about all axes and accelerations of about 1 m/s².
inline AnalyticMotion smooth_motion() {
  AnalyticMotion m;
  m.position = {Wave{2.0, 0.5, 0.0, 0.3, 0.0}, Wave{1.5, 0.4, 1.0, 0.1, 0.0}, Wave{0.3, 0.7, 0.5, 0.0, 1.0}};
  m.yaw = Wave{0.8, 0.3, 0.0, 0.2, 0.1};
  m.pitch = Wave{0.2, 0.9, 0.4, 0.0, 0.0};
  m.roll = Wave{0.25, 1.1, 0.3, 0.0, 0.0};
  return m;
}

}  // namespace fednav::test
