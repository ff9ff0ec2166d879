#pragma once
/// @file
/// One scan registered against the local map: Gauss–Newton ICP with a fixed correspondence
/// distance τ (the adaptive threshold) and a Geman–McClure kernel of width κ = kernel_factor · τ.
/// A pair whose map voxel is planar contributes the point-to-plane residual nᵀ(p − q); other pairs
/// the point-to-point residual p − q (or nothing, when `point_to_point_fallback` is off).
///
/// The pose is perturbed in world axes about the body's own position,
/// R ← exp(δφ) R, t ← t + δp, so that ∂p_world/∂[δp; δφ] = [I, −[(p_world − t)×]]: the normal
/// equations H = Σ w JᵀJ are then directly the information of [position; rotation] in world axes.

#include <fednav/core/se3.hpp>
#include <fednav/lidar/voxel_map.hpp>
#include <fednav/registration/degeneracy.hpp>
#include <fednav/registration/registration_result.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace fednav::lidar {

/// ICP settings.
struct ScanToMapConfig {
  /// Gauss–Newton iteration cap. ≥ 1.
  int max_iterations = 50;
  /// Converged when a step moves less than this (m) ...
  double translation_epsilon = 1e-4;
  /// ... and turns less than this (rad).
  double rotation_epsilon = 1e-4;
  /// Also converged when the step is within the noise: δᵀHδ < noise_floor_step · σ² (H the normal
  /// equations, σ² the robust residual variance), i.e. the step is shorter than √noise_floor_step
  /// standard deviations of the estimate (covariance σ² H⁻¹; 0.3: about half of one), so further
  /// steps would move it by less than its own uncertainty. On real scans a few pairs switch back and
  /// forth between iterations and the steps cycle at a few mm without meeting the epsilons (MulRan
  /// keyframes: 48 of 99 registrations ran into the iteration cap without it). ≥ 0; 0 → epsilons
  /// only; higher → earlier stop (1: the office zigzag's mean error 1 mm higher).
  double noise_floor_step = 0.3;
  /// Kernel width κ as a fraction of the correspondence distance τ. > 0; lower → more robust.
  double kernel_factor = 1.0 / 3.0;
  /// Pairs without a map plane use point-to-point residuals; false → they are dropped. Off by
  /// default: against the sparse map of a 16-line LiDAR the nearest point is biased towards the
  /// rings already seen (a synthetic room: 1–2 cm error with them, 0.2–1 mm without), and their
  /// translation information would hide a corridor's degeneracy.
  bool point_to_point_fallback = false;
  /// Fewer pairs than this → failure (no overlap with the map). ≥ 6.
  std::size_t min_correspondences = 50;
  /// When the translation block of H / Σw has an eigenvalue below the degeneracy threshold, the
  /// steps along that direction are suppressed, so the initial guess (prediction) is kept there
  /// (solution remapping, Zhang, Kaess, Singh 2016).
  bool hold_degenerate_directions = true;
  /// Degeneracy thresholds on H / Σw. The translation threshold is higher than the registration
  /// module's default: the PCA normals of a sparse 16-line map err by a few degrees, which gives a
  /// featureless corridor's axis an apparent information (n·x)² of about 0.003.
  registration::DegeneracyThresholds degeneracy{.min_translation_eigenvalue = 0.01, .min_rotation_ratio = 1e-3};
};

/// What one registration gives.
struct ScanToMapResult {
  SE3 T_world_body;                 ///< the estimate (the guess when it failed)
  bool ok = false;                  ///< false: too few pairs
  std::string failure;              ///< why not ok
  bool converged = false;           ///< the step became small before the iteration cap
  int iterations = 0;               ///< Gauss–Newton steps
  std::size_t correspondences = 0;  ///< pairs at the last linearisation
  std::size_t planar = 0;           ///< of which point-to-plane
  double fitness = 0.0;             ///< correspondences / source points
  /// H = Σ w JᵀJ at the last linearisation, ξ = [δp; δφ] world axes about the body position.
  Matrix6d information = Matrix6d::Zero();
  /// Σ w over residual rows (a point-to-point pair has three rows).
  double weight_sum = 0.0;
  /// Robust residual variance σ² = Σ w r² / (Σ w − 6) (m²).
  double residual_variance = 0.0;
  /// Degeneracy measure of H / Σw over the pairs with voxel planes (all pairs when fewer than
  /// min_correspondences have one, or when they are fewer than half of the planar pairs, as in a
  /// young map whose floor voxels hold single rings): translation eigenvalues in [0, 1].
  /// Neighbour-fitted normals that straddle an edge tilt and would lend a corridor's axis
  /// information it lacks.
  registration::Degeneracy degeneracy;
  /// Non-empty when degenerate under the thresholds: the reason.
  std::string degeneracy_reason;
  /// Translation directions (world, unit) along which the guess was held.
  std::vector<Eigen::Vector3d> held_directions;
};

/// Registers `points_body` (body frame, de-skewed) to `map` from `T_world_body_guess`, pairs
/// within `max_correspondence_distance` (m). Throws fednav::Error when the configuration or the
/// distance is out of range.
[[nodiscard]] ScanToMapResult register_scan(const std::vector<Eigen::Vector3d>& points_body, const VoxelMap& map,
                                            const SE3& T_world_body_guess, double max_correspondence_distance,
                                            const ScanToMapConfig& config = {});

}  // namespace fednav::lidar
