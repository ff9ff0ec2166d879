#pragma once
/// @file
/// Strapdown mechanisation in the ENU navigation frame (nav_frame.hpp) at IMU rate.
///
/// Between samples k−1 and k the gyro rate and the specific force are modelled as quadratic in
/// time through samples k−2, k−1, k (a three-sample scheme; linear through k−1, k when k−2 is missing
/// or a gap precedes it). On that model the step integrates, to third order in the interval T:
/// - attitude: rotation vector φ = Δθ + ½∫α×ω (the coning term, closed form for the polynomial
///   model; α(τ) = ∫₀^τ ω), R_k = exp(−ω_ie T) · R_{k−1} · exp(φ);
/// - velocity: Δv_b = ∫₀^T exp([α(τ)×]) f(τ) dτ (rotation compensation and sculling) by 3-point
///   Gauss–Legendre quadrature, v_k = v_{k−1} + (I − ½T[ω_ie×]) R_{k−1} Δv_b + (g − 2 ω_ie × v_{k−1}) T;
/// - position: p_k = p_{k−1} + v_{k−1} T + (I − ⅓T[ω_ie×]) R_{k−1} ∫₀^T (T − τ) exp([α(τ)×]) f(τ) dτ
///   + (g − 2 ω_ie × v_{k−1}) T²/2 (the [ω_ie×] terms: the nav frame turns with the Earth in the step).
/// With point samples of the rates at 200 Hz this keeps the attitude error of a 10 Hz coning motion
/// about 100 times below that of the linear (two-sample) model (tests/ins/strapdown_test.cpp).
/// Measured rates are compensated by the state's bias estimates before integration.
///
/// Bad input is a returned status, never a crash: an out-of-order, duplicate or non-finite sample
/// is refused (the state is unchanged); a gap longer than `gap_factor` nominal periods is bridged
/// on the linear model in sub-steps of one nominal period and reported; a reading at or beyond the
/// sensor's range is integrated as it is and flagged as saturated. `stats()` counts all of these.

#include <fednav/core/sensor_data.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/ins/nav_frame.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <optional>

namespace fednav::ins {

/// Settings of the mechanisation.
struct StrapdownConfig {
  NavFrameConfig frame;           ///< gravity model, latitude, Earth rate
  double nominal_period = 0.005;  ///< s, the IMU's sample period (200 Hz)
  double gap_factor = 3.0;        ///< a step longer than gap_factor × nominal_period is a gap (> 1)
  double gyro_range = 34.9;       ///< rad/s, full scale per axis (±2000 °/s, MPU-9250); ≤ 0 = no check
  double accel_range = 156.9;     ///< m/s², full scale per axis (±16 g, MPU-9250); ≤ 0 = no check
  /// Ground robot on a level floor: keep the vertical velocity at zero and the height at its
  /// initial value (the 12-state error model of eq. 8 has no vertical channel).
  bool hold_vertical = false;
};

/// What one call of `propagate` did.
enum class StepOutcome {
  kPropagated,         ///< the state moved to the sample's time
  kStarted,            ///< first sample at the state's time: kept as the previous sample only
  kRefusedOutOfOrder,  ///< sample time earlier than the state's time: ignored
  kRefusedDuplicate,   ///< sample time equal to the last sample's time: ignored
  kRefusedNonFinite,   ///< NaN or infinite value in the sample: ignored
};

/// The status of one propagation step.
struct StepStatus {
  StepOutcome outcome = StepOutcome::kPropagated;
  double dt = 0.0;           ///< s, the interval integrated (0 when refused)
  bool gap_bridged = false;  ///< dt was longer than gap_factor × nominal_period
  bool saturated = false;    ///< some axis of the sample was at or beyond its range
  /// True when the state moved (kPropagated).
  [[nodiscard]] bool ok() const { return outcome == StepOutcome::kPropagated; }
};

/// Counters over the life of a Strapdown.
struct StrapdownStats {
  std::size_t propagated = 0;  ///< samples integrated
  std::size_t refused_out_of_order = 0;
  std::size_t refused_duplicate = 0;
  std::size_t refused_non_finite = 0;
  std::size_t gaps_bridged = 0;  ///< steps longer than gap_factor × nominal_period
  double bridged_time = 0.0;     ///< s, total duration of those steps
  std::size_t saturated = 0;     ///< samples flagged as saturated
  std::size_t corrections = 0;   ///< calls of apply_correction
};

/// Estimated INS errors to feed back, in the conventions of error_model.hpp:
/// every error is INS minus truth, the misalignment φ satisfies R_true ≈ exp(φ) R_ins, and the bias
/// errors are the residual (uncompensated) sensor errors in body axes.
struct ErrorCorrection {
  Eigen::Vector3d delta_p_nav = Eigen::Vector3d::Zero();      ///< δp = p_ins − p_true, m (ENU)
  Eigen::Vector3d delta_v_nav = Eigen::Vector3d::Zero();      ///< δv = v_ins − v_true, m/s (ENU)
  Eigen::Vector3d phi_nav = Eigen::Vector3d::Zero();          ///< misalignment φ, rad (ENU)
  Eigen::Vector3d accel_bias_body = Eigen::Vector3d::Zero();  ///< ∇ = f_ins − f_true, m/s² (body)
  Eigen::Vector3d gyro_bias_body = Eigen::Vector3d::Zero();   ///< ε = ω_ins − ω_true, rad/s (body)
};

/// Applies `correction` to a state as Strapdown::apply_correction does, without the vertical
/// hold: p −= δp, v −= δv, R ← exp(φ) R, accel_bias += ∇, gyro_bias += ε.
[[nodiscard]] InsState corrected(InsState state, const ErrorCorrection& correction);

/// The strapdown INS.
class Strapdown {
 public:
  /// Starts at `initial` (its time is the time of the first sample or earlier). Throws
  /// fednav::Error on an invalid config (non-positive period, gap_factor ≤ 1) or a non-finite state.
  Strapdown(const StrapdownConfig& config, const InsState& initial);

  /// Integrates from the state's time to the sample's time (see the file comment).
  StepStatus propagate(const ImuSample& sample);

  /// Feeds back estimated errors and so resets them to zero in the INS (closed-loop correction):
  /// p −= δp, v −= δv, R ← exp(φ) R, accel_bias += ∇, gyro_bias += ε.
  void apply_correction(const ErrorCorrection& correction);

  /// Replaces the whole state (e.g. after alignment); the kept samples stay only when the new
  /// state has the time of the last sample.
  void reset(const InsState& state);

  [[nodiscard]] const InsState& state() const { return state_; }
  [[nodiscard]] const StrapdownStats& stats() const { return stats_; }
  [[nodiscard]] const StrapdownConfig& config() const { return config_; }
  /// The last accepted sample (raw, not bias-compensated), if any: what the error model needs.
  [[nodiscard]] const std::optional<ImuSample>& last_sample() const { return previous_; }

 private:
  /// ω(τ) = w0 + w1 τ + w2 τ², f(τ) = f0 + f1 τ + f2 τ² on [0, T] (bias-compensated).
  struct Polynomial {
    Eigen::Vector3d w0, w1, w2, f0, f1, f2;
  };
  /// Bias-compensated rates at the start (sample k−1) and the end (sample k) of a step.
  struct Endpoints {
    Eigen::Vector3d w0, f0, w1, f1;
  };
  void integrate(const Polynomial& model, double T);
  /// Settles the samples that do not advance the state (non-finite, out of order, a duplicate, the
  /// first one) in `status`; true when `sample` was one of them.
  bool settle_non_step(const ImuSample& sample, double dt, StepStatus& status);
  /// A gap: the linear model between the endpoints, integrated in sub-steps of about one nominal period.
  void bridge_gap(const Endpoints& e, double dt);
  /// The model over one regular step: linear between the endpoints, quadratic through sample k−2
  /// when it is kept.
  [[nodiscard]] Polynomial step_model(const Endpoints& e, const ImuSample& start, double dt) const;

  StrapdownConfig config_;
  InsState state_;
  StrapdownStats stats_;
  std::optional<ImuSample> previous_;   // sample k−1
  std::optional<ImuSample> previous2_;  // sample k−2, when no gap lies between it and k−1
  Eigen::Vector3d gravity_nav_;
  Eigen::Vector3d earth_rate_nav_;
  double initial_height_ = 0.0;
};

}  // namespace fednav::ins
