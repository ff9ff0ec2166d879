// The FederatedNavigator's federation over processes (federation.hpp): the messages of the
// sub-filter and main-filter roles, and the kept IMU steps that let a late message be taken.

#include <fednav/core/error.hpp>
#include <fednav/fusion/federated_navigator.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

namespace fednav::fusion {
namespace {

// The one sensor of a sub-filter role (validate() made sure there is exactly one).
SubFilterKind own_sensor(const NavigatorConfig& c) {
  if (c.use_lidar) return SubFilterKind::kLidar;
  if (c.use_visual) return SubFilterKind::kVisual;
  if (c.use_odometry) return SubFilterKind::kOdometry;
  return SubFilterKind::kGnss;
}

bool finite(const ins::InsState& s) {
  return std::isfinite(s.time) && s.p_nav.allFinite() && s.v_nav.allFinite() &&
         s.R_nav_body.quaternion().coeffs().allFinite() && s.accel_bias.allFinite() && s.gyro_bias.allFinite();
}

bool square_of(const Eigen::MatrixXd& P, int n) { return P.rows() == n && P.cols() == n && P.allFinite(); }

// (x_m, P_m) ⊕ [(x, P) ⊖ (x_0, P_0)] in information form: Y = P_m⁻¹ + P⁻¹ − P_0⁻¹, y = P_m⁻¹x_m +
// P⁻¹x − P_0⁻¹x_0. The states span nine orders of magnitude (m against rad/s of gyro bias), so the
// inverses are taken on the matrices scaled to unit diagonal by P_m's. None when a matrix is not
// positive definite or the sum is not.
std::optional<std::pair<Eigen::VectorXd, Eigen::MatrixXd>> add_information(
    const Eigen::VectorXd& x_m, const Eigen::MatrixXd& P_m, const Eigen::VectorXd& x, const Eigen::MatrixXd& P,
    const Eigen::VectorXd& x_0, const Eigen::MatrixXd& P_0) {
  const Eigen::VectorXd d = P_m.diagonal().cwiseSqrt();
  if (!(d.array() > 0.0).all()) return std::nullopt;
  const Eigen::VectorXd d_inv = d.cwiseInverse();
  auto scaled = [&](const Eigen::MatrixXd& A) -> Eigen::MatrixXd {
    return d_inv.asDiagonal() * A * d_inv.asDiagonal();
  };
  const Eigen::LLT<Eigen::MatrixXd> m(scaled(P_m)), a(scaled(P)), b(scaled(P_0));
  if (m.info() != Eigen::Success || a.info() != Eigen::Success || b.info() != Eigen::Success) return std::nullopt;
  const int n = static_cast<int>(x.size());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Y = m.solve(I) + a.solve(I) - b.solve(I);
  const Eigen::VectorXd y =
      m.solve(d_inv.cwiseProduct(x_m)) + a.solve(d_inv.cwiseProduct(x)) - b.solve(d_inv.cwiseProduct(x_0));
  const Eigen::LLT<Eigen::MatrixXd> sum(0.5 * (Y + Y.transpose()));
  if (sum.info() != Eigen::Success) return std::nullopt;
  Eigen::MatrixXd P_sum = d.asDiagonal() * sum.solve(I) * d.asDiagonal();
  Eigen::VectorXd x_sum = d.cwiseProduct(sum.solve(y));
  if (!P_sum.allFinite() || !x_sum.allFinite()) return std::nullopt;
  return std::make_pair(std::move(x_sum), 0.5 * (P_sum + P_sum.transpose()));
}

}  // namespace

Health FederatedNavigator::health(SubFilterKind sensor) const {
  const bool remote =
      config_.role == FederationRole::kMainFilter || (config_.role == FederationRole::kSubFilter && !enabled(sensor));
  return remote ? remote_[index(sensor)].health : monitor(sensor).health();
}

void FederatedNavigator::finish_epoch(std::optional<SubFilterKind> sensor) {
  switch (config_.role) {
    case FederationRole::kWhole:
      fuse_and_feed_back();
      return;
    case FederationRole::kMainFilter:
      fuse_and_feed_back();
      queue_reset();
      return;
    case FederationRole::kSubFilter:
      solutions_out_.push_back(local_solution(sensor.value_or(own_sensor(config_))));
      last_solution_time_ = ins_.state().time;
      return;
  }
}

LocalSolution FederatedNavigator::local_solution(SubFilterKind sensor) const {
  const SubFilter& f = filters_[index(sensor)];
  const HealthMonitor& m = monitor(sensor);
  LocalSolution s;
  s.id = sensor;
  s.time = ins_.state().time;
  s.state =
      ins::corrected(ins_.state(), ins::correction_from_error_state(config_.error_model, f.common_x(), ins_.state()));
  s.P = f.common_P();
  s.prior_state = prior_ ? ins::corrected(ins_.state(), ins::correction_from_error_state(config_.error_model,
                                                                                         prior_->first, ins_.state()))
                         : s.state;
  s.prior_P = prior_ ? prior_->second : s.P;
  s.innovation_ratio = m.innovation_ratio();
  s.innovation_scale = config_.mode == MainFilterMode::kHybrid
                           ? m.innovation_scale(config_.main.wls_decay, config_.main.hybrid_consistency_probability)
                           : 1.0;
  s.health = m.health();
  s.last_reset = reset_sequence_;
  return s;
}

ins::InsState FederatedNavigator::estimate_at(Time time) const {
  const ins::InsState s = ins_state_at(time);
  if (config_.role != FederationRole::kSubFilter) return s;
  const Eigen::VectorXd x = filters_[index(own_sensor(config_))].common_x();
  if (!x.allFinite() || x.isZero(0.0)) return s;
  return ins::corrected(s, ins::correction_from_error_state(config_.error_model, x, s));
}

void FederatedNavigator::note_prior() {
  if (config_.role != FederationRole::kSubFilter) return;
  const SubFilter& f = filters_[index(own_sensor(config_))];
  prior_.emplace(f.common_x(), f.common_P());
}

void FederatedNavigator::queue_reset() {
  FusionReset r;
  r.sequence = ++reset_sequence_;
  r.time = ins_.state().time;
  r.state = ins_.state();
  r.P = P_global_;
  r.beta = beta_;
  for (SubFilterKind kind : kSubFilterKinds) r.health[index(kind)] = health(kind);
  r.reset = last_fusion_reset_;
  resets_out_.push_back(std::move(r));
}

// The reset moves this sub-filter as return_fusion moves a fused (or an excluded) sub-filter in
// one process: δ, the fused estimate of this INS's errors, is the error of the INS relative to
// the fused state.
void FederatedNavigator::apply_reset(const FusionReset& r) {
  predict_to_ins_time();  // with the shares before this fusion, as in one process
  const SubFilterKind own = own_sensor(config_);
  for (SubFilterKind kind : kSubFilterKinds) {
    if (kind != own) remote_[index(kind)].health = r.health[index(kind)];
  }
  beta_ = r.beta;  // share() reads it
  reset_sequence_ = r.sequence;
  if (last_solution_time_ && r.time < *last_solution_time_) return;  // made without the latest solution
  const Eigen::VectorXd dx = ins::error_state_between(config_.error_model, ins_.state(), advance(r.state, r.time));
  P_global_ = r.P;
  SubFilter& f = filters_[index(own)];
  const bool fused = r.health[index(own)] == Health::kHealthy;
  if (fused && !r.reset) {
    f.reset_common(dx, f.common_P());
  } else if (fused) {
    f.reset_common(dx, r.P, 1.0 / share(own), config_.main.split_local_states);
  } else {
    f.resynchronise_common(dx, r.P, 1.0 / share(own));
  }
  f.shift_common(dx);
  feed_back(dx);
  fused_last_[index(own)] = fused;
}

ins::InsState FederatedNavigator::advance(const ins::InsState& state, Time time) const {
  if (time >= ins_.state().time) return state;
  ins::Strapdown moved(config_.strapdown, state);
  for (const KeptStep& k : kept_steps_) {
    if (k.sample.time >= time) (void)moved.propagate(k.sample);
  }
  return moved.state();
}

Eigen::MatrixXd FederatedNavigator::advance_covariance(Eigen::MatrixXd P, Time time, double beta) const {
  for (const KeptStep& k : kept_steps_) {
    if (k.sample.time <= time || k.Phi.size() == 0) continue;
    P = k.Phi * P * k.Phi.transpose() + k.Qd / beta;  // Q_i = β_i⁻¹ Q, as the sub-filter predicts
  }
  return 0.5 * (P + P.transpose());
}

void FederatedNavigator::keep_step(const ImuSample& sample, const ins::DiscreteErrorModel& step) {
  if (config_.role == FederationRole::kWhole) return;
  kept_steps_.push_back({sample, step.Phi, step.Qd});
  while (kept_steps_.front().sample.time < sample.time - config_.remote_horizon) kept_steps_.pop_front();
}

std::pair<Eigen::VectorXd, Eigen::MatrixXd> FederatedNavigator::remote_block(const ins::InsState& solution,
                                                                             const Eigen::MatrixXd& P, Time time,
                                                                             double beta) const {
  return {ins::error_state_between(config_.error_model, ins_.state(), advance(solution, time)),
          advance_covariance(P, time, beta)};
}

bool FederatedNavigator::remote_time_kept(Time time) const {
  if (time == ins_.state().time) return true;
  return time < ins_.state().time && !kept_steps_.empty() && kept_steps_.front().sample.time <= time;
}

FixReport FederatedNavigator::add_local_solution(const LocalSolution& s) {
  if (config_.role != FederationRole::kMainFilter)
    throw Error("navigator: add_local_solution needs the main-filter role");
  const std::size_t i = index(s.id);
  ++stats_.fixes[i];
  FixReport report;
  report.health = health(s.id);
  if (!enabled(s.id)) {
    report.outcome = FixOutcome::kIgnored;
    return report;
  }
  if (!finite(s.state) || !square_of(s.P, layout_.size)) return refuse(s.id, report, FixOutcome::kRefusedNonFinite);
  const bool ahead = s.time > ins_.state().time;
  if (!ahead && (!started_ || ins_.stats().propagated == 0)) return refuse(s.id, report, FixOutcome::kRefusedNoImu);
  if ((last_fix_time_[i] && s.time <= *last_fix_time_[i]) || (!ahead && !remote_time_kept(s.time))) {
    return refuse(s.id, report, FixOutcome::kRefusedTime);
  }
  last_fix_time_[i] = s.time;
  if (ahead) {
    solutions_due_.push_back(s);
    report.outcome = FixOutcome::kQueued;
    return report;
  }
  return fuse_local_solution(s);
}

FixReport FederatedNavigator::fuse_local_solution(const LocalSolution& s) {
  const std::size_t i = index(s.id);
  FixReport report;
  predict_to_ins_time();
  SubFilter& f = filters_[i];
  const auto [x, P] = remote_block(s.state, s.P, s.time, share(s.id));
  const auto [x_prior, P_prior] = remote_block(s.prior_state, s.prior_P, s.time, share(s.id));
  const std::optional<std::pair<Eigen::VectorXd, Eigen::MatrixXd>> sum =
      add_information(f.common_x(), f.common_P(), x, P, x_prior, P_prior);
  if (sum) {
    f.resynchronise_common(sum->first, sum->second);
  } else {
    f.resynchronise_common(x, P);  // the increment is not usable: the solution as it is
  }
  remote_[i] = RemoteState{s.health, s.innovation_ratio, s.innovation_scale};
  report.outcome = s.health == Health::kHealthy ? FixOutcome::kUpdated : FixOutcome::kMonitored;
  if (s.health == Health::kHealthy) ++stats_.updates[i];
  finish_epoch(s.id);
  report.health = health(s.id);
  return report;
}

void FederatedNavigator::take_due_messages() {
  const Time t = ins_.state().time;
  while (!resets_due_.empty() && resets_due_.front().time <= t) {
    apply_reset(resets_due_.front());
    resets_due_.pop_front();
  }
  while (!solutions_due_.empty() && solutions_due_.front().time <= t) {
    (void)fuse_local_solution(solutions_due_.front());
    solutions_due_.pop_front();
  }
}

std::vector<FusionReset> FederatedNavigator::take_fusion_resets() { return std::exchange(resets_out_, {}); }

bool FederatedNavigator::add_fusion_reset(const FusionReset& r) {
  if (config_.role != FederationRole::kSubFilter) throw Error("navigator: add_fusion_reset needs the sub-filter role");
  const double own_beta = r.beta[index(own_sensor(config_))];
  const bool valid = finite(r.state) && square_of(r.P, layout_.size) && own_beta > 0.0 && own_beta <= 1.0;
  const bool known = std::any_of(resets_due_.begin(), resets_due_.end(),
                                 [&](const FusionReset& due) { return due.sequence == r.sequence; });
  if (!valid || known || r.sequence <= reset_sequence_) return false;
  if (r.time > ins_.state().time) {
    // due at the IMU sample of its time; kept in sequence order
    const auto later = std::find_if(resets_due_.begin(), resets_due_.end(),
                                    [&](const FusionReset& due) { return due.sequence > r.sequence; });
    resets_due_.insert(later, r);
    return true;
  }
  if (!remote_time_kept(r.time)) return false;
  apply_reset(r);
  return true;
}

std::vector<LocalSolution> FederatedNavigator::take_local_solutions() { return std::exchange(solutions_out_, {}); }

}  // namespace fednav::fusion
