#include <fednav/fusion/measurements.hpp>

#include <fednav/core/euler.hpp>
#include <fednav/fusion/attitude_jacobian.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace fednav::fusion {
namespace {

// The sub-block of a fix covariance for the measured rows, or the configured diagonal when the
// fix carries none (all zero) or one that is not positive definite.
template <int N>
Eigen::MatrixXd pick_covariance(const Eigen::Matrix<double, N, N>& given, const std::vector<int>& rows,
                                const Eigen::VectorXd& fallback_sigma) {
  const int m = static_cast<int>(rows.size());
  Eigen::MatrixXd R(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) R(i, j) = given(rows[i], rows[j]);
  const bool usable = R.allFinite() && !R.isZero(0.0) && Eigen::LLT<Eigen::MatrixXd>(R).info() == Eigen::Success;
  if (usable) return R;
  return fallback_sigma.array().square().matrix().asDiagonal();
}

}  // namespace

void GaussMarkovStates::discretize(double dt, Eigen::VectorXd& phi, Eigen::VectorXd& qd) const {
  const int n = size();
  phi.resize(n);
  qd.resize(n);
  for (int i = 0; i < n; ++i) {
    if (tau[i] <= 0.0) {
      phi[i] = 1.0;
      qd[i] = 0.0;
    } else {
      phi[i] = std::exp(-dt / tau[i]);
      qd[i] = sigma[i] * sigma[i] * (1.0 - std::exp(-2.0 * dt / tau[i]));
    }
  }
}

GaussMarkovStates lidar_error_states(const InsLayout& layout, const LidarErrorConfig& config) {
  GaussMarkovStates states;
  const int axes = layout.axes();
  for (int i = 0; i < axes; ++i) states.sigma.push_back(config.position_drift_sigma);
  for (int i = 0; i < axes; ++i) states.sigma.push_back(config.velocity_drift_sigma);
  for (int i = 0; i < 3; ++i) states.sigma.push_back(config.attitude_drift_sigma);
  states.tau.assign(states.sigma.size(), config.tau);
  for (double sigma : states.sigma) states.initial_sigma.push_back(config.initial_fraction * sigma);
  return states;
}

LocalTransition lidar_error_transition(const InsLayout& layout, const LidarErrorConfig& config,
                                       const Eigen::Vector3d& displacement, double distance,
                                       const Eigen::Vector3d& v_nav, double dt) {
  const GaussMarkovStates states = lidar_error_states(layout, config);
  const int n = states.size();
  Eigen::VectorXd phi, qd;
  states.discretize(dt, phi, qd);
  LocalTransition out;
  out.Phi = phi.asDiagonal();
  out.Q = qd.asDiagonal();
  if (config.drift_model == LidarDriftModel::kTimeGaussMarkov) return out;
  const int axes = layout.axes();
  const int p = 0, v = axes, psi = 2 * axes;  // X_L = [δp, δv, δψ, δθ, δγ]
  const double ds = std::max(distance, 0.0);
  // a Gauss–Markov decay in time on top of the walks: Φ = a, and the walk's variance over the step
  // shrinks by (1 − a²)/(2Δt/τ) (exact for a constant speed)
  double a = 1.0, g = 1.0;
  if (config.distance_tau > 0.0 && dt > 0.0) {
    a = std::exp(-dt / config.distance_tau);
    g = (1.0 - a * a) / (2.0 * dt / config.distance_tau);
  }
  const double q_psi = config.heading_walk * config.heading_walk * ds * g;
  const double q_p = config.position_walk * config.position_walk * ds * g;
  // [ẑ×] x = (−x_N, x_E, 0): a heading error δψ turns a displacement x by δψ [ẑ×] x
  auto z_cross = [&](const Eigen::Vector3d& x) {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(axes);
    r[0] = -x.y();
    r[1] = x.x();
    return r;
  };
  const Eigen::VectorXd K = z_cross(displacement);
  const Eigen::VectorXd J = z_cross(v_nav);
  // stage 1: δp and δψ over the step (δp is fed by the heading error along the displacement)
  Eigen::MatrixXd Phi1 = out.Phi;
  Eigen::MatrixXd Q1 = out.Q;
  Phi1.block(p, p, axes, axes) = a * Eigen::MatrixXd::Identity(axes, axes);
  Phi1.block(p, psi, axes, 1) = K;
  Phi1(psi, psi) = a;
  Q1.block(p, p, axes, axes) = q_p * Eigen::MatrixXd::Identity(axes, axes) + K * K.transpose() * (q_psi / 3.0);
  Q1.block(p, psi, axes, 1) = K * (q_psi / 2.0);
  Q1.block(psi, p, 1, axes) = K.transpose() * (q_psi / 2.0);
  Q1(psi, psi) = q_psi;
  // stage 2: the odometry's velocity is the velocity seen through its heading error at the end
  // of the step, δv = J δψ' + r (nothing of the previous δv remains)
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  M.block(v, v, axes, axes).setZero();
  M.block(v, psi, axes, 1) = J;
  out.Phi = M * Phi1;
  out.Q = M * Q1 * M.transpose();
  out.Q.block(v, v, axes, axes) +=
      config.velocity_drift_sigma * config.velocity_drift_sigma * Eigen::MatrixXd::Identity(axes, axes);
  out.Q = 0.5 * (out.Q + out.Q.transpose()).eval();
  return out;
}

GaussMarkovStates visual_scale_states(const VisualErrorConfig& config) {
  GaussMarkovStates states;
  states.tau = {0.0, config.scale_tau};
  states.sigma = {config.scale_constant_sigma, config.scale_markov_sigma};
  return states;
}

LinearMeasurement make_lidar_measurement(const InsLayout& layout, const ins::InsState& ins, const LidarFix& fix,
                                         const LidarErrorConfig& config, int local_offset, int n_total) {
  const int axes = layout.axes();
  const int m = 2 * axes + 3;
  LinearMeasurement meas;
  meas.z.resize(m);
  meas.H = Eigen::MatrixXd::Zero(m, n_total);
  std::vector<int> cov_rows;  // rows of the fix's 9x9 covariance, [p(3), v(3), ypr(3)]
  Eigen::VectorXd fallback(m);
  for (int a = 0; a < axes; ++a) {
    meas.z[a] = ins.p_nav[a] - fix.p_nav[a];  // eq. 12, position rows
    meas.H(a, layout.position[a]) = 1.0;
    cov_rows.push_back(a);
    fallback[a] = config.position_noise;
  }
  for (int a = 0; a < axes; ++a) {
    meas.z[axes + a] = ins.v_nav[a] - fix.v_nav[a];  // eq. 12, velocity rows
    meas.H(axes + a, layout.velocity[a]) = 1.0;
    cov_rows.push_back(3 + a);
    fallback[axes + a] = config.velocity_noise;
  }
  // eq. 13: heading, pitch, roll differences, wrapped, mapped from φ through the DCM
  const Eigen::Vector3d euler_ins = euler_zyx_vector(ins.R_nav_body);
  const Eigen::Vector3d euler_lidar = euler_zyx_vector(fix.R_nav_body);
  for (int k = 0; k < 3; ++k) {
    meas.z[2 * axes + k] = wrap_angle(euler_ins[k] - euler_lidar[k]);
    cov_rows.push_back(6 + k);
    fallback[2 * axes + k] = config.attitude_noise;
  }
  meas.H.block(2 * axes, layout.attitude, 3, 3) = J_euler_error_wrt_misalignment(ins.R_nav_body);
  meas.H.block(0, local_offset, m, m) = -Eigen::MatrixXd::Identity(m, m);  // −I₇ (eq. 12)
  meas.R = pick_covariance<9>(fix.covariance, cov_rows, fallback);
  if (fix.degenerate && config.degenerate_handling == DegeneracyHandling::kInflate) {
    const Eigen::MatrixXd D = degenerate_axes(layout, fix);  // the registration may slide along D
    const double v = degenerate_slide_rate(layout, fix, D, config);
    const double q = v * v;
    meas.R.block(axes, axes, axes, axes) += q * D * D.transpose();
  }
  return meas;
}

Eigen::Matrix<double, 9, 9> lidar_fix_covariance(const Eigen::Matrix<double, 6, 6>& pose_covariance,
                                                 const SO3& R_nav_body,
                                                 const std::optional<Eigen::Matrix3d>& previous_position_covariance,
                                                 double dt) {
  constexpr double kUnknownVelocitySigma = 10.0;  // m/s: no velocity information
  // the fix's error rows [δp_k, δv_k, δeuler_k] as a linear map A of [δp_k, ε_k, δp_k−1] ~ N(0, S)
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  Matrix9d A = Matrix9d::Zero();
  Matrix9d S = Matrix9d::Zero();
  S.topLeftCorner<6, 6>() = pose_covariance;
  A.block<3, 3>(0, 0).setIdentity();
  A.block<3, 3>(6, 3) = J_euler_wrt_left_rotation(R_nav_body);
  const bool differenced = previous_position_covariance.has_value() && dt > 0.0;
  if (differenced) {
    S.block<3, 3>(6, 6) = *previous_position_covariance;
    A.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity() / dt;
    A.block<3, 3>(3, 6) = -Eigen::Matrix3d::Identity() / dt;
  }
  Matrix9d P = A * S * A.transpose();
  if (!differenced) P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * (kUnknownVelocitySigma * kUnknownVelocitySigma);
  return 0.5 * (P + P.transpose());
}

Eigen::MatrixXd degenerate_axes(const InsLayout& layout, const LidarFix& fix) {
  const int axes = layout.axes();
  Eigen::Vector3d d = fix.degenerate_direction;
  d.z() = 0.0;  // a ground robot's registration degenerates horizontally
  if (!d.allFinite() || d.norm() < 1e-9) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(axes, 2);
    D(0, 0) = 1.0;
    D(1, 1) = 1.0;
    return D;
  }
  d.normalize();
  Eigen::MatrixXd D(axes, 1);
  for (int a = 0; a < axes; ++a) D(a, 0) = d[a];
  return D;
}

double degenerate_slide_rate(const InsLayout& layout, const LidarFix& fix, const Eigen::MatrixXd& D,
                             const LidarErrorConfig& config) {
  const Eigen::VectorXd v = fix.v_nav.head(layout.axes());
  const double own = D.rows() == v.size() && v.allFinite() ? (D.transpose() * v).norm() : 0.0;
  return config.degenerate_slide_speed + own;
}

LinearMeasurement make_visual_measurement(const InsLayout& layout, const ins::InsState& ins, const VisualFix& fix,
                                          const VisualErrorConfig& config, int scale_offset, int n_total) {
  const int axes = layout.axes();
  const Eigen::Vector3d v_vo_nav =
      fix.frame == VelocityFrame::kBody ? Eigen::Vector3d(ins.R_nav_body * fix.velocity) : fix.velocity;
  const Eigen::Vector3d v = ins.v_nav;  // linearisation point of −[v×]φ and −v δk
  const Eigen::Matrix3d minus_v_hat = -hat(v);
  LinearMeasurement meas;
  meas.z.resize(axes);
  meas.H = Eigen::MatrixXd::Zero(axes, n_total);
  std::vector<int> cov_rows;
  for (int a = 0; a < axes; ++a) {
    meas.z[a] = ins.v_nav[a] - v_vo_nav[a];  // eq. 16
    meas.H(a, layout.velocity[a]) = 1.0;     // eq. 17: I on δv
    if (fix.frame == VelocityFrame::kBody) {
      for (int k = 0; k < 3; ++k) meas.H(a, layout.attitude + k) = minus_v_hat(a, k);  // −[v×] on φ
    }
    meas.H(a, scale_offset) = -v[a];      // −v on δk_c
    meas.H(a, scale_offset + 1) = -v[a];  // −v on δk_m
    cov_rows.push_back(a);
  }
  Eigen::Matrix3d cov = fix.covariance;
  if (fix.frame == VelocityFrame::kBody && !cov.isZero(0.0)) {
    const Eigen::Matrix3d C = ins.R_nav_body.matrix();
    cov = C * cov * C.transpose();  // body-axis covariance into nav axes
  }
  meas.R = pick_covariance<3>(cov, cov_rows, Eigen::VectorXd::Constant(axes, config.velocity_noise));
  return meas;
}

GaussMarkovStates odometry_error_states(const OdometryErrorConfig& config, bool absolute_aiding) {
  const bool estimated = config.calibration == OdometerCalibration::kEstimated ||
                         (config.calibration == OdometerCalibration::kWithAbsoluteAiding && absolute_aiding);
  constexpr double kHeld = 1e-6;  // σ of a held state: kept at 0, the filter stays regular
  GaussMarkovStates states;
  states.tau = {0.0, 0.0};
  states.sigma = {estimated ? config.scale_sigma : kHeld, estimated ? config.mounting_yaw_sigma : kHeld};
  return states;
}

int gnss_axes(const InsLayout& layout, const GnssErrorConfig& config) {
  return config.axes == GnssAxes::kAll ? layout.axes() : 2;
}

GaussMarkovStates gnss_error_states(const InsLayout& layout, const GnssErrorConfig& config) {
  GaussMarkovStates states;
  for (int a = 0; a < gnss_axes(layout, config); ++a) {
    states.tau.push_back(config.bias_tau);
    states.sigma.push_back(a < 2 ? config.bias_sigma : config.bias_vertical_sigma);
  }
  states.tau.push_back(0.0);  // δα
  states.sigma.push_back(config.frame_yaw_sigma);
  return states;
}

LinearMeasurement make_odometry_measurement(const InsLayout& layout, const ins::InsState& ins, const OdometryFix& fix,
                                            const OdometryErrorConfig& config, int odometry_offset, int n_total) {
  const int axes = layout.axes();
  const Eigen::Matrix3d C = ins.R_nav_body.matrix();
  const Eigen::Vector3d v_odo_nav = C * fix.velocity;
  const Eigen::Vector3d v = ins.v_nav;  // linearisation point
  const Eigen::Matrix3d minus_v_hat = -hat(v);
  const Eigen::Vector3d u_cross_v = (C * fix.up_body).cross(v);
  LinearMeasurement meas;
  meas.z.resize(axes);
  meas.H = Eigen::MatrixXd::Zero(axes, n_total);
  std::vector<int> rows;
  for (int a = 0; a < axes; ++a) {
    meas.z[a] = ins.v_nav[a] - v_odo_nav[a];
    meas.H(a, layout.velocity[a]) = 1.0;
    for (int k = 0; k < 3; ++k) meas.H(a, layout.attitude + k) = minus_v_hat(a, k);
    meas.H(a, odometry_offset) = -v[a];             // δs
    meas.H(a, odometry_offset + 1) = u_cross_v[a];  // δψ_m
    rows.push_back(a);
  }
  const Eigen::Matrix3d cov =
      fix.covariance.isZero(0.0) ? fix.covariance : Eigen::Matrix3d(C * fix.covariance * C.transpose());
  meas.R = pick_covariance<3>(cov, rows, Eigen::VectorXd::Constant(axes, config.velocity_noise));
  return meas;
}

LinearMeasurement make_gnss_measurement(const InsLayout& layout, const ins::InsState& ins, const GnssPositionFix& fix,
                                        const GnssErrorConfig& config, int gnss_offset, int n_total) {
  const int axes = gnss_axes(layout, config);
  const Eigen::Vector3d lever_nav = ins.R_nav_body * fix.lever_arm_body;
  const Eigen::Matrix3d lever_hat = hat(lever_nav);
  const Eigen::Vector3d yaw_lever(-fix.from_origin.y(), fix.from_origin.x(), 0.0);  // [ẑ×] d
  LinearMeasurement meas;
  meas.z.resize(axes);
  meas.H = Eigen::MatrixXd::Zero(axes, n_total);
  std::vector<int> rows;
  for (int a = 0; a < axes; ++a) {
    meas.z[a] = ins.p_nav[a] + lever_nav[a] - fix.p_nav[a];
    meas.H(a, layout.position[a]) = 1.0;
    for (int k = 0; k < 3; ++k) meas.H(a, layout.attitude + k) = lever_hat(a, k);
    meas.H(a, gnss_offset + a) = -1.0;              // b
    meas.H(a, gnss_offset + axes) = -yaw_lever[a];  // δα
    rows.push_back(a);
  }
  meas.R = pick_covariance<3>(fix.covariance, rows, Eigen::VectorXd::Constant(axes, config.position_noise));
  return meas;
}

LinearMeasurement make_attitude_measurement(const InsLayout& layout, const ins::InsState& ins, const AttitudeFix& fix,
                                            double sigma, int n_total) {
  LinearMeasurement meas;
  meas.z = -(ins.R_nav_body * fix.R_nav_body.inverse()).log();
  meas.H = Eigen::MatrixXd::Zero(3, n_total);
  for (int k = 0; k < 3; ++k) meas.H(k, layout.attitude + k) = 1.0;
  meas.R = pick_covariance<3>(fix.covariance, {0, 1, 2}, Eigen::VectorXd::Constant(3, sigma));
  return meas;
}

}  // namespace fednav::fusion
