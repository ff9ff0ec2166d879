#pragma once
/// @file
/// What every registration call returns: the transform, whether it can be trusted, how good the fit
/// is, the final normal-equation matrix and its degeneracy measure, and the time of each stage.

#include <fednav/core/se3.hpp>

#include <cstddef>
#include <string>

namespace fednav::registration {

/// Why a registration failed. `none` means success.
enum class Failure {
  none,               ///< success
  too_few_points,     ///< a cloud has fewer points than the method needs
  too_few_keypoints,  ///< the detector found too few keypoints in one of the clouds
  too_few_matches,    ///< descriptor matching left too few correspondences for RANSAC
  no_consensus,       ///< RANSAC found no hypothesis with enough inliers
  no_overlap,         ///< too few source points have a target point within the correspondence distance
  degenerate,         ///< the geometry does not constrain all six degrees of freedom
  not_converged,      ///< the iteration cap was reached before the update became small
};

/// The name of a failure, e.g. "no_overlap".
[[nodiscard]] const char* to_string(Failure failure);

/// Conditioning of the ICP normal equations H δ = −b at the final estimate (point-to-plane
/// Jacobians when target normals exist, otherwise point-to-point). H is divided by the number of
/// correspondences, so the values do not grow with the cloud size. Order of ξ: [ρ (m); φ (rad)].
struct Degeneracy {
  /// Eigenvalues of H / N, ascending.
  Vector6d eigenvalues = Vector6d::Zero();
  /// Eigenvalues of the translation block H_ρρ / N, ascending (point-to-plane: in [0, 1], sum 1).
  Eigen::Vector3d translation_eigenvalues = Eigen::Vector3d::Zero();
  /// Eigenvalues of the rotation block H_φφ / N, ascending (m²).
  Eigen::Vector3d rotation_eigenvalues = Eigen::Vector3d::Zero();
  /// λmax / λmin of the translation block (∞ when λmin = 0); higher → worse constrained.
  double translation_condition = 0.0;
  /// λmax / λmin of the rotation block (∞ when λmin = 0).
  double rotation_condition = 0.0;
  /// Eigenvector of the translation block with the smallest eigenvalue: the least constrained
  /// direction (a corridor's axis).
  Eigen::Vector3d weakest_translation = Eigen::Vector3d::Zero();
  /// Eigenvector of the rotation block with the smallest eigenvalue.
  Eigen::Vector3d weakest_rotation = Eigen::Vector3d::Zero();
};

/// Wall-clock time of each stage (s). Stages a method does not run stay 0.
struct StageTimings {
  double downsample = 0.0;    ///< voxel filter of both clouds
  double features = 0.0;      ///< keypoints + descriptors of both clouds
  double matching = 0.0;      ///< descriptor matching
  double ransac = 0.0;        ///< RANSAC on the matches
  double keypoint_icp = 0.0;  ///< ICP on the keypoint clouds
  double prepare = 0.0;       ///< k-d tree and normals of the full target
  double fine_icp = 0.0;      ///< ICP on the full (downsampled) clouds
  double total = 0.0;         ///< the whole call
  // Finer counters (parts of the stages above).
  double kdtree = 0.0;           ///< part of `prepare`: building the target's k-d tree
  double normals = 0.0;          ///< part of `prepare`: the target's PCA normals
  double correspondences = 0.0;  ///< part of the last ICP: nearest-neighbour searches, all iterations
  double solve = 0.0;            ///< part of the last ICP: normal equations and their solution, all iterations
};

/// The result of registering a source cloud to a target cloud.
struct RegistrationResult {
  /// Takes source points into the target frame: p_target = T_target_source p_source. On failure,
  /// the best estimate so far (the initial guess when nothing better was found): do not use it.
  SE3 T_target_source;
  /// True when the result can be used: the method converged and no check failed.
  bool converged = false;
  /// The reason when `converged` is false.
  Failure failure = Failure::none;
  /// Human-readable reason (empty on success), e.g. "no_overlap: 12 of 15000 source points ...".
  std::string failure_reason;
  /// Iterations of the last ICP stage (Gauss–Newton steps); RANSAC iterations for RANSAC alone.
  int iterations = 0;
  /// Correspondences within the final distance threshold (ICP) or RANSAC inliers.
  std::size_t num_inliers = 0;
  /// num_inliers / number of source points, in [0, 1]; higher → more overlap.
  double fitness = 0.0;
  /// Root mean square point-to-point distance of the inlier correspondences (m).
  double rmse = 0.0;
  /// ICP: the variance of one residual of the method, Σ w r² / (residual rows − 6) (m²; a
  /// point-to-point pair has three rows); with `information`, the covariance σ² H⁻¹. 0 otherwise.
  double residual_variance = 0.0;
  /// The final normal-equation matrix H = Σ w Jᵀ J (not normalised), ξ = [ρ; φ] as a left
  /// perturbation in the target frame. The information of the estimate when residuals have unit
  /// variance: scale by 1/σ² for a covariance.
  Matrix6d information = Matrix6d::Zero();
  /// Conditioning of H: the odometry can down-weight or drop weak directions.
  Degeneracy degeneracy;
  /// Time of each stage.
  StageTimings timings;
};

}  // namespace fednav::registration
