#pragma once
/// @file
/// Intrinsic Shape Signatures keypoints (Zhong 2009; paper eqs. 2–4): a point is salient when the
/// weighted scatter matrix of its neighbourhood has three well-separated eigenvalues
/// λ1 ≥ λ2 ≥ λ3 (λ2/λ1 < γ21 and λ3/λ2 < γ32), and it is kept when its λ3 is the largest within the
/// non-maximum radius.

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/features/keypoints.hpp>

namespace fednav::features {

/// How neighbour j of point i is weighted in the scatter matrix.
enum class IssWeighting {
  /// Zhong 2009 (the original ISS): w_j = 1 / (number of points within `density_radius` of p_j),
  /// so that densely sampled areas do not dominate; cov = Σ w_j d dᵀ / Σ w_j.
  density,
  /// The paper's eq. 2 as printed: w_ij = 1 / ‖p_i − p_j‖; cov = Σ w d dᵀ / Σ w.
  inverse_distance,
  /// No weights and no normalisation: cov = Σ d dᵀ, exactly what PCL's ISSKeypoint3D computes
  /// (its λ3, compared in the non-maximum suppression, then grows with the neighbour count).
  none,
};

/// ISS parameters. Radii given as 0 are taken as a multiple of the cloud resolution (mean
/// nearest-neighbour distance), the usual way ISS is configured.
struct IssConfig {
  double salient_radius = 0.0;  ///< m, neighbourhood of the scatter matrix; 0 → 6 x resolution
  double non_max_radius = 0.0;  ///< m, non-maximum suppression of λ3; 0 → 4 x resolution
  double density_radius = 0.0;  ///< m, `density` weighting only; 0 → salient radius
  double gamma_21 = 0.975;      ///< λ2/λ1 must be below this; (0, 1], lower → stricter
  double gamma_32 = 0.975;      ///< λ3/λ2 must be below this; (0, 1], lower → stricter
  int min_neighbors = 5;        ///< neighbours (the point itself included) within both radii; ≥ 1
  IssWeighting weighting = IssWeighting::density;
};

/// ISS keypoints of `cloud` (non-finite points are ignored). Descriptors are left empty;
/// `response` holds λ3. Throws fednav::Error on a bad configuration.
[[nodiscard]] Keypoints detect_iss(const cloud::PointCloud& cloud, const IssConfig& config = {});

}  // namespace fednav::features
