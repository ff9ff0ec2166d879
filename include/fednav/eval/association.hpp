#pragma once
/// @file
/// Matching the poses of an estimate to those of a reference: by nearest timestamp, as evo's
/// `sync.associate_trajectories`, or index by index for files without timestamps (KITTI).
///
/// The inputs are poses in time order. Repeated timestamps are allowed (real files have them and
/// evo keeps them, see io/trajectory_io.hpp); times that go back are an error.

#include <fednav/core/time.hpp>
#include <fednav/eval/timed_pose.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <span>
#include <vector>

namespace fednav::eval {

/// Matched poses: ref[k] and est[k] belong to the same instant. The poses are T_world_body in each
/// trajectory's own world frame (alignment relates the two).
struct PosePairs {
  std::vector<Time> times;             ///< time of each pair (the estimate's timestamp), s
  std::vector<Eigen::Isometry3d> ref;  ///< reference (ground-truth) poses
  std::vector<Eigen::Isometry3d> est;  ///< estimated poses, same length
  std::vector<std::size_t> ref_index;  ///< index of ref[k] in the reference poses
  std::vector<std::size_t> est_index;  ///< index of est[k] in the estimated poses

  [[nodiscard]] std::size_t size() const { return ref.size(); }
  /// Reserves room for n pairs in every member.
  void reserve(std::size_t n);
};

/// Association settings (evo_ape / evo_rpe: --t_max_diff).
struct AssociationConfig {
  double max_dt = 0.01;  ///< largest accepted |t_ref − t_est| of a pair, s; > 0, lower → fewer, tighter pairs
};

/// Matches by timestamp exactly as evo: every pose of the shorter list (the estimate when both have
/// the same length) takes the pose of the longer one nearest in time (the first one on a tie), and
/// the pair is kept when |Δt| ≤ max_dt; a pose of the longer list may be matched more than once.
/// One merge of the two sorted lists: O(n + m). Throws fednav::Error when either list is empty, has
/// a non-finite time or goes back in time, max_dt is not positive, or no pair is found (the message
/// gives both time ranges).
[[nodiscard]] PosePairs associate_by_time(std::span<const TimedPose> ref, std::span<const TimedPose> est,
                                          const AssociationConfig& config = {});

/// Pairs pose i with pose i (KITTI pose files have no timestamps). Throws fednav::Error when the
/// sizes differ or the lists are empty.
[[nodiscard]] PosePairs associate_by_index(std::span<const TimedPose> ref, std::span<const TimedPose> est);

}  // namespace fednav::eval
