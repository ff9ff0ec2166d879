#pragma once
// A synthetic ground-robot run for the fusion tests and benchmark (no simulator dependency): an
// analytic truth (zigzag or circle, 0.2-0.5 m/s, level), a 200 Hz IMU derived from it (perfect, or
// with white noise, random-walk biases and turn-on biases of the configured IMU), LiDAR-odometry
// fixes at 10 Hz, VO fixes at ~28.6 Hz = (1 + δk) × body velocity + white noise, and optional faults.
// Two LiDAR error models:
// - kGaussMarkov: truth + first-order Gauss-Markov drift + white noise (exactly what sub-filter 1
//   assumes);
// - kOdometry: a drifting odometry, the LiDAR module's real behaviour: the pose is integrated from
//   the true increments with a heading error that random-walks with the distance travelled
//   (σ_ψ √s), plus a position random walk with distance (σ_p √s), so the error grows with the
//   distance (≈ 1–1.5 % of it with the defaults); the velocity is the true one seen through the
//   drifted heading; white noise on top. matching_config() models it with the distance-driven drift
//   (LidarDriftModel::kDistanceWalk, its walks), paper-wls with the paper's Gauss-Markov stand-in.
// Fix times lie on the IMU grid unless `fix_time_offset` stamps them that much before the IMU
// sample they arrive with (their values then belong to their own time).

#include <fednav/core/euler.hpp>
#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/ins/imu_noise.hpp>
#include <fednav/ins/ins_state.hpp>

#include "support/random.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

namespace fednav::fusion::synthetic {

enum class Path { kZigzag, kCircle };

/// Truth at time t: position, velocity, acceleration (nav), yaw and yaw rate; the robot is level
/// and its x axis points along the velocity (non-holonomic base).
struct Truth {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double yaw_rate = 0.0;
};

inline Truth truth_at(Path path, double t) {
  Truth s;
  if (path == Path::kCircle) {
    // radius 3 m at 0.35 m/s, starting at the origin heading east
    const double r = 3.0, w = 0.35 / 3.0;
    s.p = {r * std::sin(w * t), r * (1.0 - std::cos(w * t)), 0.0};
    s.v = {r * w * std::cos(w * t), r * w * std::sin(w * t), 0.0};
    s.a = {-r * w * w * std::sin(w * t), r * w * w * std::cos(w * t), 0.0};
  } else {
    // forward at 0.3 m/s, lateral sine of 1.2 m amplitude and 30 s period: 0.30-0.39 m/s
    const double vx = 0.3, A = 1.2, W = 2.0 * std::numbers::pi / 30.0;
    s.p = {vx * t, A * std::sin(W * t), 0.0};
    s.v = {vx, A * W * std::cos(W * t), 0.0};
    s.a = {0.0, -A * W * W * std::sin(W * t), 0.0};
  }
  s.yaw = std::atan2(s.v.y(), s.v.x());
  s.yaw_rate = (s.v.x() * s.a.y() - s.v.y() * s.a.x()) / s.v.head<2>().squaredNorm();
  return s;
}

struct Window {
  double start = -1.0;    ///< s; < 0 = none
  double duration = 0.0;  ///< s
  [[nodiscard]] bool contains(double t) const { return start >= 0.0 && t >= start && t < start + duration; }
};

enum class LidarModel { kGaussMarkov, kOdometry };

struct Config {
  Path path = Path::kZigzag;
  double duration = 120.0;      ///< s
  double imu_rate = 200.0;      ///< Hz
  int lidar_every = 20;         ///< IMU samples per LiDAR fix (10 Hz)
  int visual_every = 7;         ///< IMU samples per VO fix (~28.6 Hz on the 200 Hz grid)
  bool imu_noise = true;        ///< false: a perfect IMU
  ins::ImuNoise noise;          ///< white noise and bias random walks
  double accel_turn_on = 0.02;  ///< m/s², σ of the turn-on accelerometer bias
  double gyro_turn_on = 0.001;  ///< rad/s, σ of the turn-on gyro bias
  // LiDAR odometry errors (what sub-filter 1 models): Gauss-Markov drift from zero + white noise
  double lidar_tau = 120.0;
  double lidar_pos_drift = 0.5;    ///< m, stationary σ of the position drift
  double lidar_vel_drift = 0.01;   ///< m/s
  double lidar_att_drift = 0.01;   ///< rad
  double lidar_pos_noise = 0.02;   ///< m
  double lidar_vel_noise = 0.05;   ///< m/s
  double lidar_att_noise = 0.005;  ///< rad
  LidarModel lidar_model = LidarModel::kGaussMarkov;
  double odometry_position_walk = 0.05;   ///< m/√m (kOdometry): position random walk per √(distance)
  double odometry_heading_walk = 0.0015;  ///< rad/√m (kOdometry): heading random walk per √(distance)
  double fix_time_offset = 0.0;           ///< s, in [0, 1/imu_rate): fixes stamped before their IMU sample
  // VO errors (what sub-filter 2 models)
  double scale_constant = 0.1;  ///< the random constant δk_c
  double scale_markov = 0.02;   ///< σ of δk_m
  double scale_tau = 60.0;      ///< s
  double visual_noise = 0.05;   ///< m/s per axis
  // faults
  Window camera_blackout;  ///< VO reports tracking lost
  /// LiDAR flags degeneracy (direction x) and its output slides at 0.2 m/s along x; the slide
  /// vanishes after the spell (kGaussMarkov) or stays in the odometry (kOdometry)
  Window lidar_degenerate;
  bool flag_degeneracy = true;  ///< false: the degenerate output is not flagged (χ² must catch it)
  /// the VO's scale collapses (a monocular failure it does not notice): its velocities are
  /// multiplied by collapsed_scale inside the window, tracking_ok stays true
  Window scale_collapse;
  double collapsed_scale = 0.1;
  unsigned seed = 1;
};

struct Scenario {
  std::vector<ImuSample> imu;
  std::vector<NavState> truth;  ///< at the IMU times
  std::vector<LidarFix> lidar;
  std::vector<VisualFix> visual;
  ins::InsState initial;                                      ///< the true state at t = 0 (zero bias estimates)
  Eigen::Vector3d accel_bias_true = Eigen::Vector3d::Zero();  ///< at t = 0, body
  Eigen::Vector3d gyro_bias_true = Eigen::Vector3d::Zero();
};

inline NavState nav_state_of(const Truth& s, double t) {
  NavState n;
  n.time = t;
  n.T_world_body = SE3(SO3::rot_z(s.yaw), s.p);
  n.v_world = s.v;
  n.angular_velocity_body = {0.0, 0.0, s.yaw_rate};
  n.acceleration_world = s.a;
  return n;
}

inline Scenario make_scenario(const Config& c) {
  Scenario out;
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> N(0.0, 1.0);
  auto randn3 = [&] { return test::draw3(N, rng); };
  const double dt = 1.0 / c.imu_rate;
  const int samples = static_cast<int>(std::lround(c.duration * c.imu_rate)) + 1;
  Eigen::Vector3d ba = c.imu_noise ? Eigen::Vector3d(c.accel_turn_on * randn3()) : Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = c.imu_noise ? Eigen::Vector3d(c.gyro_turn_on * randn3()) : Eigen::Vector3d::Zero();
  out.accel_bias_true = ba;
  out.gyro_bias_true = bg;
  const Eigen::Vector3d g_nav(0.0, 0.0, -9.80665);
  // LiDAR drift: [p(3), v(3), ypr(3)], starts at zero
  Eigen::Matrix<double, 9, 1> drift = Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Matrix<double, 9, 1> drift_sigma;
  drift_sigma << c.lidar_pos_drift, c.lidar_pos_drift, c.lidar_pos_drift, c.lidar_vel_drift, c.lidar_vel_drift,
      c.lidar_vel_drift, c.lidar_att_drift, c.lidar_att_drift, c.lidar_att_drift;
  const double lidar_dt = c.lidar_every * dt;
  const double lidar_phi = std::exp(-lidar_dt / c.lidar_tau);
  double scale_m = c.scale_markov * N(rng);
  const double visual_dt = c.visual_every * dt;
  const double scale_phi = std::exp(-visual_dt / c.scale_tau);
  Eigen::Vector3d degenerate_offset = Eigen::Vector3d::Zero();
  // kOdometry: integrated pose and its heading error
  Eigen::Vector3d odometry_p = truth_at(c.path, 0.0).p;
  Eigen::Vector3d previous_true_p = odometry_p;
  double heading_drift = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * dt;
    const Truth s = truth_at(c.path, t);
    const SO3 R = SO3::rot_z(s.yaw);
    out.truth.push_back(nav_state_of(s, t));
    ImuSample imu;
    imu.time = t;
    imu.angular_velocity = Eigen::Vector3d(0.0, 0.0, s.yaw_rate) + bg;
    imu.specific_force = R.inverse() * (s.a - g_nav) + ba;
    if (c.imu_noise) {
      imu.angular_velocity += c.noise.gyro_noise_density / std::sqrt(dt) * randn3();
      imu.specific_force += c.noise.accel_noise_density / std::sqrt(dt) * randn3();
      bg += c.noise.gyro_bias_random_walk * std::sqrt(dt) * randn3();
      ba += c.noise.accel_bias_random_walk * std::sqrt(dt) * randn3();
    }
    out.imu.push_back(imu);
    if (k > 0 && k % c.lidar_every == 0) {
      const double tf = t - c.fix_time_offset;
      const Truth sf = truth_at(c.path, tf);
      for (int i = 0; i < 9; ++i) {
        drift[i] = lidar_phi * drift[i] + drift_sigma[i] * std::sqrt(1.0 - lidar_phi * lidar_phi) * N(rng);
      }
      LidarFix fix;
      fix.time = tf;
      const bool degenerate = c.lidar_degenerate.contains(t);
      if (c.lidar_model == LidarModel::kOdometry) {
        const Eigen::Vector3d step = sf.p - previous_true_p;
        previous_true_p = sf.p;
        const double ds = step.head<2>().norm();
        heading_drift += c.odometry_heading_walk * std::sqrt(ds) * N(rng);
        odometry_p += SO3::rot_z(heading_drift) * step;
        odometry_p.head<2>() += c.odometry_position_walk * std::sqrt(ds) * test::draw2(N, rng);
        if (degenerate) odometry_p.x() += 0.2 * lidar_dt;  // the registration slides along the corridor, for good
        fix.p_nav = odometry_p + c.lidar_pos_noise * randn3();
        fix.v_nav = SO3::rot_z(heading_drift) * sf.v + c.lidar_vel_noise * randn3();
        if (degenerate) fix.v_nav.x() += 0.2;
        const Eigen::Vector3d ypr =
            Eigen::Vector3d(sf.yaw + heading_drift, drift[7], drift[8]) + c.lidar_att_noise * randn3();
        fix.R_nav_body = from_euler_zyx({ypr[0], ypr[1], ypr[2]});
      } else {
        fix.p_nav = sf.p + drift.head<3>() + c.lidar_pos_noise * randn3();
        fix.v_nav = sf.v + drift.segment<3>(3) + c.lidar_vel_noise * randn3();
        const Eigen::Vector3d ypr = Eigen::Vector3d(sf.yaw, 0.0, 0.0) + drift.tail<3>() + c.lidar_att_noise * randn3();
        fix.R_nav_body = from_euler_zyx({ypr[0], ypr[1], ypr[2]});
        if (degenerate) {
          degenerate_offset.x() += 0.2 * lidar_dt;  // the registration slides along the corridor
        } else {
          degenerate_offset.setZero();
        }
        fix.p_nav += degenerate_offset;
      }
      if (degenerate) {
        fix.degenerate = c.flag_degeneracy;
        if (c.flag_degeneracy) fix.degenerate_direction = Eigen::Vector3d::UnitX();
      }
      out.lidar.push_back(fix);
    }
    if (k > 0 && k % c.visual_every == 0) {
      scale_m = scale_phi * scale_m + c.scale_markov * std::sqrt(1.0 - scale_phi * scale_phi) * N(rng);
      const double tf = t - c.fix_time_offset;
      const Truth sf = truth_at(c.path, tf);
      VisualFix fix;
      fix.time = tf;
      fix.frame = VelocityFrame::kBody;
      const double collapse = c.scale_collapse.contains(t) ? c.collapsed_scale : 1.0;
      fix.velocity = collapse * (1.0 + c.scale_constant + scale_m) * (SO3::rot_z(sf.yaw).inverse() * sf.v) +
                     c.visual_noise * randn3();
      fix.tracking_ok = !c.camera_blackout.contains(t);
      if (!fix.tracking_ok) fix.velocity.setZero();
      out.visual.push_back(fix);
    }
  }
  const Truth s0 = truth_at(c.path, 0.0);
  out.initial.time = 0.0;
  out.initial.R_nav_body = SO3::rot_z(s0.yaw);
  out.initial.v_nav = s0.v;
  out.initial.p_nav = s0.p;
  return out;
}

/// The navigator settings that match a scenario's error statistics.
inline NavigatorConfig matching_config(const Config& c, MainFilterMode mode) {
  NavigatorConfig n;
  n.mode = mode;
  n.imu_noise = c.noise;
  n.initial.accel_bias = std::max(c.accel_turn_on, 1e-4);
  n.initial.gyro_bias = std::max(c.gyro_turn_on, 1e-5);
  n.lidar.tau = c.lidar_tau;
  n.lidar.position_drift_sigma = c.lidar_pos_drift;
  n.lidar.velocity_drift_sigma = c.lidar_vel_drift;
  n.lidar.attitude_drift_sigma = c.lidar_att_drift;
  n.lidar.position_noise = c.lidar_pos_noise;
  n.lidar.velocity_noise = c.lidar_vel_noise;
  n.lidar.attitude_noise = c.lidar_att_noise;
  if (c.lidar_model == LidarModel::kOdometry) {
    // a Gauss-Markov stand-in for the odometry's random walks over ~τ at ~0.35 m/s: σ² ≈ walk² · v τ / 2
    const double distance = 0.35 * c.lidar_tau / 2.0;
    n.lidar.position_drift_sigma =
        std::hypot(c.odometry_position_walk * std::sqrt(distance), c.odometry_heading_walk * std::pow(distance, 1.5));
    n.lidar.attitude_drift_sigma = std::max(c.lidar_att_drift, c.odometry_heading_walk * std::sqrt(distance));
    n.lidar.velocity_drift_sigma = std::max(c.lidar_vel_drift, 0.4 * n.lidar.attitude_drift_sigma);
    if (mode != MainFilterMode::kPaperWls) {
      // the odometry's own model: its walks per √m, the position fed by the heading error and the
      // velocity seen through it (paper-wls keeps the paper's Gauss-Markov stand-in above). The
      // odometry's velocity error is that heading term alone; a small residual keeps P_vv definite.
      // The stand-in's σ stay as the prior (initial_fraction of them) and for pitch and roll.
      n.lidar.drift_model = LidarDriftModel::kDistanceWalk;
      n.lidar.position_walk = c.odometry_position_walk;
      n.lidar.heading_walk = c.odometry_heading_walk;
      n.lidar.velocity_drift_sigma = 0.002;
    }
  }
  n.visual.scale_constant_sigma = std::max(0.2, std::abs(c.scale_constant) * 2.0);
  n.visual.scale_markov_sigma = c.scale_markov;
  n.visual.scale_tau = c.scale_tau;
  n.visual.velocity_noise = c.visual_noise;
  return n;
}

/// Errors of one run, sampled at every IMU time.
struct RunErrors {
  std::vector<double> horizontal;  ///< |p_xy − truth_xy|, m
  std::vector<FixReport> lidar_reports;
  std::vector<FixReport> visual_reports;
};

/// Feeds a scenario to a navigator in time order; `on_sample` (optional) sees the navigator and
/// the truth after every IMU sample (and after the fixes at that time).
inline RunErrors run(FederatedNavigator& nav, const Scenario& sc,
                     const std::function<void(const FederatedNavigator&, const NavState&)>& on_sample = {}) {
  RunErrors out;
  std::size_t li = 0, vi = 0;
  for (std::size_t k = 0; k < sc.imu.size(); ++k) {
    nav.add_imu(sc.imu[k]);
    const double t = sc.imu[k].time;
    while (li < sc.lidar.size() && sc.lidar[li].time <= t + 1e-9)
      out.lidar_reports.push_back(nav.add_lidar(sc.lidar[li++]));
    while (vi < sc.visual.size() && sc.visual[vi].time <= t + 1e-9)
      out.visual_reports.push_back(nav.add_visual(sc.visual[vi++]));
    const NavState est = nav.state();
    out.horizontal.push_back(
        (est.T_world_body.translation() - sc.truth[k].T_world_body.translation()).head<2>().norm());
    if (on_sample) on_sample(nav, sc.truth[k]);
  }
  return out;
}

inline double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace fednav::fusion::synthetic
