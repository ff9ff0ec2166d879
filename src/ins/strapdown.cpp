#include <fednav/core/error.hpp>
#include <fednav/ins/strapdown.hpp>

#include <cmath>
#include <string>

namespace fednav::ins {
namespace {

bool finite(const ImuSample& s) {
  return std::isfinite(s.time) && s.angular_velocity.allFinite() && s.specific_force.allFinite();
}

bool saturated(const ImuSample& s, const StrapdownConfig& c) {
  const bool gyro = c.gyro_range > 0.0 && s.angular_velocity.cwiseAbs().maxCoeff() >= c.gyro_range;
  const bool accel = c.accel_range > 0.0 && s.specific_force.cwiseAbs().maxCoeff() >= c.accel_range;
  return gyro || accel;
}

bool finite(const InsState& s) {
  return std::isfinite(s.time) && s.v_nav.allFinite() && s.p_nav.allFinite() && s.accel_bias.allFinite() &&
         s.gyro_bias.allFinite() && s.R_nav_body.quaternion().coeffs().allFinite();
}

}  // namespace

Strapdown::Strapdown(const StrapdownConfig& config, const InsState& initial)
    : config_(config),
      state_(initial),
      gravity_nav_(gravity_nav(config.frame)),
      earth_rate_nav_(earth_rate_nav(config.frame)),
      initial_height_(initial.p_nav.z()) {
  if (!(config.nominal_period > 0.0) || !std::isfinite(config.nominal_period)) {
    throw Error("strapdown: nominal_period must be positive, got " + std::to_string(config.nominal_period));
  }
  if (!(config.gap_factor > 1.0)) {
    throw Error("strapdown: gap_factor must be greater than 1, got " + std::to_string(config.gap_factor));
  }
  if (!finite(initial)) throw Error("strapdown: the initial state is not finite");
  if (config.hold_vertical) {
    state_.v_nav.z() = 0.0;
  }
}

void Strapdown::reset(const InsState& state) {
  if (!finite(state)) throw Error("strapdown: reset to a state that is not finite");
  state_ = state;
  initial_height_ = state.p_nav.z();
  // The kept samples anchor the rate model at the state's time; a reset to another time drops them.
  if (previous_ && previous_->time != state.time) {
    previous_.reset();
    previous2_.reset();
  }
}

bool Strapdown::settle_non_step(const ImuSample& sample, double dt, StepStatus& status) {
  if (!finite(sample)) {
    status.outcome = StepOutcome::kRefusedNonFinite;
    ++stats_.refused_non_finite;
    return true;
  }
  if (dt < 0.0) {
    status.outcome = StepOutcome::kRefusedOutOfOrder;
    ++stats_.refused_out_of_order;
    return true;
  }
  if (dt != 0.0) return false;
  if (previous_) {
    status.outcome = StepOutcome::kRefusedDuplicate;
    ++stats_.refused_duplicate;
    return true;
  }
  status.outcome = StepOutcome::kStarted;
  status.saturated = saturated(sample, config_);
  if (status.saturated) ++stats_.saturated;
  previous_ = sample;
  return true;
}

void Strapdown::bridge_gap(const Endpoints& e, double dt) {
  const int steps = static_cast<int>(std::ceil(dt / config_.nominal_period));
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    const double a = static_cast<double>(i) / steps;
    const Polynomial model{e.w0 + a * (e.w1 - e.w0), (e.w1 - e.w0) / dt, Eigen::Vector3d::Zero(),
                           e.f0 + a * (e.f1 - e.f0), (e.f1 - e.f0) / dt, Eigen::Vector3d::Zero()};
    integrate(model, h);
  }
}

Strapdown::Polynomial Strapdown::step_model(const Endpoints& e, const ImuSample& start, double dt) const {
  Polynomial model{e.w0, (e.w1 - e.w0) / dt, Eigen::Vector3d::Zero(),
                   e.f0, (e.f1 - e.f0) / dt, Eigen::Vector3d::Zero()};
  if (!previous2_) return model;
  // Quadratic through τ = −h, 0, T: x(τ) = x0 + b τ + c τ², c = (d1 h + dm T) / (T h (T + h)).
  const double h = start.time - previous2_->time;
  const Eigen::Vector3d dw1 = e.w1 - e.w0;
  const Eigen::Vector3d dwm = (previous2_->angular_velocity - state_.gyro_bias) - e.w0;
  const Eigen::Vector3d df1 = e.f1 - e.f0;
  const Eigen::Vector3d dfm = (previous2_->specific_force - state_.accel_bias) - e.f0;
  const double denom = dt * h * (dt + h);
  model.w2 = (dw1 * h + dwm * dt) / denom;
  model.w1 = (dw1 - model.w2 * dt * dt) / dt;
  model.f2 = (df1 * h + dfm * dt) / denom;
  model.f1 = (df1 - model.f2 * dt * dt) / dt;
  return model;
}

StepStatus Strapdown::propagate(const ImuSample& sample) {
  StepStatus status;
  const double dt = sample.time - state_.time;
  if (settle_non_step(sample, dt, status)) return status;
  status.saturated = saturated(sample, config_);
  if (status.saturated) ++stats_.saturated;
  status.dt = dt;
  // Bias-compensated samples k−1 (or k itself when there is none: the rate is held) and k.
  const ImuSample& start = previous_ ? *previous_ : sample;
  const Endpoints e{start.angular_velocity - state_.gyro_bias, start.specific_force - state_.accel_bias,
                    sample.angular_velocity - state_.gyro_bias, sample.specific_force - state_.accel_bias};
  if (dt > config_.gap_factor * config_.nominal_period) {
    status.gap_bridged = true;
    ++stats_.gaps_bridged;
    stats_.bridged_time += dt;
    bridge_gap(e, dt);
    previous2_.reset();
  } else {
    integrate(step_model(e, start, dt), dt);
    previous2_ = previous_;
  }
  state_.time = sample.time;
  previous_ = sample;
  ++stats_.propagated;
  return status;
}

void Strapdown::integrate(const Polynomial& m, double T) {
  const double T2 = T * T;
  const double T3 = T2 * T;
  const double T4 = T3 * T;

  // Attitude: φ = Δθ + ½∫α×ω; for ω = w0 + w1 τ + w2 τ², ∫α×ω = w0×w1 T³/6 + w0×w2 T⁴/6 + w1×w2 T⁵/30.
  const Eigen::Vector3d dtheta = m.w0 * T + m.w1 * (T2 / 2.0) + m.w2 * (T3 / 3.0);
  const Eigen::Vector3d coning =
      0.5 * (m.w0.cross(m.w1) * (T3 / 6.0) + m.w0.cross(m.w2) * (T4 / 6.0) + m.w1.cross(m.w2) * (T4 * T / 30.0));
  const Eigen::Vector3d phi = dtheta + coning;

  // Velocity and position increments in the body frame at t_{k−1}: 3-point Gauss–Legendre quadrature
  // of exp([α(τ)×]) f(τ) (exact for polynomials of degree 5; exp to second order in α ≈ ωT).
  constexpr double kNode = 0.38729833462074170;  // √(3/5) / 2
  constexpr double kNodes[3] = {0.5 - kNode, 0.5, 0.5 + kNode};
  constexpr double kWeights[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  Eigen::Vector3d dv_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp_body = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double tau = kNodes[i] * T;
    const double tau2 = tau * tau;
    const Eigen::Vector3d alpha = m.w0 * tau + m.w1 * (tau2 / 2.0) + m.w2 * (tau2 * tau / 3.0);
    const Eigen::Vector3d f = m.f0 + m.f1 * tau + m.f2 * tau2;
    const Eigen::Vector3d af = alpha.cross(f);
    const Eigen::Vector3d rotated = f + af + 0.5 * alpha.cross(af);
    dv_body += (kWeights[i] * T) * rotated;
    dp_body += (kWeights[i] * T * (T - tau)) * rotated;
  }

  const Eigen::Matrix3d R0 = state_.R_nav_body.matrix();
  const Eigen::Vector3d v0 = state_.v_nav;
  const Eigen::Vector3d a_nav = gravity_nav_ - 2.0 * earth_rate_nav_.cross(v0);  // gravity and Coriolis
  // The nav frame turns by −ω_ie τ during the step: C(τ) = exp(−[ω_ie τ×]) R0 exp(α(τ)), which to first
  // order in ω_ie takes ½T ω_ie × (velocity increment) and T/3 ω_ie × (position increment) off.
  const Eigen::Vector3d dv_nav = R0 * dv_body;
  const Eigen::Vector3d dp_nav = R0 * dp_body;
  state_.v_nav = v0 + dv_nav - (0.5 * T) * earth_rate_nav_.cross(dv_nav) + a_nav * T;
  state_.p_nav += v0 * T + dp_nav - (T / 3.0) * earth_rate_nav_.cross(dp_nav) + a_nav * (T2 / 2.0);

  // R_k = exp(−ω_ie T) R_{k−1} exp(φ): the nav frame turns with the Earth.
  SO3 R = state_.R_nav_body * SO3::exp(phi);
  if (!earth_rate_nav_.isZero()) R = SO3::exp(-earth_rate_nav_ * T) * R;
  state_.R_nav_body = R;

  if (config_.hold_vertical) {
    state_.v_nav.z() = 0.0;
    state_.p_nav.z() = initial_height_;
  }
}

InsState corrected(InsState s, const ErrorCorrection& c) {
  s.p_nav -= c.delta_p_nav;
  s.v_nav -= c.delta_v_nav;
  s.R_nav_body = SO3::exp(c.phi_nav) * s.R_nav_body;  // R_true ≈ exp(φ) R_ins
  s.accel_bias += c.accel_bias_body;                  // ∇ = f_ins − f_true = b − b̂
  s.gyro_bias += c.gyro_bias_body;
  return s;
}

void Strapdown::apply_correction(const ErrorCorrection& c) {
  if (!c.delta_p_nav.allFinite() || !c.delta_v_nav.allFinite() || !c.phi_nav.allFinite() ||
      !c.accel_bias_body.allFinite() || !c.gyro_bias_body.allFinite()) {
    throw Error("strapdown: correction is not finite");
  }
  state_ = corrected(state_, c);
  if (config_.hold_vertical) {
    state_.v_nav.z() = 0.0;
    state_.p_nav.z() = initial_height_;
  }
  ++stats_.corrections;
}

}  // namespace fednav::ins
