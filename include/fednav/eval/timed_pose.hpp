#pragma once
/// @file
/// The pose type the evaluation computes on.
///
/// evo computes on 4x4 matrices as they are read: the rotation block of a KITTI pose file (7
/// significant digits) is not exactly orthonormal, and evo's inverse is [Rᵀ, −Rᵀ t] (`lie.se3_inverse`)
/// all the same. Turning such a pose into an SE3 first (a unit quaternion) changes relative-pose errors
/// by up to 1e-4 of their value, so the evaluation keeps the matrices: Eigen::Isometry3d stores the
/// block unchanged and its inverse is exactly evo's.

#include <fednav/core/time.hpp>
#include <fednav/core/trajectory.hpp>

#include <Eigen/Geometry>

#include <span>
#include <vector>

namespace fednav::eval {

/// One pose of a trajectory to evaluate.
struct TimedPose {
  Time time = 0.0;                                                 ///< s (the frame index for KITTI files)
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  ///< [R t; 0 1] as read
};

/// The poses of a trajectory.
[[nodiscard]] std::vector<TimedPose> timed_poses(const Trajectory& trajectory);
/// The poses of a list (repeated timestamps are kept).
[[nodiscard]] std::vector<TimedPose> timed_poses(std::span<const StampedPose> poses);
/// Poses from 3x4 matrices [R | t] (KITTI) at the given times; `times` empty: the frame index.
/// Throws fednav::Error when `times` is not empty and its size differs.
[[nodiscard]] std::vector<TimedPose> timed_poses(std::span<const Eigen::Matrix<double, 3, 4>> matrices,
                                                 std::span<const Time> times = {});

}  // namespace fednav::eval
