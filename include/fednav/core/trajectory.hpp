#pragma once
/// @file
/// A stamped trajectory: poses T_world_body at strictly increasing times.

#include <fednav/core/se3.hpp>
#include <fednav/core/time.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace fednav {

/// One pose of a trajectory.
struct StampedPose {
  Time time = 0.0;   ///< seconds
  SE3 T_world_body;  ///< the body's pose in the trajectory's world frame
};

/// Poses at strictly increasing times. `push_back` refuses a time that does not increase, so that
/// every consumer (association, interpolation, metrics) can rely on the order.
class Trajectory {
 public:
  Trajectory() = default;

  /// Appends a pose; throws fednav::Error if `time` is not greater than the last time or not finite.
  void push_back(Time time, const SE3& T_world_body);
  /// Appends a pose (same rule as above).
  void push_back(const StampedPose& pose) { push_back(pose.time, pose.T_world_body); }

  [[nodiscard]] std::size_t size() const { return times_.size(); }
  [[nodiscard]] bool empty() const { return times_.empty(); }
  [[nodiscard]] Time time(std::size_t i) const { return times_[i]; }
  [[nodiscard]] const SE3& pose(std::size_t i) const { return poses_[i]; }
  [[nodiscard]] StampedPose operator[](std::size_t i) const { return {times_[i], poses_[i]}; }
  [[nodiscard]] const std::vector<Time>& times() const { return times_; }
  [[nodiscard]] const std::vector<SE3>& poses() const { return poses_; }

  /// The pose at time t, interpolated on SE(3) between its neighbours; nothing outside
  /// [front time, back time].
  [[nodiscard]] std::optional<SE3> interpolate(Time t) const;
  /// Index of the pose nearest in time to t (the trajectory must not be empty).
  [[nodiscard]] std::size_t nearest_index(Time t) const;

  /// Path length: the sum of distances between consecutive positions (m).
  [[nodiscard]] double path_length() const;

  /// Applies T_new_world on the left of every pose.
  void transform(const SE3& T_new_world);

 private:
  std::vector<Time> times_;
  std::vector<SE3> poses_;
};

}  // namespace fednav
