#include <fednav/fusion/federated_navigator.hpp>

#include <fednav/core/error.hpp>
#include <fednav/core/order_statistics.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fednav::fusion {
namespace {

// The local states of each sub-filter, by id.
std::array<GaussMarkovStates, kSubFilterCount> local_states(const InsLayout& layout, const NavigatorConfig& c) {
  return {lidar_error_states(layout, c.lidar), visual_scale_states(c.visual),
          odometry_error_states(c.odometry, c.use_gnss || c.use_lidar), gnss_error_states(layout, c.gnss)};
}

// The blocks one after another (the centralised EKF's local states).
GaussMarkovStates concatenate(const std::array<GaussMarkovStates, kSubFilterCount>& blocks) {
  GaussMarkovStates all;
  for (const GaussMarkovStates& b : blocks) {
    all.tau.insert(all.tau.end(), b.tau.begin(), b.tau.end());
    all.sigma.insert(all.sigma.end(), b.sigma.begin(), b.sigma.end());
    const std::vector<double>& initial = b.initial_sigma.empty() ? b.sigma : b.initial_sigma;
    all.initial_sigma.insert(all.initial_sigma.end(), initial.begin(), initial.end());
  }
  return all;
}

void validate(const NavigatorConfig& config) {
  if (config.error_model == ins::ErrorModelKind::k12 && !config.strapdown.hold_vertical) {
    throw Error("navigator: the 12-state error model has no vertical channel: set strapdown.hold_vertical");
  }
  if (!(config.max_fix_latency >= 0.0)) throw Error("navigator: max_fix_latency must be ≥ 0");
  if (!(config.lidar.tau > 0.0)) throw Error("navigator: lidar.tau must be > 0 (the paper: 100-150 s)");
  if (config.lidar.drift_model == LidarDriftModel::kDistanceWalk) {
    if (!(config.lidar.position_walk >= 0.0) || !(config.lidar.heading_walk >= 0.0)) {
      throw Error("navigator: lidar.position_walk and lidar.heading_walk must be >= 0");
    }
    // δv_L = [ẑ×] v δψ_L alone would make the velocity block of P singular
    if (!(config.lidar.velocity_drift_sigma > 0.0)) {
      throw Error("navigator: lidar.velocity_drift_sigma must be > 0 with the distance-driven drift");
    }
  }
  if (!(config.zupt_sigma > 0.0)) throw Error("navigator: zupt_sigma must be > 0");
  if (!(config.nonholonomic_sigma > 0.0)) throw Error("navigator: nonholonomic_sigma must be > 0");
  if (config.visual.scale_test_window < 1) throw Error("navigator: visual.scale_test_window must be at least 1");
  if (!(config.odometry.scale_sigma > 0.0) || !(config.odometry.mounting_yaw_sigma > 0.0) ||
      !(config.odometry.velocity_noise > 0.0)) {
    throw Error("navigator: odometry.scale_sigma, mounting_yaw_sigma and velocity_noise must be > 0");
  }
  if (!(config.gnss.bias_tau > 0.0) || !(config.gnss.bias_sigma > 0.0) || !(config.gnss.bias_vertical_sigma > 0.0) ||
      !(config.gnss.frame_yaw_sigma > 0.0) || !(config.gnss.position_noise > 0.0)) {
    throw Error(
        "navigator: gnss.bias_tau, bias_sigma, bias_vertical_sigma, frame_yaw_sigma, position_noise must be > 0");
  }
  if (config.gnss.axes == GnssAxes::kAll && config.error_model == ins::ErrorModelKind::k12) {
    throw Error("navigator: gnss.axes 'all' needs the 15-state error model (k12 has no vertical channel)");
  }
  if (!(config.attitude_sigma > 0.0)) throw Error("navigator: attitude_sigma must be > 0");
  if (config.role != FederationRole::kWhole) {
    if (config.mode == MainFilterMode::kCentralized) {
      throw Error("navigator: the centralised EKF is one filter: it cannot be spread over a federation");
    }
    if (!(config.remote_horizon > 0.0)) throw Error("navigator: remote_horizon must be > 0");
  }
  const int sensors = int{config.use_lidar} + int{config.use_visual} + int{config.use_odometry} + int{config.use_gnss};
  if (config.role == FederationRole::kSubFilter && sensors != 1) {
    throw Error("navigator: a sub-filter of a federation takes exactly one sensor (" + std::to_string(sensors) +
                " enabled)");
  }
}

// νᵣᵀ S_rr⁻¹ νᵣ over the rows r of an innovation: the NIS of those rows alone (χ² with |r| dof for
// a consistent filter). S_rr of a valid innovation is PD (a principal block of a PD S).
double rows_nis(const Innovation& in, const std::vector<int>& rows) {
  const int k = static_cast<int>(rows.size());
  Eigen::VectorXd nu(k);
  Eigen::MatrixXd S(k, k);
  for (int i = 0; i < k; ++i) {
    nu[i] = in.residual[rows[i]];
    for (int j = 0; j < k; ++j) S(i, j) = in.S(rows[i], rows[j]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  return llt.info() == Eigen::Success ? nu.dot(llt.solve(nu)) : std::numeric_limits<double>::infinity();
}

}  // namespace

Eigen::MatrixXd initial_ins_covariance(const InsLayout& layout, const InitialUncertainty& s) {
  Eigen::VectorXd sigma(layout.size);
  if (layout.kind == ins::ErrorModelKind::k12) {
    sigma << s.position, s.position, s.velocity, s.velocity, s.tilt, s.tilt, s.heading, s.accel_bias, s.accel_bias,
        s.gyro_bias, s.gyro_bias, s.gyro_bias;
  } else {
    sigma << s.position, s.position, s.position, s.velocity, s.velocity, s.velocity, s.tilt, s.tilt, s.heading,
        s.accel_bias, s.accel_bias, s.accel_bias, s.gyro_bias, s.gyro_bias, s.gyro_bias;
  }
  return sigma.array().square().matrix().asDiagonal();
}

FederatedNavigator::FederatedNavigator(const NavigatorConfig& config, const ins::InsState& initial)
    : config_((validate(config), config)),
      layout_(make_ins_layout(config.error_model)),
      ins_(config.strapdown, initial),
      monitors_{HealthMonitor(config.faults), HealthMonitor(config.faults), HealthMonitor(config.faults),
                HealthMonitor(config.faults)} {
  const int n = layout_.size;
  const Eigen::MatrixXd P0 = initial_ins_covariance(layout_, config_.initial);
  const std::array<GaussMarkovStates, kSubFilterCount> blocks = local_states(layout_, config_);
  int column = n;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    centralized_offset_[i] = column;
    column += blocks[i].size();
  }
  if (centralized()) {
    filters_.emplace_back(n, concatenate(blocks), P0);
    beta_.fill(1.0);
  } else {
    main_ = make_main_filter(config_.mode, config_.main, layout_.position);  // β: shares of the position
    for (SubFilterKind kind : kSubFilterKinds) {
      beta_[index(kind)] = main_->nominal_beta(kind);
      filters_.emplace_back(n, blocks[index(kind)], P0 / share(kind));  // P_i = β_i⁻¹ P
    }
  }
  P_global_ = P0;
  Phi_acc_ = Eigen::MatrixXd::Identity(n, n);
  Q_acc_ = Eigen::MatrixXd::Zero(n, n);
  epoch_time_ = initial.time;
  if (config_.role == FederationRole::kMainFilter) queue_reset();  // the start: every sub-filter takes it
}

FederatedNavigator::~FederatedNavigator() = default;

ins::StepStatus FederatedNavigator::add_imu(const ImuSample& sample) {
  ++stats_.imu_samples;
  const ins::StepStatus status = ins_.propagate(sample);
  if (status.outcome == ins::StepOutcome::kStarted) {
    started_ = true;
    epoch_time_ = ins_.state().time;
    keep_step(sample, {});
  }
  if (!status.ok()) {
    if (status.outcome != ins::StepOutcome::kStarted) ++stats_.imu_refused;
    return status;
  }
  started_ = true;
  const ins::ErrorStateModel model =
      ins::make_error_model(config_.error_model, ins_.state(), sample, config_.imu_noise, config_.strapdown.frame);
  const ins::DiscreteErrorModel step = (config_.van_loan_every_step || status.gap_bridged)
                                           ? ins::discretize_van_loan(model, status.dt)
                                           : ins::discretize_first_order(model, status.dt);
  Phi_acc_ = step.Phi * Phi_acc_;
  Q_acc_ = step.Phi * Q_acc_ * step.Phi.transpose() + step.Qd;
  keep_step(sample, step);
  const Eigen::Vector3d v = ins_.state().v_nav;
  if (v.allFinite()) {
    epoch_displacement_ += v * status.dt;
    epoch_distance_ += v.norm() * status.dt;
  }
  take_due_messages();
  if (config_.record_history) history_.push_back(state());
  return status;
}

double FederatedNavigator::share(SubFilterKind kind) const { return main_ ? beta_[index(kind)] : 1.0; }

void FederatedNavigator::count_repair(const CovarianceCheck& check) {
  if (check.repaired || check.rejected) ++stats_.covariance_repairs;
}

void FederatedNavigator::predict_to_ins_time() {
  const double dt = ins_.state().time - epoch_time_;
  if (dt <= 0.0) return;
  // the LiDAR error states: sub-filter 1's local block, the first local states of the centralised EKF
  LocalTransition lidar;
  if (config_.lidar.drift_model != LidarDriftModel::kTimeGaussMarkov) {
    lidar =
        lidar_error_transition(layout_, config_.lidar, epoch_displacement_, epoch_distance_, ins_.state().v_nav, dt);
  }
  // federated: filter i is sub-filter kSubFilterKinds[i]; centralised: the one EKF, LiDAR states first
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    const SubFilterKind kind = kSubFilterKinds[i];
    const double q_scale = centralized() ? 1.0 : 1.0 / share(kind);  // Q_i = β_i⁻¹ Q
    const bool has_lidar_states = kind == SubFilterKind::kLidar;
    count_repair(filters_[i].predict(Phi_acc_, Q_acc_, q_scale, dt, has_lidar_states ? lidar : LocalTransition{}));
  }
  epoch_displacement_.setZero();
  epoch_distance_ = 0.0;
  P_global_ = Phi_acc_ * P_global_ * Phi_acc_.transpose() + Q_acc_;
  P_global_ = 0.5 * (P_global_ + P_global_.transpose()).eval();
  Phi_acc_.setIdentity();
  Q_acc_.setZero();
  epoch_time_ = ins_.state().time;
}

void FederatedNavigator::feed_back(const Eigen::VectorXd& dx) {
  if (!dx.allFinite() || dx.isZero(0.0)) return;
  ins_.apply_correction(ins::correction_from_error_state(config_.error_model, dx, ins_.state()));
}

void FederatedNavigator::fuse_and_feed_back() {
  if (centralized()) {
    feed_back_centralized();
    return;
  }
  // A re-admitted sub-filter is fused as it is: while excluded it was only monitored and
  // resynchronised, so its common block is a copy P_g/β_nominal, counted twice at the epoch it
  // re-enters. Splitting the information afresh at re-entry instead is worse: in the no-reset
  // modes it takes the share from the filter that holds the information for good (the VO filter's
  // position variance doubles at every re-admission), and in the reset modes it halves the lone
  // filter's information, local states included (docs/fusion.md, "Re-admission").
  std::vector<LocalEstimate> inputs = fusion_inputs();
  const bool shares_returned = add_returned_shares(inputs);
  const Fusion fusion = run_main_filter(inputs, shares_returned);
  feed_back(fusion.x);
  return_fusion(fusion);
}

// The one EKF holds the whole solution: its common states are the INS error, fed back at once.
void FederatedNavigator::feed_back_centralized() {
  SubFilter& f = filters_[0];
  const Eigen::VectorXd dx = f.common_x();
  feed_back(dx);
  f.shift_common(dx);
  P_global_ = f.common_P();
}

std::vector<LocalEstimate> FederatedNavigator::fusion_inputs() const {
  std::vector<LocalEstimate> inputs;
  for (SubFilterKind kind : kSubFilterKinds) {
    if (health(kind) != Health::kHealthy) continue;
    const SubFilter& f = filters_[index(kind)];
    // the hybrid mode inflates a sub-filter whose recent innovations are larger than it claims
    const bool remote = config_.role == FederationRole::kMainFilter;
    const HealthMonitor& m = monitor(kind);
    const RemoteState& r = remote_[index(kind)];
    const double scale = config_.mode != MainFilterMode::kHybrid ? 1.0
                         : remote
                             ? r.innovation_scale
                             : m.innovation_scale(config_.main.wls_decay, config_.main.hybrid_consistency_probability);
    inputs.push_back({kind, f.common_x(), f.common_P(), remote ? r.innovation_ratio : m.innovation_ratio(), scale});
  }
  return inputs;
}

// Reset modes that fuse by information: a sub-filter whose sensor flagged itself since the last
// fusion hands its share of the prior back (docs/fusion.md, "Exclusion"). One excluded by the
// χ² test does not: the test cannot tell which sensor is wrong, and a fused solution made
// confident on the others would keep a sound sensor out.
bool FederatedNavigator::add_returned_shares(std::vector<LocalEstimate>& inputs) const {
  const bool by_information = config_.mode == MainFilterMode::kHybrid || config_.mode == MainFilterMode::kClassic;
  if (!by_information || inputs.empty()) return false;
  bool returned = false;
  for (SubFilterKind kind : kSubFilterKinds) {
    if (!fused_last_[index(kind)] || health(kind) != Health::kFlagged) continue;
    // its prior at this epoch, P_g/β_i (it was reset to that and has not been fused since)
    inputs.push_back({kind, Eigen::VectorXd::Zero(layout_.size), P_global_ / share(kind), 1.0, 1.0});
    returned = true;
  }
  return returned;
}

FederatedNavigator::Fusion FederatedNavigator::run_main_filter(const std::vector<LocalEstimate>& inputs,
                                                               bool shares_returned) {
  Fusion out;
  out.x = Eigen::VectorXd::Zero(layout_.size);
  for (SubFilterKind kind : kSubFilterKinds) out.beta[index(kind)] = main_->nominal_beta(kind);
  if (inputs.empty()) return out;
  const FusedEstimate fused = main_->fuse(inputs);
  if (!fused.x.allFinite() || !fused.P.allFinite()) return out;
  out.x = fused.x;
  P_global_ = fused.P;
  count_repair(make_positive_definite(P_global_, 1e-14));
  out.reset = fused.reset;
  last_fusion_reset_ = fused.reset;
  // the healthy sub-filters come first in `inputs`, in id order
  std::size_t k = 0;
  for (SubFilterKind kind : kSubFilterKinds) {
    if (health(kind) == Health::kHealthy) out.beta[index(kind)] = fused.beta[k++];
  }
  if (shares_returned) out.beta = shares_after_exclusion(out.beta);
  ++stats_.fusions;
  return out;
}

void FederatedNavigator::return_fusion(const Fusion& fusion) {
  for (SubFilterKind kind : kSubFilterKinds) {
    const std::size_t i = index(kind);
    SubFilter& f = filters_[i];
    const bool fused = health(kind) == Health::kHealthy;
    beta_[i] = fused ? fusion.beta[i] : main_->nominal_beta(kind);  // share() below reads it
    fused_last_[i] = fused;
    if (fused && !fusion.reset) {
      // no covariance reset: the local filter keeps its own covariance, but its mean moves to
      // the fused one (the local states along their regression), so that every filter stays
      // linearised about the corrected INS; a shift alone lets the beliefs of a sub-filter that
      // does not observe some states (VO: position, heading, gyro bias) drift far from the INS
      // and out of the linear range of the error model.
      f.reset_common(fusion.x, f.common_P());
    } else if (fused) {
      f.reset_common(fusion.x, P_global_, 1.0 / share(kind),
                     config_.main.split_local_states);  // fusion reset P_i = β_i⁻¹ P_g
    } else {
      // excluded: resynchronised to a solution made without its sensor; its local states (its
      // sensor's errors) keep what they knew (SubFilter::resynchronise_common)
      f.resynchronise_common(fusion.x, P_global_, 1.0 / share(kind));
    }
    f.shift_common(fusion.x);
  }
}

FederatedNavigator::Shares FederatedNavigator::shares_after_exclusion(const Shares& beta) const {
  // the fused filters share the whole prior from now on; the excluded ones are resynchronised
  double fused = 0.0;
  for (SubFilterKind kind : kSubFilterKinds) fused += health(kind) == Health::kHealthy ? beta[index(kind)] : 0.0;
  Shares out{};
  for (SubFilterKind kind : kSubFilterKinds) {
    const std::size_t i = index(kind);
    out[i] = health(kind) == Health::kHealthy && fused > 0.0 ? beta[i] / fused : main_->nominal_beta(kind);
  }
  return out;
}

std::optional<FixOutcome> FederatedNavigator::timing_refusal(Time time, const std::optional<Time>& last) const {
  if (!std::isfinite(time)) return FixOutcome::kRefusedNonFinite;
  if (!started_ || ins_.stats().propagated == 0) return FixOutcome::kRefusedNoImu;
  if ((last && time <= *last) || std::abs(time - ins_.state().time) > config_.max_fix_latency) {
    return FixOutcome::kRefusedTime;
  }
  return std::nullopt;
}

FixReport FederatedNavigator::refuse(SubFilterKind sensor, FixReport report, FixOutcome outcome) {
  ++stats_.refused[index(sensor)];
  report.outcome = outcome;
  return report;
}

FixReport FederatedNavigator::process_fix(SubFilterKind sensor, Time time, FixScreening screening,
                                          const std::function<LinearMeasurement(const ins::InsState&, int, int)>& build,
                                          const std::function<void(SubFilter&)>& prepare) {
  const std::size_t i = index(sensor);
  ++stats_.fixes[i];
  FixReport report;
  HealthMonitor& monitor = monitors_[i];
  report.health = monitor.health();
  if (!enabled(sensor)) {
    report.outcome = FixOutcome::kIgnored;
    return report;
  }
  if (screening == FixScreening::kNonFinite) return refuse(sensor, report, FixOutcome::kRefusedNonFinite);
  if (const std::optional<FixOutcome> refused = timing_refusal(time, last_fix_time_[i])) {
    return refuse(sensor, report, *refused);
  }
  last_fix_time_[i] = time;
  monitor.set_sensor_flag(screening == FixScreening::kValid);
  predict_to_ins_time();
  note_prior();
  SubFilter& f = filter_of(sensor);
  // before the flag test: a flagged sensor's own errors still evolve (a degenerate LiDAR slides)
  if (prepare) prepare(f);
  if (screening == FixScreening::kFlaggedBySensor) {
    report.outcome = FixOutcome::kFlagged;
  } else {
    const LinearMeasurement meas = build(ins_state_at(time), local_column(sensor), f.size());
    report.dof = static_cast<int>(meas.z.size());
    // isolation needs another healthy source (health_monitor.hpp)
    const bool redundant = other_healthy(sensor);
    if (!redundant) monitor.force_readmit();
    const bool was_healthy = monitor.healthy() || monitor.health() == Health::kNotStarted;
    const bool usable = was_healthy ? update_with_fix(sensor, f, meas, redundant, report)
                                    : monitor_fix(sensor, f, meas, redundant, report);
    if (!usable) return refuse(sensor, report, FixOutcome::kRefusedNumerics);
    // An update that made the sub-filter fail its windowed test is kept out of the fusion: the
    // filter is resynchronised to the global solution below.
  }
  finish_epoch(sensor);
  report.health = monitor.health();
  return report;
}

bool FederatedNavigator::update_with_fix(SubFilterKind sensor, SubFilter& f, const LinearMeasurement& meas,
                                         bool redundant, FixReport& report) {
  HealthMonitor& monitor = monitors_[index(sensor)];
  const int m = static_cast<int>(meas.z.size());
  const UpdateResult result = f.update(meas, redundant ? monitor.gate(m) : 0.0);
  count_repair(result.covariance);
  if (!result.innovation.valid || result.covariance.rejected) return false;
  report.nis = result.innovation.nis;
  report.outcome = result.applied ? FixOutcome::kUpdated : FixOutcome::kGated;
  if (result.gated_out) monitor.count_gated();
  if (result.applied) ++stats_.updates[index(sensor)];
  monitor.record(report.nis, m, redundant);
  return true;
}

bool FederatedNavigator::monitor_fix(SubFilterKind sensor, const SubFilter& f, const LinearMeasurement& meas,
                                     bool redundant, FixReport& report) {
  const Innovation in = f.innovation(meas);
  if (!in.valid) return false;
  report.nis = in.nis;
  report.outcome = FixOutcome::kMonitored;
  // re-admission is judged on what the healthy sensor cross-checks (cross_checked_rows)
  const int m = static_cast<int>(meas.z.size());
  const std::vector<int> rows = cross_checked_rows(sensor, m);
  const bool subset = static_cast<int>(rows.size()) < m;
  monitors_[index(sensor)].record(subset ? rows_nis(in, rows) : in.nis, static_cast<int>(rows.size()), redundant,
                                  subset);
  return true;
}

bool FederatedNavigator::enabled(SubFilterKind sensor) const {
  switch (sensor) {
    case SubFilterKind::kLidar:
      return config_.use_lidar;
    case SubFilterKind::kVisual:
      return config_.use_visual;
    case SubFilterKind::kOdometry:
      return config_.use_odometry;
    case SubFilterKind::kGnss:
      return config_.use_gnss;
  }
  return false;
}

bool FederatedNavigator::any_healthy() const {
  return std::any_of(kSubFilterKinds.begin(), kSubFilterKinds.end(),
                     [this](SubFilterKind kind) { return health(kind) == Health::kHealthy; });
}

bool FederatedNavigator::other_healthy(SubFilterKind sensor) const {
  for (SubFilterKind kind : kSubFilterKinds) {
    if (kind != sensor && health(kind) == Health::kHealthy) return true;
  }
  return false;
}

SubFilter& FederatedNavigator::filter_of(SubFilterKind sensor) {
  return centralized() ? filters_[0] : filters_[index(sensor)];
}

const SubFilter& FederatedNavigator::filter_of(SubFilterKind sensor) const {
  return centralized() ? filters_[0] : filters_[index(sensor)];
}

int FederatedNavigator::local_column(SubFilterKind sensor) const {
  return centralized() ? centralized_offset_[index(sensor)] : filters_[index(sensor)].local_offset();
}

double FederatedNavigator::local_state(SubFilterKind sensor, int k) const {
  return filter_of(sensor).filter().x()[local_column(sensor) + k];
}

std::vector<int> FederatedNavigator::cross_checked_rows(SubFilterKind sensor, int m) const {
  std::vector<int> rows;
  if (centralized() && sensor == SubFilterKind::kLidar) {
    // eq. 12: [p, v, ψθγ]; the VO measures only the velocity rows
    for (int a = 0; a < layout_.axes(); ++a) rows.push_back(layout_.axes() + a);
  } else {
    for (int r = 0; r < m; ++r) rows.push_back(r);  // VO: the LiDAR measures the velocity too
  }
  return rows;
}

FixReport FederatedNavigator::add_lidar(const LidarFix& fix) {
  const bool finite = fix.p_nav.allFinite() && fix.v_nav.allFinite() && fix.covariance.allFinite() &&
                      fix.R_nav_body.quaternion().coeffs().allFinite();
  const bool inflate = fix.degenerate && config_.lidar.degenerate_handling == DegeneracyHandling::kInflate;
  // a degenerate fix is the sensor's own warning, unless it is to be used with its slide inflated
  const FixScreening screening = !finite                      ? FixScreening::kNonFinite
                                 : fix.degenerate && !inflate ? FixScreening::kFlaggedBySensor
                                                              : FixScreening::kValid;
  const std::optional<Time> previous = last_fix_time_[index(SubFilterKind::kLidar)];
  return process_fix(
      SubFilterKind::kLidar, fix.time, screening,
      [&](const ins::InsState& ins, int offset, int n_total) {
        LidarFix corrected = fix;
        corrected.p_nav -= lidar_offset_;
        return make_lidar_measurement(layout_, ins, corrected, config_.lidar, offset, n_total);
      },
      [&](SubFilter& f) { inflate_degenerate_slide(f, fix, previous); });
}

void FederatedNavigator::inflate_degenerate_slide(SubFilter& f, const LidarFix& fix, std::optional<Time> previous) {
  if (!fix.degenerate) {
    if (degenerate_since_) absorb_degenerate_slide(f);  // the spell is over: keep its slide
    degenerate_since_.reset();
    degenerate_elapsed_ = 0.0;
    degenerate_slide_sigma_ = 0.0;
    return;
  }
  degenerate_axes_ = degenerate_axes(layout_, fix);
  absorb_degenerate_slide(f);
  // the spell began after the previous (good) fix
  if (!degenerate_since_) degenerate_since_ = std::min(fix.time, previous.value_or(fix.time));
  const double T = fix.time - *degenerate_since_;
  // σ of the slide grows by v_slide per second of the spell (Σ = (v T)² at a constant v_slide);
  // v_slide is taken at this fix, for the time since the previous one
  const double v = degenerate_slide_rate(layout_, fix, degenerate_axes_, config_.lidar);
  const double sigma = degenerate_slide_sigma_ + v * (T - degenerate_elapsed_);
  const double added = sigma * sigma - degenerate_slide_sigma_ * degenerate_slide_sigma_;
  degenerate_elapsed_ = T;
  degenerate_slide_sigma_ = sigma;
  if (!(added > 0.0)) return;
  f.add_local_covariance(0, added * degenerate_axes_ * degenerate_axes_.transpose());  // X_L position rows come first
}

void FederatedNavigator::absorb_degenerate_slide(SubFilter& f) {
  const int axes = layout_.axes();
  if (degenerate_axes_.rows() != axes) return;
  const Eigen::VectorXd x_p = f.filter().x().segment(f.local_offset(), axes);  // X_L position (LiDAR − truth)
  const Eigen::VectorXd slide = degenerate_axes_ * (degenerate_axes_.transpose() * x_p);
  f.shift_local(0, slide);
  lidar_offset_.head(axes) += slide;
}

FixReport FederatedNavigator::add_visual(const VisualFix& fix) {
  const bool finite = fix.velocity.allFinite() && fix.covariance.allFinite();
  // the scale test runs (and counts) only on a finite fix the VO itself vouches for
  const FixScreening screening = !finite                                            ? FixScreening::kNonFinite
                                 : !fix.tracking_ok || !visual_scale_plausible(fix) ? FixScreening::kFlaggedBySensor
                                                                                    : FixScreening::kValid;
  return process_fix(SubFilterKind::kVisual, fix.time, screening,
                     [&](const ins::InsState& ins, int offset, int n_total) {
                       return make_visual_measurement(layout_, ins, fix, config_.visual, offset, n_total);
                     });
}

FixReport FederatedNavigator::add_odometry(const OdometryFix& fix) {
  const bool finite = fix.velocity.allFinite() && fix.covariance.allFinite() && fix.up_body.allFinite();
  const FixScreening screening = finite ? FixScreening::kValid : FixScreening::kNonFinite;
  return process_fix(SubFilterKind::kOdometry, fix.time, screening,
                     [&](const ins::InsState& ins, int offset, int n_total) {
                       return make_odometry_measurement(layout_, ins, fix, config_.odometry, offset, n_total);
                     });
}

FixReport FederatedNavigator::add_gnss(const GnssPositionFix& fix) {
  const bool finite = fix.p_nav.allFinite() && fix.from_origin.allFinite() && fix.lever_arm_body.allFinite() &&
                      fix.covariance.allFinite();
  const FixScreening screening = finite ? FixScreening::kValid : FixScreening::kNonFinite;
  return process_fix(SubFilterKind::kGnss, fix.time, screening, [&](const ins::InsState& ins, int offset, int n_total) {
    return make_gnss_measurement(layout_, ins, fix, config_.gnss, offset, n_total);
  });
}

FixReport FederatedNavigator::add_attitude(const AttitudeFix& fix) {
  if (!fix.R_nav_body.quaternion().coeffs().allFinite() || !fix.covariance.allFinite()) {
    FixReport report;
    report.outcome = FixOutcome::kRefusedNonFinite;
    return report;
  }
  const double sigma = config_.attitude_sigma;
  FixReport report = update_common_states(fix.time, last_attitude_time_, [&](const ins::InsState& ins, int n_total) {
    return make_attitude_measurement(layout_, ins, fix, sigma, n_total);
  });
  if (report.outcome == FixOutcome::kUpdated) ++stats_.attitude_updates;
  return report;
}

bool FederatedNavigator::visual_scale_plausible(const VisualFix& fix) {
  const double r = config_.visual.max_scale_ratio;
  if (!(r > 1.0) || !started_) return true;
  if (fix.segment != visual_segment_) {
    visual_segment_ = fix.segment;
    visual_speed_ratios_.clear();
    visual_scale_fault_ = false;
    restart_visual_scale();
  }
  const ins::InsState ins = ins_state_at(fix.time);
  const Eigen::Vector3d v =
      fix.frame == VelocityFrame::kBody ? Eigen::Vector3d(ins.R_nav_body.inverse() * ins.v_nav) : ins.v_nav;
  // the 12-state model has no vertical channel: horizontal speeds
  const auto horizontal_or_3d = [&](const Eigen::Vector3d& x) {
    return layout_.axes() == 2 ? x.head<2>().norm() : x.norm();
  };
  const double speed = horizontal_or_3d(v);
  if (speed >= config_.visual.scale_test_min_speed) {
    visual_speed_ratios_.push_back(horizontal_or_3d(fix.velocity) / speed);
    if (static_cast<int>(visual_speed_ratios_.size()) > config_.visual.scale_test_window)
      visual_speed_ratios_.pop_front();
  }
  bool ok = true;
  if (static_cast<int>(visual_speed_ratios_.size()) == config_.visual.scale_test_window) {
    // a full window holds at least one ratio: the fallback is never taken
    const double median =
        upper_median(std::vector<double>(visual_speed_ratios_.begin(), visual_speed_ratios_.end()), 1.0);
    ok = median > 1.0 / r && median < r;
  }
  if (!ok) {
    ++stats_.scale_faults;
    // The scale states knew a scale that is gone: when the VO comes back they learn it anew.
    if (!visual_scale_fault_) restart_visual_scale();
  }
  visual_scale_fault_ = !ok;
  return ok;
}

void FederatedNavigator::restart_visual_scale() {
  SubFilter& f = filter_of(SubFilterKind::kVisual);
  const GaussMarkovStates prior = visual_scale_states(config_.visual);
  f.restart_local(local_column(SubFilterKind::kVisual) - f.n_ins(),
                  Eigen::Map<const Eigen::VectorXd>(prior.sigma.data(), static_cast<Eigen::Index>(prior.sigma.size())));
}

FixReport FederatedNavigator::add_zero_velocity(Time time) {
  const double sigma = config_.zupt_sigma;
  return update_common_states(time, last_zupt_time_, [this, sigma](const ins::InsState& ins, int n_total) {
    const int axes = layout_.axes();
    LinearMeasurement meas;
    meas.z = ins.v_nav.head(axes);
    meas.H = Eigen::MatrixXd::Zero(axes, n_total);
    for (int a = 0; a < axes; ++a) meas.H(a, layout_.velocity[a]) = 1.0;
    meas.R = Eigen::MatrixXd::Identity(axes, axes) * sigma * sigma;
    return meas;
  });
}

// The body's lateral velocity as a fix of zero: z = lᵀ v_ins with l = R_ins y_b (and z_b with a
// vertical channel). With R_ins = (I − [φ×]) R_true and v_ins = v_true + δv, lᵀv_ins ≈ lᵀδv −
// (l × v)ᵀφ, so H = [lᵀ on δv, −(l × v)ᵀ on φ].
FixReport FederatedNavigator::add_nonholonomic(Time time) {
  const double sigma = config_.nonholonomic_sigma;
  return update_common_states(time, last_nonholonomic_time_, [this, sigma](const ins::InsState& ins, int n_total) {
    const int axes = layout_.axes();
    const Eigen::Matrix3d R = ins.R_nav_body.matrix();
    const int rows = axes == 3 ? 2 : 1;
    LinearMeasurement meas;
    meas.z.resize(rows);
    meas.H = Eigen::MatrixXd::Zero(rows, n_total);
    for (int r = 0; r < rows; ++r) {
      const Eigen::Vector3d l = R.col(1 + r);  // body y (and z) in nav
      meas.z[r] = l.dot(ins.v_nav);
      for (int a = 0; a < axes; ++a) meas.H(r, layout_.velocity[a]) = l[a];
      const Eigen::Vector3d l_cross_v = l.cross(ins.v_nav);  // ∂/∂φ of lᵀv is −(l × v)ᵀ
      for (int k = 0; k < 3; ++k) meas.H(r, layout_.attitude + k) = -l_cross_v[k];
    }
    meas.R = Eigen::MatrixXd::Identity(rows, rows) * sigma * sigma;
    return meas;
  });
}

// With no sub-filter in the fusion (no sensor yet, or all excluded) the fusion would discard what
// the sub-filters learnt from a common-state measurement: it updates the fused solution itself,
// which is fed back, and the sub-filters are resynchronised to it keeping their local states.
FixReport FederatedNavigator::update_fused_solution(const LinearMeasurement& meas) {
  FixReport report;
  KalmanFilter global(Eigen::VectorXd::Zero(layout_.size), P_global_);
  const UpdateResult result = global.update(meas.z, meas.H, meas.R);
  count_repair(result.covariance);
  if (!result.innovation.valid || result.covariance.rejected || !global.x().allFinite()) {
    report.outcome = FixOutcome::kRefusedNumerics;
    return report;
  }
  report.nis = result.innovation.nis;
  report.dof = static_cast<int>(meas.z.size());
  P_global_ = global.P();
  const Eigen::VectorXd dx = global.x();
  feed_back(dx);
  for (SubFilterKind kind : kSubFilterKinds) {
    SubFilter& f = filters_[index(kind)];
    f.resynchronise_common(dx, P_global_, 1.0 / share(kind));
    f.shift_common(dx);
  }
  return report;
}

// A measurement of the common INS states only (no sensor, no health monitor, no gate): each
// federated sub-filter takes it with R/β_i (their information sums to R⁻¹, as the process noise is
// shared), the centralised EKF with R; then the fusion and feedback follow as after a fix.
FixReport FederatedNavigator::update_common_states(
    Time time, std::optional<Time>& last_time,
    const std::function<LinearMeasurement(const ins::InsState&, int n_total)>& build) {
  FixReport report;
  if (const std::optional<FixOutcome> refused = timing_refusal(time, last_time)) {
    report.outcome = *refused;
    return report;
  }
  last_time = time;
  predict_to_ins_time();
  note_prior();
  const ins::InsState ins = ins_state_at(time);
  const bool any_fused = centralized() || any_healthy();
  if (!any_fused) {
    FixReport report = update_fused_solution(build(ins, layout_.size));
    if (config_.role == FederationRole::kMainFilter) queue_reset();
    return report;
  }
  for (std::size_t i = 0; i < filters_.size(); ++i) {
    SubFilter& f = filters_[i];
    LinearMeasurement meas = build(ins, f.size());
    if (!centralized()) meas.R /= share(kSubFilterKinds[i]);
    const UpdateResult result = f.update(meas, 0.0);
    count_repair(result.covariance);
    if (!result.innovation.valid || result.covariance.rejected) {
      report.outcome = FixOutcome::kRefusedNumerics;
      continue;
    }
    if (i == 0) {
      report.nis = result.innovation.nis;
      report.dof = static_cast<int>(meas.z.size());
    }
  }
  finish_epoch(std::nullopt);
  return report;
}

ins::InsState FederatedNavigator::ins_state_at(Time time) const {
  ins::InsState s = ins_.state();
  const double dt = time - s.time;  // < 0: the fix is older than the INS
  const auto& sample = ins_.last_sample();
  if (dt == 0.0 || !sample) return s;
  const Eigen::Vector3d omega = sample->angular_velocity - s.gyro_bias;
  const Eigen::Vector3d a_nav =
      s.R_nav_body * (sample->specific_force - s.accel_bias) + ins::gravity_nav(config_.strapdown.frame);
  Eigen::Vector3d a = a_nav;
  if (config_.strapdown.hold_vertical) a.z() = 0.0;
  s.p_nav += s.v_nav * dt + 0.5 * a * dt * dt;
  s.v_nav += a * dt;
  s.R_nav_body = s.R_nav_body * SO3::exp(omega * dt);
  s.time = time;
  return s;
}

NavState FederatedNavigator::state() const { return ins::to_nav_state(ins_.state()); }

const ins::InsState& FederatedNavigator::ins_state() const { return ins_.state(); }

Eigen::MatrixXd FederatedNavigator::covariance() const {
  Eigen::MatrixXd P = Phi_acc_ * P_global_ * Phi_acc_.transpose() + Q_acc_;
  return 0.5 * (P + P.transpose());
}

Trajectory FederatedNavigator::trajectory() const {
  Trajectory out;
  for (const NavState& s : history_) {
    if (out.empty() || s.time > out.time(out.size() - 1)) out.push_back(s.time, s.T_world_body);
  }
  return out;
}

double FederatedNavigator::scale_error() const {
  return local_state(SubFilterKind::kVisual, 0) + local_state(SubFilterKind::kVisual, 1);
}

double FederatedNavigator::odometry_scale_error() const { return local_state(SubFilterKind::kOdometry, 0); }

double FederatedNavigator::odometry_mounting_yaw() const { return local_state(SubFilterKind::kOdometry, 1); }

double FederatedNavigator::gnss_frame_yaw() const {
  return local_state(SubFilterKind::kGnss, gnss_axes(layout_, config_.gnss));
}

}  // namespace fednav::fusion
