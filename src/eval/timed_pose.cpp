#include <fednav/core/error.hpp>
#include <fednav/eval/timed_pose.hpp>

#include <string>

namespace fednav::eval {
namespace {

TimedPose from_stamped(const StampedPose& pose) {
  TimedPose timed;
  timed.time = pose.time;
  timed.T_world_body.matrix() = pose.T_world_body.matrix();
  return timed;
}

}  // namespace

std::vector<TimedPose> timed_poses(const Trajectory& trajectory) {
  std::vector<TimedPose> poses;
  poses.reserve(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) poses.push_back(from_stamped(trajectory[i]));
  return poses;
}

std::vector<TimedPose> timed_poses(std::span<const StampedPose> stamped) {
  std::vector<TimedPose> poses;
  poses.reserve(stamped.size());
  for (const StampedPose& pose : stamped) poses.push_back(from_stamped(pose));
  return poses;
}

std::vector<TimedPose> timed_poses(std::span<const Eigen::Matrix<double, 3, 4>> matrices, std::span<const Time> times) {
  if (!times.empty() && times.size() != matrices.size()) {
    throw Error(std::to_string(matrices.size()) + " poses but " + std::to_string(times.size()) + " times");
  }
  std::vector<TimedPose> poses(matrices.size());
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    poses[i].time = times.empty() ? static_cast<Time>(i) : times[i];
    poses[i].T_world_body.matrix().topRows<3>() = matrices[i];
  }
  return poses;
}

}  // namespace fednav::eval
