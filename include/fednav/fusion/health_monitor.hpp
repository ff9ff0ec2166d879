#pragma once
/// @file
/// Fault detection and isolation for one sub-filter: a χ² gate on each innovation, a windowed χ²
/// test on the sum of the recent NIS values, and the sensor's own health flag (VO tracking, LiDAR
/// degeneracy). A sub-filter that fails is excluded from fusion; while excluded it keeps computing
/// innovations against the fused solution (it is reset to it at every fusion) without updating,
/// and is re-admitted after `readmit_after` consecutive innovations pass (the caller may pass the
/// NIS of only the rows the other sensors cross-check, see record).
///
/// Isolation needs redundancy: with no other healthy sub-filter, a failed innovation test cannot
/// tell a bad sensor from a drifted INS, so the caller passes `redundant = false`, the gate and the
/// windowed test are not applied, and a sub-filter on probation is re-admitted at once.

#include <cstddef>
#include <deque>
#include <map>
#include <string>

namespace fednav::fusion {

/// Settings of the fault detection.
struct FaultDetectionConfig {
  double gate_probability = 0.9999;   ///< one innovation is refused when NIS > χ²_p(m); 0 = no gate
  int window = 10;                    ///< innovations in the windowed test (≥ 1)
  double window_probability = 0.999;  ///< exclude when Σ NIS > χ²_p(Σ m) over the window; higher → fewer alarms
  int readmit_after = 5;  ///< consecutive innovations with NIS ≤ χ²_p(m) (p = window_probability) to re-admit
};

/// The health of a sub-filter.
enum class Health {
  kNotStarted,  ///< no measurement yet: not part of the fusion
  kHealthy,     ///< updates and takes part in the fusion
  kFlagged,     ///< the sensor says its output is bad (VO lost, LiDAR degenerate): no update, excluded
  kProbation,   ///< failed the innovation test or just recovered from a flag: monitored, excluded
};

/// A short name of a health state ("healthy", "flagged", ...).
[[nodiscard]] std::string to_string(Health health);

/// Counters of a monitor.
struct HealthStats {
  std::size_t innovations = 0;   ///< innovations recorded
  std::size_t gated = 0;         ///< single innovations refused by the gate
  std::size_t exclusions = 0;    ///< transitions into kFlagged or kProbation
  std::size_t readmissions = 0;  ///< transitions back to kHealthy
};

/// The state machine of one sub-filter's health.
class HealthMonitor {
 public:
  explicit HealthMonitor(FaultDetectionConfig config = {});

  /// The sensor's own flag for the current measurement; false → kFlagged.
  void set_sensor_flag(bool ok);
  /// The χ² gate for an innovation of dimension m (0 when gating is off, and for the re-entry
  /// update, see record).
  [[nodiscard]] double gate(int m) const;
  /// Records the NIS of an innovation of dimension m and moves the state machine; without
  /// redundancy the windowed test cannot exclude. `cross_checked_only`: on probation, the NIS is
  /// of the rows the other sensors also measure (m of them), not of the whole fix. A re-admission
  /// on such rows makes the next innovation the re-entry update: ungated and not part of the
  /// windowed test, since its other rows carry what the state drifted while the sensor was out,
  /// which the other sensors could not correct (a LiDAR against the position dead-reckoned with
  /// the VO), not an error of the sensor.
  void record(double nis, int m, bool redundant = true, bool cross_checked_only = false);
  /// kProbation → kHealthy (the last source left is taken back without proof).
  void force_readmit();
  /// Counts a single innovation refused by the gate.
  void count_gated() { ++stats_.gated; }

  [[nodiscard]] Health health() const { return health_; }
  /// True when the sub-filter updates and is fused.
  [[nodiscard]] bool healthy() const { return health_ == Health::kHealthy; }
  /// Mean NIS / m over the window (1 for a consistent filter; 1 when empty).
  [[nodiscard]] double innovation_ratio() const;
  /// Covariance scale of the recent innovations beyond what a consistent filter shows: the
  /// weighted least-squares estimate ŝ = Σ w_j NIS_j / Σ w_j m_j of E[NIS_j] = s m_j over the window
  /// (w_j = decay^age, newest 1), divided by χ²_p(ν)/ν (ν = (Σ w m)²/Σ w² m, its effective dof)
  /// and floored at 1. 1 when the window is empty.
  [[nodiscard]] double innovation_scale(double decay, double probability) const;
  [[nodiscard]] const HealthStats& stats() const { return stats_; }

 private:
  void exclude(Health to);
  // χ²_p(dof), memoised: the quantile is iterative and the same few dof come back every update.
  [[nodiscard]] double quantile(double p, int dof, std::map<int, double>& cache) const;

  FaultDetectionConfig config_;
  Health health_ = Health::kNotStarted;
  std::deque<std::pair<double, int>> window_;
  int consecutive_pass_ = 0;
  bool reentry_ = false;  // re-admitted on cross-checked rows, its first update not made yet
  HealthStats stats_;
  mutable std::map<int, double> gate_cache_;
  mutable std::map<int, double> window_cache_;
  mutable std::map<long, double> scale_cache_;  // χ²_p(ν)/ν by round(100 ν)
};

}  // namespace fednav::fusion
