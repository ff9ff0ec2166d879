#include <fednav/fusion/health_monitor.hpp>

#include <fednav/core/error.hpp>
#include <fednav/fusion/chi_square.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::fusion {

std::string to_string(Health health) {
  switch (health) {
    case Health::kNotStarted:
      return "not-started";
    case Health::kHealthy:
      return "healthy";
    case Health::kFlagged:
      return "flagged";
    case Health::kProbation:
      return "probation";
  }
  return "unknown";
}

HealthMonitor::HealthMonitor(FaultDetectionConfig config) : config_(config) {
  if (config_.window < 1 || config_.readmit_after < 1) {
    throw Error("fault detection: window and readmit_after must be at least 1");
  }
  if (!(config_.window_probability > 0.0 && config_.window_probability < 1.0) || config_.gate_probability < 0.0 ||
      config_.gate_probability >= 1.0) {
    throw Error("fault detection: probabilities must be in (0, 1) (gate: 0 = off)");
  }
}

void HealthMonitor::exclude(Health to) {
  if (health_ == Health::kHealthy || health_ == Health::kNotStarted) ++stats_.exclusions;
  health_ = to;
  reentry_ = false;
  window_.clear();
  consecutive_pass_ = 0;
}

void HealthMonitor::set_sensor_flag(bool ok) {
  if (!ok) {
    if (health_ != Health::kFlagged) exclude(Health::kFlagged);
    return;
  }
  if (health_ == Health::kFlagged) health_ = Health::kProbation;  // recovered: prove it first
}

double HealthMonitor::quantile(double p, int dof, std::map<int, double>& cache) const {
  const auto it = cache.find(dof);
  if (it != cache.end()) return it->second;
  const double value = chi_square_quantile(p, dof);
  cache.emplace(dof, value);
  return value;
}

double HealthMonitor::gate(int m) const {
  return config_.gate_probability > 0.0 && !reentry_ ? quantile(config_.gate_probability, m, gate_cache_) : 0.0;
}

void HealthMonitor::force_readmit() {
  if (health_ != Health::kProbation) return;
  health_ = Health::kHealthy;
  ++stats_.readmissions;
  window_.clear();
  consecutive_pass_ = 0;
}

void HealthMonitor::record(double nis, int m, bool redundant, bool cross_checked_only) {
  ++stats_.innovations;
  if (health_ == Health::kFlagged) return;
  if (health_ == Health::kNotStarted) health_ = Health::kHealthy;
  if (health_ == Health::kHealthy && reentry_) {
    reentry_ = false;  // the re-entry update: the drift while out, not a sensor error (header)
    return;
  }
  window_.emplace_back(nis, m);
  while (static_cast<int>(window_.size()) > config_.window) window_.pop_front();
  if (health_ == Health::kHealthy) {
    double sum = 0.0;
    int dof = 0;
    for (const auto& [value, dim] : window_) {
      sum += value;
      dof += dim;
    }
    if (redundant && sum > quantile(config_.window_probability, dof, window_cache_)) exclude(Health::kProbation);
    return;
  }
  // kProbation: count consecutive consistent innovations
  consecutive_pass_ = nis <= quantile(config_.window_probability, m, window_cache_) ? consecutive_pass_ + 1 : 0;
  if (consecutive_pass_ >= config_.readmit_after) {
    health_ = Health::kHealthy;
    ++stats_.readmissions;
    window_.clear();
    consecutive_pass_ = 0;
    reentry_ = cross_checked_only;
  }
}

double HealthMonitor::innovation_ratio() const {
  double sum = 0.0;
  int dof = 0;
  for (const auto& [value, dim] : window_) {
    sum += value;
    dof += dim;
  }
  return dof > 0 ? sum / dof : 1.0;
}

double HealthMonitor::innovation_scale(double decay, double probability) const {
  double w = 1.0, sum_nis = 0.0, sum_m = 0.0, sum_w2m = 0.0;
  for (auto it = window_.rbegin(); it != window_.rend(); ++it, w *= decay) {
    sum_nis += w * it->first;
    sum_m += w * it->second;
    sum_w2m += w * w * it->second;
  }
  if (!(sum_m > 0.0) || !std::isfinite(sum_nis)) return 1.0;
  const double s = sum_nis / sum_m;
  const double nu = std::round(100.0 * sum_m * sum_m / sum_w2m) / 100.0;
  const long key = std::lround(100.0 * nu);
  auto it = scale_cache_.find(key);
  if (it == scale_cache_.end()) it = scale_cache_.emplace(key, chi_square_quantile(probability, nu) / nu).first;
  return std::max(1.0, s / it->second);
}

}  // namespace fednav::fusion
