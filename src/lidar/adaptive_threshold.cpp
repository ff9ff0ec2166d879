#include <fednav/lidar/adaptive_threshold.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::lidar {

void AdaptiveThreshold::update(const SE3& T_predicted_estimated, double motion) {
  if (!(motion >= config_.min_motion)) return;
  const double e = T_predicted_estimated.rotation().angle() * max_range_ + T_predicted_estimated.translation().norm();
  if (!std::isfinite(e)) return;
  sum_squares_ += e * e;
  ++count_;
}

double AdaptiveThreshold::threshold() const {
  if (count_ == 0) return config_.initial;
  const double sigma = std::sqrt(sum_squares_ / static_cast<double>(count_));
  return std::max(config_.sigma_factor * sigma, config_.min_threshold);
}

}  // namespace fednav::lidar
