#pragma once
/// @file
/// The main filter of the federation (eqs. 18–19 and the baselines of docs/paper.md §5), one small
/// interface with one implementation per mode; a mode is chosen by name in the configuration.
///
/// Every mode fuses the common (INS error) states of the sub-filters that take part in this
/// epoch and returns the fused estimate with the information-distribution factors β_i (Σ β_i = 1).
/// Every mode splits the information: the sub-filters run with Q_i = β_i⁻¹ Q and P_i(0) =
/// β_i⁻¹ P(0) (β_i fixed in the classic modes, dynamic in paper-wls and adaptive). The resetting
/// modes (classic, paper-wls) then set P_i = β_i⁻¹ P_g after each fusion; the others
/// (classic-no-reset, adaptive) keep each sub-filter's covariance. In every mode the fused
/// estimate is fed back to the INS and every sub-filter's mean is moved to the fused one.

#include <fednav/fusion/sub_filter_kind.hpp>

#include <Eigen/Core>

#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace fednav::fusion {

/// The main-filter modes.
enum class MainFilterMode {
  kPaperWls,  ///< "paper-wls": X = a X̂₁ + b X̂₂, a + b = 1, a, b by weighted least squares (eqs. 18–19), the dynamic β
  kClassic,         ///< "classic": Carlson's federated filter, fixed β, fusion-reset
  kClassicNoReset,  ///< "classic-no-reset": Carlson's federated filter, fixed β, no reset
  kAdaptive,        ///< "adaptive": minimum-variance fusion, covariances scaled by innovation statistics
  kCentralized,     ///< "centralized": one EKF over all measurements (the navigator runs no main filter)
  /// "hybrid": the paper's hybrid federated filter, corrected (docs/fusion.md): X = a X̂₁ + b X̂₂ with
  /// matrix weights a + b = I of minimum variance, each sub-filter's covariance scaled by the weighted
  /// least-squares estimate of its innovation-covariance scale over the last k epochs (weights
  /// decay^age); β_i, the sub-filters' shares of the position information (trace of a_i over the
  /// position states), are the dynamic information-distribution factors; fusion-reset.
  kHybrid,
};

/// The mode of a name ("paper-wls", "hybrid", "classic", "classic-no-reset", "adaptive", "centralized");
/// throws fednav::Error naming the valid names otherwise.
[[nodiscard]] MainFilterMode parse_main_filter_mode(const std::string& name);
/// The name of a mode.
[[nodiscard]] std::string to_string(MainFilterMode mode);
/// All modes: paper-wls, hybrid, classic, classic-no-reset, adaptive, centralized.
[[nodiscard]] std::vector<MainFilterMode> all_main_filter_modes();

/// Settings of the main filter.
struct MainFilterConfig {
  /// β of sub-filter 1 (LiDAR) in the classic modes, (0, 1); sub-filter 2 gets 1 − β₁. With one
  /// sub-filter taking part, it gets β = 1.
  double classic_beta_lidar = 0.5;
  int wls_window = 10;  ///< paper-wls: k, epochs in the least-squares window (eq. 19)
  double wls_decay =
      0.8;  ///< paper-wls, hybrid: weight of an epoch j steps old is decay^j, (0, 1]; lower → recent epochs count more
  /// hybrid: a sub-filter's covariance is inflated only by the part of its innovation scale that a
  /// consistent filter exceeds with probability 1 − p (s_i = max(1, ŝ_i / (χ²_p(ν)/ν)), ν the
  /// effective dof of the weighted window, ≈ 50 with the defaults: s_i > 1 once ŝ_i > 2.1);
  /// higher → fewer inflations. (0, 1). Tuned on the benchmark's seeds 1–3 (0.99 inflated the
  /// LiDAR filter for its ordinary model mismatch: 1.36× the centralised error instead of 1.03×).
  double hybrid_consistency_probability = 0.999999;
  double min_beta = 0.05;  ///< floor of every dynamic β (paper-wls, adaptive), keeps P_i = P_g/β bounded
  /// At a reset, inflate the part of the local states (X_L, δk) explained by the common states
  /// together with them (true, consistent) or keep the local marginals (false; better on the
  /// EuRoC real-IMU test, over-confident on the synthetic LiDAR drift). See SubFilter::reset_common.
  bool split_local_states = true;
};

/// One sub-filter's contribution to a fusion.
struct LocalEstimate {
  SubFilterKind id = SubFilterKind::kLidar;  ///< which sub-filter: the nominal β and the WLS history use it
  Eigen::VectorXd x;                         ///< common-state estimate
  Eigen::MatrixXd P;                         ///< its covariance
  double innovation_ratio = 1.0;             ///< windowed mean NIS / dof of the sub-filter (adaptive mode)
  /// hybrid mode: covariance scale s_i ≥ 1 from the weighted least squares of the recent
  /// innovations (HealthMonitor::innovation_scale); 1 = consistent.
  double innovation_scale = 1.0;
};

/// The fused common state.
struct FusedEstimate {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;
  std::vector<double> beta;  ///< per input, in input order; Σ = 1
  bool reset = true;         ///< the sub-filters are reset to (x, P/β) after the fusion
};

/// The main filter.
class MainFilter {
 public:
  virtual ~MainFilter() = default;
  /// Fuses one or more local estimates (same size). One input is returned as it is, β = 1.
  virtual FusedEstimate fuse(const std::vector<LocalEstimate>& inputs) = 0;
  /// β that sub-filter `id` starts with and keeps while it is not fused.
  [[nodiscard]] virtual double nominal_beta(SubFilterKind id) const = 0;
};

/// The main filter of a mode (not kCentralized). `share_states` are the common states whose
/// information shares are the dynamic β_i of the hybrid and adaptive modes (indices; empty = all
/// states); the navigator gives the position states. Throws fednav::Error on an invalid config.
[[nodiscard]] std::unique_ptr<MainFilter> make_main_filter(MainFilterMode mode, const MainFilterConfig& config,
                                                           std::vector<int> share_states = {});

/// Information fusion of independent estimates: P_g⁻¹ = Σ s_i⁻¹ P_i⁻¹, x_g = P_g Σ s_i⁻¹ P_i⁻¹ x_i
/// (s_i = 1: Carlson's master filter; s_i > 1 inflates an estimate). Returns also the information
/// shares over `share_states`, Σ_k (s_i⁻¹ P_i⁻¹ P_g)_kk / |share_states| (all states when empty),
/// which sum to 1.
[[nodiscard]] FusedEstimate information_fusion(const std::vector<LocalEstimate>& inputs,
                                               const std::vector<double>& scale,
                                               const std::vector<int>& share_states = {});

}  // namespace fednav::fusion
