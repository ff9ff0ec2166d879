#pragma once
/// @file
/// Iterative closest point, point-to-point and point-to-plane, with k-d tree correspondences
/// (the paper's Fig. 2: "ICP ... with a k-d tree for nearest neighbours").
///
/// Each iteration: transform the source by the current estimate, find each point's nearest target
/// point, drop pairs farther than the current correspondence distance, take one Gauss–Newton step
/// on the (robustly weighted) residuals, T ← exp(δ) T.
///
/// Stopping rules, in this order: (1) fewer than `min_correspondences` pairs → Failure::no_overlap;
/// (2) once the correspondence distance has settled (reached its final value or stopped shrinking):
/// ‖δρ‖ < translation_epsilon and ‖δφ‖ < rotation_epsilon, or the step within the noise
/// (δᵀHδ < noise_floor_step · σ²) → converged; (3) `max_iterations` steps → Failure::not_converged.
/// Large sources start on every coarse_stride-th point and finish on all of them (coarse_stride).
/// A converged result is then checked for overlap (min_fitness) and degeneracy.

#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/point_cloud.hpp>
#include <fednav/registration/degeneracy.hpp>
#include <fednav/registration/registration_result.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace fednav::registration {

/// The error ICP minimises.
enum class IcpMethod {
  point_to_point,  ///< Σ ‖T p − q‖² (Besl & McKay 1992)
  point_to_plane,  ///< Σ (nᵀ(T p − q))², n the target normal at q (Chen & Medioni 1992)
};

/// Robust weighting of residuals (iteratively reweighted least squares).
enum class RobustKernel {
  none,           ///< plain least squares
  huber,          ///< w = 1 for |e| ≤ k, k / |e| above
  geman_mcclure,  ///< w = (k² / (k² + e²))²
};

/// ICP settings. Defaults suit 0.1 m-voxel LiDAR clouds from a guess within about 0.5 m.
struct IcpConfig {
  IcpMethod method = IcpMethod::point_to_plane;
  /// Gauss–Newton iteration cap. ≥ 1.
  int max_iterations = 50;
  /// Pairs farther apart than this are ignored at the first iteration (m). > 0.
  double max_correspondence_distance = 1.0;
  /// The distance adapts to the residual, d ← clamp(distance_rmse_factor · rmse, final, d), after
  /// each iteration, down to this (m): wide while far off, tight near the solution. 0 → the
  /// distance stays at max_correspondence_distance. Lower → rejects more outliers.
  double final_correspondence_distance = 0.0;
  /// Multiple of the current pairs' RMS distance used as the next distance. > 0; higher → slower
  /// shrinking.
  double distance_rmse_factor = 3.0;
  /// After each iteration the distance moves to the self-consistent d = distance_rmse_factor ·
  /// rmse(pairs closer than d) among the current pairs, but to no less than this fraction of the
  /// current distance (so a far start still keeps wide pairs for a few iterations). Once ICP has
  /// converged with d above final_correspondence_distance, d goes on down to it (by this fraction
  /// per iteration) and ICP converges again there: the source points outside a real pair's
  /// overlap hold the RMS near d/√3, so the RMS rule alone can stop anywhere up to the start
  /// distance, at a fit that depends on the path. Range (0, 1]; 1 → the distance stays
  /// at max_correspondence_distance; lower → faster settling.
  double max_distance_shrink = 0.5;
  /// Converged when the last update moved less than this (m) ...
  double translation_epsilon = 1e-4;
  /// ... and rotated less than this (rad).
  double rotation_epsilon = 1e-4;
  /// Also converged when the step is within the noise: δᵀ H δ < noise_floor_step · σ², σ² the
  /// variance of one residual (Σ w r² over the residual count − 6), H the normal equations. δᵀHδ is
  /// twice the cost decrease the step predicts, and δᵀHδ/σ² the step's squared Mahalanobis length
  /// under the estimate's covariance σ² H⁻¹: at 1 the step is about one standard deviation long, so
  /// more iterations would move the estimate by less than its own uncertainty. Matters for real scan
  /// pairs (rmse ~0.1 m: σ large, steps shrinking slowly); clean data still stops on the epsilons.
  /// ≥ 0; 0 → epsilons only; higher → earlier stop.
  double noise_floor_step = 1.0;
  RobustKernel kernel = RobustKernel::none;
  /// Kernel width k (m), on the residual (point-to-plane: the signed distance to the plane). The
  /// width used is max(kernel_scale, d / 3), d the current correspondence distance: annealed from
  /// wide to this value as the distance shrinks, so that a far start is not frozen by the kernel.
  double kernel_scale = 0.1;
  /// Fewer pairs than this within the correspondence distance → Failure::no_overlap. ≥ 6.
  std::size_t min_correspondences = 20;
  /// A converged result with fewer than this fraction of source points paired is reported as
  /// Failure::no_overlap. Range [0, 1].
  double min_fitness = 0.05;
  /// A converged result with fewer than this fraction of source points within the final
  /// correspondence distance of the target is reported as Failure::no_overlap ("a wrong basin or
  /// too little overlap"): ICP stuck a few metres off on a road keeps most pairs within the wide
  /// start distance but few within the final one (MulRan keyframes 0.1 m voxels, final 0.3 m:
  /// right 0.63–0.81, wrong 0.36–0.46). Range [0, 1]; 0 → off.
  double min_close_fitness = 0.5;
  /// Report degenerate geometry as a failure (the degeneracy measure is filled in either way).
  bool fail_on_degenerate = true;
  DegeneracyThresholds degeneracy;
  /// After a step that moved every source point by less than `local_search_motion` (m), search
  /// the next correspondences locally: descent on the target's k-NN graph from each point's last
  /// partner (IcpTarget::nearest_near), a few distance evaluations instead of a tree search. A
  /// result that converged on local searches is confirmed by one more iteration with exact (tree)
  /// nearest neighbours, which must also meet the epsilons; the reported fitness, rmse and
  /// information come from exact pairs; after two failed confirmations the search stays exact.
  /// After a step within ten noise levels (δᵀHδ < 10 · noise_floor_step · σ²) the next iteration
  /// is likely the last and searches exactly, which spares the separate confirmation.
  /// Point-to-plane only (point-to-point slides slowly along planes, its local and exact partners
  /// keep disagreeing); no effect on targets without a graph (IcpTarget built from given normals).
  bool local_search = true;
  /// Largest point motion of the last step for a local search (m). > 0; lower → more exact searches.
  double local_search_motion = 0.1;
  /// Coarse-to-fine: iterate on every coarse_stride-th source point until that subset converges
  /// (same rules), then go on with every point until the full cloud converges, so the result is the
  /// full-cloud estimate; the early, large steps cost a fraction of a full iteration. 1 → off.
  /// Used only when the subset has at least coarse_min_points points. ≥ 1.
  int coarse_stride = 4;
  std::size_t coarse_min_points = 1000;
  /// Threads for the correspondence search and the normal equations. ≥ 1.
  int num_threads = 1;
};

/// A target prepared once for many ICP calls: its k-d tree and, for point-to-plane and the
/// degeneracy measure, its normals. The tree's nearest-neighbour query is bounded by the
/// correspondence distance (branches farther away are never visited), which is what makes ICP fast.
class IcpTarget {
 public:
  /// Points with given unit normals (one per point, zero vector = unknown), or none.
  /// Throws fednav::Error when the normal count differs from the point count.
  explicit IcpTarget(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals = {});
  /// The cloud's points, with normals from the PCA of each point's `normal_neighbors` nearest
  /// neighbours (cloud::fit_plane), facing the cloud's origin; 0 → no normals.
  IcpTarget(const cloud::PointCloud& cloud, int normal_neighbors);
  ~IcpTarget();
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;
  IcpTarget(const IcpTarget&) = delete;
  IcpTarget& operator=(const IcpTarget&) = delete;

  [[nodiscard]] const std::vector<Eigen::Vector3d>& points() const;
  [[nodiscard]] const std::vector<Eigen::Vector3d>& normals() const;
  [[nodiscard]] bool has_normals() const { return !normals().empty(); }
  [[nodiscard]] std::size_t size() const { return points().size(); }
  /// Wall-clock time spent building the k-d tree (s).
  [[nodiscard]] double tree_seconds() const;
  /// Wall-clock time spent estimating the normals (s); 0 when they were given or not computed.
  [[nodiscard]] double normals_seconds() const;
  /// The nearest target point within `max_distance` (m) of `query`, if any.
  [[nodiscard]] std::optional<cloud::Neighbor> nearest_within(const Eigen::Vector3d& query, double max_distance) const;
  /// True when the normals were estimated here: their neighbourhoods are kept as a k-NN graph.
  [[nodiscard]] bool has_neighbor_graph() const;
  /// A local nearest neighbour within `max_distance` of `query`: greedy descent on the k-NN graph
  /// from target point `hint` (last iteration's partner), a few distance evaluations instead of a
  /// tree search. Exact when the true nearest point is reachable downhill from `hint` (small
  /// motions); without a graph, nearest_within. Throws fednav::Error when `hint` is out of range.
  [[nodiscard]] std::optional<cloud::Neighbor> nearest_near(const Eigen::Vector3d& query, std::size_t hint,
                                                            double max_distance) const;
  /// The exact nearest target point within `max_distance` of `query`, starting from target point
  /// `hint`: the graph descent of nearest_near, accepted without a tree search when the descent's
  /// point q has every point within 2‖query − q‖ of it in its graph row (then no point can be
  /// closer), else a tree search bounded by ‖query − q‖. Without a graph, nearest_within.
  [[nodiscard]] std::optional<cloud::Neighbor> nearest_from(const Eigen::Vector3d& query, std::size_t hint,
                                                            double max_distance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Registers `source` to `target` from `initial_guess` (T_target_source). Point-to-plane needs
/// target normals (else throws fednav::Error). The result's `iterations` counts Gauss–Newton steps,
/// `num_inliers`, `fitness`, `rmse`, `information` and `degeneracy` come from the last iteration's
/// pairs. Empty or too small clouds → Failure::too_few_points. Throws fednav::Error when the
/// configuration is out of range.
[[nodiscard]] RegistrationResult icp(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target,
                                     const SE3& initial_guess, const IcpConfig& config = {});

}  // namespace fednav::registration
