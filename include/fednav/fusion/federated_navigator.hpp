#pragma once
/// @file
/// The federated navigator: takes the time-ordered stream of IMU samples, LiDAR-odometry fixes,
/// VO fixes, wheel-odometry velocities and GNSS position fixes, runs the strapdown INS (the common
/// reference), sub-filter 1 (INS/LiDAR), sub-filter 2 (INS/VO), sub-filter 3 (INS/wheel odometry),
/// sub-filter 4 (INS/GNSS) and the main filter of the configured mode, feeds the fused error
/// estimate back to the INS and resets the sub-filters' common states. A sub-filter whose sensor is
/// switched off or silent is simply not fused; one that fails its χ² test is excluded and
/// re-admitted (health_monitor.hpp). In the "centralized" mode one EKF over
/// [X_INS; X_L; δk; δs δψ_m; b δα] takes every measurement instead.
///
/// Epochs: filters predict together to the INS time of each fix with the transition accumulated
/// over the IMU steps since the last epoch (Φ = Π Φ_k, Q = Σ Φ Q_k Φᵀ, first order per IMU step,
/// Van Loan for bridged gaps); a fix is processed at the INS time (within `max_fix_latency` of
/// its own time), then the fusion, feedback and reset follow at once.
///
/// Bad input is refused and counted, never fatal: fixes before the first IMU sample, out of order
/// or too far from the INS time, with non-finite values; IMU samples are screened by the INS
/// (out of order, duplicate, non-finite, gaps bridged). A sensor that never starts is simply not
/// fused (its sub-filter stays kNotStarted).

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/core/trajectory.hpp>
#include <fednav/fusion/federation.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/fusion/health_monitor.hpp>
#include <fednav/fusion/main_filter.hpp>
#include <fednav/fusion/measurements.hpp>
#include <fednav/fusion/state_layout.hpp>
#include <fednav/fusion/sub_filter.hpp>
#include <fednav/fusion/sub_filter_kind.hpp>
#include <fednav/ins/error_model.hpp>
#include <fednav/ins/imu_noise.hpp>
#include <fednav/ins/strapdown.hpp>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace fednav::fusion {

/// Prior standard deviations of the INS errors at start.
struct InitialUncertainty {
  double position = 0.02;    ///< m, per axis
  double velocity = 0.02;    ///< m/s, per axis
  double tilt = 0.005;       ///< rad, φ_E and φ_N (after levelling)
  double heading = 0.02;     ///< rad, φ_U
  double accel_bias = 0.05;  ///< m/s², per axis
  double gyro_bias = 0.002;  ///< rad/s, per axis
};

/// The prior covariance of the INS error states of a layout.
[[nodiscard]] Eigen::MatrixXd initial_ins_covariance(const InsLayout& layout, const InitialUncertainty& sigma);

/// Settings of the navigator. Defaults: the paper's 12-state ground-robot set-up, fused by the
/// hybrid main filter (the mode `fednav run` uses for its federated method).
struct NavigatorConfig {
  ins::ErrorModelKind error_model = ins::ErrorModelKind::k12;  ///< k12 needs strapdown.hold_vertical
  MainFilterMode mode = MainFilterMode::kHybrid;               ///< main-filter mode
  ins::StrapdownConfig strapdown = [] {
    ins::StrapdownConfig c;
    c.hold_vertical = true;
    return c;
  }();                           ///< INS mechanisation
  ins::ImuNoise imu_noise;       ///< IMU noise figures (process noise of the error model)
  InitialUncertainty initial;    ///< prior of the INS errors
  LidarErrorConfig lidar;        ///< sub-filter 1 model
  VisualErrorConfig visual;      ///< sub-filter 2 model
  OdometryErrorConfig odometry;  ///< sub-filter 3 model
  GnssErrorConfig gnss;          ///< sub-filter 4 model
  FaultDetectionConfig faults;   ///< χ² tests, exclusion and re-admission
  MainFilterConfig main;         ///< main-filter settings
  bool use_lidar = true;         ///< run sub-filter 1 (false: its fixes are ignored)
  bool use_visual = true;        ///< run sub-filter 2 (false: its fixes are ignored)
  bool use_odometry = true;      ///< run sub-filter 3 (false: its fixes are ignored)
  bool use_gnss = true;          ///< run sub-filter 4 (false: its fixes are ignored)
  /// rad, σ per axis of an attitude fix (add_attitude) that carries no covariance (> 0)
  double attitude_sigma = 0.035;
  /// s, largest |fix time − INS time| accepted; the fix is compared with the INS moved to the fix's
  /// own time with the last IMU sample's rates (a fix between two IMU samples is not misaligned).
  double max_fix_latency = 0.02;
  /// m/s, σ per axis of a zero-velocity update (add_zero_velocity): the residual motion of a robot
  /// the IMU detector calls still (> 0)
  double zupt_sigma = 0.01;
  /// m/s, σ of the non-holonomic constraint (add_nonholonomic): the sideways speed a ground robot's
  /// body may have (> 0)
  double nonholonomic_sigma = 0.1;
  bool van_loan_every_step = false;  ///< discretise every IMU step by Van Loan (default: first order)
  bool record_history = true;        ///< keep the state after every IMU sample (history(), trajectory())
  /// Which part of a federation this navigator is (federation.hpp). kSubFilter needs exactly one
  /// of use_lidar, use_visual, use_odometry, use_gnss; not with the centralised mode.
  FederationRole role = FederationRole::kWhole;
  /// s of IMU steps kept to take a LocalSolution or FusionReset that arrives after the INS has
  /// moved past its time (kSubFilter, kMainFilter); older ones are refused (> 0). Covers a node's
  /// start, when the sub-filters work off the data they held while waiting for the main filter.
  double remote_horizon = 3.0;
};

/// What happened to one fix.
enum class FixOutcome {
  kUpdated,           ///< the filter was updated
  kGated,             ///< refused by the χ² gate (counted in the windowed test)
  kMonitored,         ///< sub-filter excluded: innovation computed, no update
  kFlagged,           ///< the sensor flagged the fix as bad
  kIgnored,           ///< the sensor is switched off in the config
  kRefusedNoImu,      ///< no IMU sample integrated yet
  kRefusedTime,       ///< out of order, duplicate, or farther than max_fix_latency from the INS time
  kRefusedNonFinite,  ///< NaN or infinite value in the fix
  kRefusedNumerics,   ///< the innovation covariance was not PD or the update was not finite
  kQueued,            ///< a LocalSolution ahead of the INS: taken at the IMU sample of its time
};

/// The report of one fix.
struct FixReport {
  FixOutcome outcome = FixOutcome::kUpdated;
  double nis = 0.0;                     ///< normalised innovation squared (when computed)
  int dof = 0;                          ///< its dimension
  Health health = Health::kNotStarted;  ///< of the sensor's sub-filter after the fix
};

/// Counters of a run.
struct NavigatorStats {
  std::size_t imu_samples = 0;                         ///< samples offered
  std::size_t imu_refused = 0;                         ///< refused by the INS (order, duplicate, non-finite)
  std::size_t fusions = 0;                             ///< main-filter epochs with at least one sub-filter fused
  std::size_t covariance_repairs = 0;                  ///< covariances lifted to PD (or steps refused as not finite)
  std::array<std::size_t, kSubFilterCount> fixes{};    ///< offered, by index(SubFilterKind)
  std::array<std::size_t, kSubFilterCount> updates{};  ///< applied
  std::array<std::size_t, kSubFilterCount> refused{};  ///< refused for time, no IMU, non-finite, numerics
  std::size_t attitude_updates = 0;                    ///< attitude fixes applied (add_attitude)
  std::size_t scale_faults = 0;  ///< VO fixes flagged by the scale test (VisualErrorConfig::max_scale_ratio)
};

/// The federated (or centralised) navigator.
class FederatedNavigator {
 public:
  /// Starts at `initial` (e.g. from static alignment). Throws fednav::Error on an invalid config.
  FederatedNavigator(const NavigatorConfig& config, const ins::InsState& initial);
  ~FederatedNavigator();
  FederatedNavigator(const FederatedNavigator&) = delete;
  FederatedNavigator& operator=(const FederatedNavigator&) = delete;

  /// Propagates the INS and accumulates the error-state transition.
  ins::StepStatus add_imu(const ImuSample& sample);
  /// Sub-filter 1 (eqs. 9–13).
  FixReport add_lidar(const LidarFix& fix);
  /// Sub-filter 2 (eqs. 14–17).
  FixReport add_visual(const VisualFix& fix);
  /// Sub-filter 3: a wheel-odometry velocity (measurements.hpp).
  FixReport add_odometry(const OdometryFix& fix);
  /// Sub-filter 4: a GNSS position fix (measurements.hpp).
  FixReport add_gnss(const GnssPositionFix& fix);
  /// The IMU's own attitude (an AHRS orientation in the navigation frame): a measurement of the
  /// common states like add_zero_velocity (R/β_i in each sub-filter, no health monitor, no gate),
  /// σ from the fix or attitude_sigma. Refused like a fix (time, non-finite).
  FixReport add_attitude(const AttitudeFix& fix);
  /// Zero-velocity update: the caller knows (e.g. from the IMU's still detector) that the body is
  /// standing still at `time`, so z = v_ins − 0 (the measured axes), H = [0 I 0], R = σ² I with
  /// σ = zupt_sigma. It is a measurement of the common INS states, not of a sensor: each federated
  /// sub-filter takes it with R/β_i (their information sums to R⁻¹, as the process noise is
  /// shared), the centralised EKF with R; then the fusion and feedback follow as after a fix. No
  /// health monitor sees it and it is not gated. Refused (kRefusedTime, ...) as a fix would be.
  FixReport add_zero_velocity(Time time);
  /// Non-holonomic constraint of a wheeled ground robot: its body does not slide sideways (nor, with
  /// the 15-state model, move along its z axis), so the body-axis velocity's y (and z) component is
  /// zero, with σ = nonholonomic_sigma (wheel slip, the IMU's lever arm to the axle). A measurement
  /// of the common INS states like add_zero_velocity; refused the same way.
  FixReport add_nonholonomic(Time time);

  /// kMainFilter: a sub-filter's solution (federation.hpp), fused at once, or at the IMU sample of
  /// its time when that is still to come (kQueued); the reset that answers it is then in
  /// take_fusion_resets(). Refused like a fix: its sensor switched off, non-finite values or a
  /// covariance of the wrong size, older than its sub-filter's previous one or than
  /// remote_horizon. Throws fednav::Error in another role.
  FixReport add_local_solution(const LocalSolution& solution);
  /// kMainFilter: the resets of the fusions since the last call (the first one, at the start).
  [[nodiscard]] std::vector<FusionReset> take_fusion_resets();
  /// kSubFilter: the main filter's reset, applied at the IMU sample of its time (at once when the
  /// INS is there or past it). A reset older than this sub-filter's latest update did not know
  /// that update's solution: only its shares and the other sub-filters' health are taken (the main
  /// filter adds the solutions' increments to what it holds, federation.hpp). Returns false,
  /// ignoring it, when it is older than remote_horizon, not finite, or of the wrong size. Throws
  /// fednav::Error in another role.
  bool add_fusion_reset(const FusionReset& reset);
  /// kSubFilter: the solutions of the updates since the last call.
  [[nodiscard]] std::vector<LocalSolution> take_local_solutions();

  /// The fused navigation state (the corrected INS).
  [[nodiscard]] NavState state() const;
  [[nodiscard]] const ins::InsState& ins_state() const;
  /// The fused INS state moved from the INS time back (or forward) to `time` with the last IMU
  /// sample's rates: a fix between IMU samples is compared with the INS at its own time, and a
  /// front end predicts with it.
  [[nodiscard]] ins::InsState ins_state_at(Time time) const;
  /// The navigator's best estimate at `time`: ins_state_at(time), and for a sub-filter (kSubFilter)
  /// that corrected by its estimate of the common states since the last reset (its INS is only
  /// corrected by the main filter's resets). What the front ends are predicted from.
  [[nodiscard]] ins::InsState estimate_at(Time time) const;
  /// Covariance of the INS errors after the last epoch (n_ins square), propagated to the INS
  /// time: the filter's claim about state() − truth.
  [[nodiscard]] Eigen::MatrixXd covariance() const;
  /// States after every IMU sample (when record_history).
  [[nodiscard]] const std::vector<NavState>& history() const { return history_; }
  /// The history as a trajectory.
  [[nodiscard]] Trajectory trajectory() const;
  /// Health of sub-filter `sensor`: its monitor's; a remote sub-filter's as it reported it
  /// (kMainFilter) or as the last reset gave it (the others of a kSubFilter).
  [[nodiscard]] Health health(SubFilterKind sensor) const;
  [[nodiscard]] const HealthMonitor& monitor(SubFilterKind sensor) const { return monitors_[index(sensor)]; }
  /// β of the last fusion, per sub-filter by index(SubFilterKind) (0 when not fused).
  [[nodiscard]] const std::array<double, kSubFilterCount>& beta() const { return beta_; }
  /// Scale-error estimate δk_c + δk_m of the VO (sub-filter 2 or the centralised EKF).
  [[nodiscard]] double scale_error() const;
  /// Did the latest VO fix fail the scale test (VisualErrorConfig::max_scale_ratio)? The VO's
  /// front end then measures its scale anew and starts a new VisualFix::segment.
  [[nodiscard]] bool visual_scale_failed() const { return visual_scale_fault_; }
  /// Odometer scale-error estimate δs (sub-filter 3 or the centralised EKF): v_odo = (1 + δs) v.
  [[nodiscard]] double odometry_scale_error() const;
  /// Mounting-yaw error estimate δψ_m of the odometer, rad.
  [[nodiscard]] double odometry_mounting_yaw() const;
  /// Residual GNSS frame-yaw estimate δα, rad.
  [[nodiscard]] double gnss_frame_yaw() const;
  [[nodiscard]] const NavigatorStats& stats() const { return stats_; }
  [[nodiscard]] const NavigatorConfig& config() const { return config_; }
  [[nodiscard]] const InsLayout& layout() const { return layout_; }

 private:
  // What the add_* function found in a fix's own values, before process_fix looks at its time.
  enum class FixScreening {
    kValid,            // finite, and the sensor vouches for it
    kNonFinite,        // a NaN or infinite value
    kFlaggedBySensor,  // finite, but the sensor (or the VO's scale test) calls it bad
  };
  // `build` makes the measurement from the INS state at the fix time; `prepare` (optional) acts on
  // the filter that takes it before the update (the LiDAR's degenerate slide).
  FixReport process_fix(SubFilterKind sensor, Time time, FixScreening screening,
                        const std::function<LinearMeasurement(const ins::InsState&, int offset, int n_total)>& build,
                        const std::function<void(SubFilter&)>& prepare = {});
  // Why a measurement at `time` cannot be taken now (non-finite time, no IMU yet, out of order
  // after `last`, too far from the INS time); nullopt when it can.
  [[nodiscard]] std::optional<FixOutcome> timing_refusal(Time time, const std::optional<Time>& last) const;
  // `report` with `outcome`, counted as a refused fix of `sensor`.
  FixReport refuse(SubFilterKind sensor, FixReport report, FixOutcome outcome);
  // A fix of a sub-filter in the fusion: the update, gated when `redundant`. False: numerically
  // unusable (report untouched).
  bool update_with_fix(SubFilterKind sensor, SubFilter& f, const LinearMeasurement& meas, bool redundant,
                       FixReport& report);
  // A fix of an excluded sub-filter: only its innovation, for re-admission. False: numerically
  // unusable (report untouched).
  bool monitor_fix(SubFilterKind sensor, const SubFilter& f, const LinearMeasurement& meas, bool redundant,
                   FixReport& report);
  // A degenerate LiDAR fix, used (DegeneracyHandling::kInflate) or not (kDrop): X_L's position may
  // have slid along the degenerate axes by up to ∫ v_slide dt since the spell began (at the
  // previous fix's time; v_slide from degenerate_slide_rate). With kDrop the grown uncertainty is
  // what lets the sub-filter, re-admitted after the spell, take the odometry's slide into X_L
  // instead of into the navigation solution.
  // During the spell and at the first fix after it, the estimated slide (X_L along those axes) is
  // moved into lidar_offset_, which is taken out of every later LiDAR position: an odometry keeps
  // its slide for good, while the Gauss-Markov X_L would decay it towards zero (τ).
  void inflate_degenerate_slide(SubFilter& f, const LidarFix& fix, std::optional<Time> previous);
  void absorb_degenerate_slide(SubFilter& f);
  // The VO's speed against the INS's (median of the last scale_test_window ratios) within
  // [1/max_scale_ratio, max_scale_ratio] (VisualErrorConfig); the first failure restarts the scale
  // states.
  [[nodiscard]] bool visual_scale_plausible(const VisualFix& fix);
  void restart_visual_scale();
  FixReport update_common_states(Time time, std::optional<Time>& last_time,
                                 const std::function<LinearMeasurement(const ins::InsState&, int n_total)>& build);
  FixReport update_fused_solution(const LinearMeasurement& meas);
  void predict_to_ins_time();
  void fuse_and_feed_back();
  void feed_back_centralized();
  using Shares = std::array<double, kSubFilterCount>;
  // The main filter's output as the sub-filters take it back.
  struct Fusion {
    Eigen::VectorXd x;  // fused common states (zero when nothing was fused)
    bool reset = true;  // the fused sub-filters are reset to (x, P_g/β)
    Shares beta{};      // β of each sub-filter after the fusion
  };
  // The estimates of the healthy sub-filters, in id order, as the main filter takes them.
  [[nodiscard]] std::vector<LocalEstimate> fusion_inputs() const;
  // Appends to `inputs` the prior of each sub-filter that flagged itself since the last fusion;
  // true when there was one.
  bool add_returned_shares(std::vector<LocalEstimate>& inputs) const;
  // The main filter over `inputs` (the healthy sub-filters first, in id order); β of a sub-filter
  // not fused, or of every one when the fusion is not finite, is its nominal β.
  [[nodiscard]] Fusion run_main_filter(const std::vector<LocalEstimate>& inputs, bool shares_returned);
  // Moves every sub-filter to the fused solution: reset or shifted when fused, resynchronised when
  // excluded.
  void return_fusion(const Fusion& fusion);
  // β after a fusion that took in the prior share of a just-excluded filter: the fused filters
  // share the whole prior, the excluded ones get β_nominal (they are resynchronised).
  [[nodiscard]] Shares shares_after_exclusion(const Shares& beta) const;
  [[nodiscard]] bool enabled(SubFilterKind sensor) const;
  [[nodiscard]] bool any_healthy() const;
  // Another sub-filter than `sensor` is healthy: isolation needs a second source.
  [[nodiscard]] bool other_healthy(SubFilterKind sensor) const;
  // The filter that takes the fixes of `sensor`: its sub-filter, or the centralised EKF.
  [[nodiscard]] SubFilter& filter_of(SubFilterKind sensor);
  [[nodiscard]] const SubFilter& filter_of(SubFilterKind sensor) const;
  // Column of sub-filter `sensor`'s first local state in the filter that takes its fixes.
  [[nodiscard]] int local_column(SubFilterKind sensor) const;
  // The local-state value `k` (0-based) of sub-filter `sensor`.
  [[nodiscard]] double local_state(SubFilterKind sensor, int k) const;
  void feed_back(const Eigen::VectorXd& dx);
  [[nodiscard]] bool centralized() const { return config_.mode == MainFilterMode::kCentralized; }
  // The rows of a fix (m rows) of `sensor` on which its re-admission is judged. Centralised EKF,
  // LiDAR: the velocity rows, the only ones the VO also measures; its position and heading rows are
  // compared with the position dead-reckoned with the VO, whose drift the innovation test cannot
  // tell from a LiDAR fault (docs/fusion.md, "Re-admission on the cross-checked rows"). Otherwise
  // every row (VO: the LiDAR measures velocity too; federated modes: see the docs).
  [[nodiscard]] std::vector<int> cross_checked_rows(SubFilterKind sensor, int m) const;
  void count_repair(const CovarianceCheck& check);
  // After an epoch's updates: fuse and feed back (kWhole), and send the reset (kMainFilter), or
  // send the solution of `sensor` (kSubFilter).
  void finish_epoch(std::optional<SubFilterKind> sensor);
  [[nodiscard]] LocalSolution local_solution(SubFilterKind sensor) const;
  // kSubFilter: its common block just before the update of the epoch in progress.
  void note_prior();
  // `solution` (and its prior) at `time`, in this INS's errors at the INS time.
  [[nodiscard]] std::pair<Eigen::VectorXd, Eigen::MatrixXd> remote_block(const ins::InsState& solution,
                                                                         const Eigen::MatrixXd& P, Time time,
                                                                         double beta) const;
  void queue_reset();
  void apply_reset(const FusionReset& reset);
  FixReport fuse_local_solution(const LocalSolution& solution);
  // The resets (kSubFilter) and solutions (kMainFilter) whose time the INS has reached.
  void take_due_messages();
  // `state` at `time` (at most the INS time) moved to the INS time over the kept IMU samples.
  [[nodiscard]] ins::InsState advance(const ins::InsState& state, Time time) const;
  // `P` (common states, sub-filter share β) at `time` propagated to the INS time over the kept steps.
  [[nodiscard]] Eigen::MatrixXd advance_covariance(Eigen::MatrixXd P, Time time, double beta) const;
  void keep_step(const ImuSample& sample, const ins::DiscreteErrorModel& step);
  [[nodiscard]] bool remote_time_kept(Time time) const;
  // β_i of a federated mode (Q_i = Q/β_i, P_i = P/β_i), 1 for the centralised EKF.
  [[nodiscard]] double share(SubFilterKind kind) const;

  NavigatorConfig config_;
  InsLayout layout_;
  ins::Strapdown ins_;
  std::unique_ptr<MainFilter> main_;
  std::vector<SubFilter> filters_;  // federated: one per SubFilterKind; centralised: one
  std::array<HealthMonitor, kSubFilterCount> monitors_;
  Shares beta_{};
  std::array<bool, kSubFilterCount> fused_last_{};  // fused at the last fusion
  std::array<std::optional<Time>, kSubFilterCount> last_fix_time_;
  std::optional<Time> last_zupt_time_;
  std::optional<Time> last_nonholonomic_time_;
  std::optional<Time> last_attitude_time_;
  std::array<int, kSubFilterCount> centralized_offset_{};   // first local column of each block (centralised EKF)
  std::optional<Time> degenerate_since_;                    // start of the current degenerate LiDAR spell
  double degenerate_elapsed_ = 0.0;                         // s, of that spell at the last degenerate fix
  double degenerate_slide_sigma_ = 0.0;                     // m, σ of the slide X_L was given over that spell
  Eigen::MatrixXd degenerate_axes_;                         // of the current (or last) spell, measured axes
  Eigen::Vector3d lidar_offset_ = Eigen::Vector3d::Zero();  // estimated odometry slide, nav
  std::deque<double> visual_speed_ratios_;                  // |v_VO| / |v_INS| of the latest fixes
  bool visual_scale_fault_ = false;                         // the last VO fix failed the scale test
  int visual_segment_ = 0;                                  // VisualFix::segment of the latest fix
  Eigen::MatrixXd Phi_acc_;
  Eigen::MatrixXd Q_acc_;
  // INS motion since the last epoch, for the distance-driven LiDAR drift (LidarDriftModel)
  Eigen::Vector3d epoch_displacement_ = Eigen::Vector3d::Zero();  // m, ∫ v_nav dt
  double epoch_distance_ = 0.0;                                   // m, ∫ |v_nav| dt
  Eigen::MatrixXd P_global_;
  Time epoch_time_ = 0.0;
  bool started_ = false;
  std::vector<NavState> history_;
  NavigatorStats stats_;
  // federation (kSubFilter, kMainFilter)
  struct KeptStep {
    ImuSample sample;
    Eigen::MatrixXd Phi, Qd;  // of the step that ended at the sample (empty for the first)
  };
  std::deque<KeptStep> kept_steps_;  // the last remote_horizon s of IMU samples
  struct RemoteState {
    Health health = Health::kNotStarted;
    double innovation_ratio = 1.0, innovation_scale = 1.0;
  };
  std::array<RemoteState, kSubFilterCount> remote_{};  // sub-filters known from messages only
  std::vector<FusionReset> resets_out_;
  std::vector<LocalSolution> solutions_out_;
  std::optional<std::pair<Eigen::VectorXd, Eigen::MatrixXd>> prior_;  // kSubFilter: of the epoch in progress
  std::deque<FusionReset> resets_due_;                                // kSubFilter: resets for INS times still to come
  std::deque<LocalSolution> solutions_due_;  // kMainFilter: solutions for INS times still to come
  std::uint64_t reset_sequence_ = 0;         // the last reset sent (kMainFilter) or applied (kSubFilter)
  std::optional<Time> last_solution_time_;   // kSubFilter: the epoch of its latest solution
  bool last_fusion_reset_ = true;            // the last fusion reset the sub-filters' covariances
};

}  // namespace fednav::fusion
