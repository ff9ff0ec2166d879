#include <fednav/core/error.hpp>
#include <fednav/core/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fednav {

void Trajectory::push_back(Time time, const SE3& T_world_body) {
  if (!std::isfinite(time)) throw Error("trajectory: time is not finite");
  if (!T_world_body.translation().allFinite() || !T_world_body.rotation().quaternion().coeffs().allFinite()) {
    throw Error("trajectory: pose at t=" + std::to_string(time) + " is not finite");
  }
  if (!times_.empty() && time <= times_.back()) {
    throw Error("trajectory: time " + std::to_string(time) + " does not increase (previous " +
                std::to_string(times_.back()) + ")");
  }
  times_.push_back(time);
  poses_.push_back(T_world_body);
}

std::optional<SE3> Trajectory::interpolate(Time t) const {
  if (empty() || t < times_.front() || t > times_.back()) return std::nullopt;
  const auto upper = std::lower_bound(times_.begin(), times_.end(), t);
  const auto i = static_cast<std::size_t>(upper - times_.begin());
  if (times_[i] == t) return poses_[i];
  const double s = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return SE3::interpolate(poses_[i - 1], poses_[i], s);
}

std::size_t Trajectory::nearest_index(Time t) const {
  const auto upper = std::lower_bound(times_.begin(), times_.end(), t);
  if (upper == times_.begin()) return 0;
  if (upper == times_.end()) return times_.size() - 1;
  const auto i = static_cast<std::size_t>(upper - times_.begin());
  return (times_[i] - t) < (t - times_[i - 1]) ? i : i - 1;
}

double Trajectory::path_length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    length += (poses_[i].translation() - poses_[i - 1].translation()).norm();
  }
  return length;
}

void Trajectory::transform(const SE3& T_new_world) {
  for (SE3& pose : poses_) pose = T_new_world * pose;
}

}  // namespace fednav
