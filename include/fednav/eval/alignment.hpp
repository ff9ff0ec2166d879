#pragma once
/// @file
/// Aligning an estimate to the reference before computing errors: none, SE(3) or Sim(3), by
/// Umeyama's least-squares method on the matched positions (Umeyama, "Least-squares estimation of
/// transformation parameters between two point patterns", IEEE PAMI 1991), as evo's
/// `geometry.umeyama_alignment` and `PosePath3D.align`.

#include <fednav/eval/association.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <span>
#include <string>

namespace fednav::eval {

/// Which transformation relates the estimate's world frame to the reference's.
enum class Alignment {
  none,  ///< compare as given (the robot starts at a known pose)
  se3,   ///< rotation + translation (metric estimates)
  sim3,  ///< rotation + translation + scale (monocular estimates)
};

/// "none", "se3", "sim3".
[[nodiscard]] std::string to_string(Alignment alignment);
/// Parses "none" | "se3" | "sim3"; throws fednav::Error otherwise.
[[nodiscard]] Alignment parse_alignment(const std::string& text);

/// The similarity p_ref = scale · R_ref_est · p_est + t_ref_est.
struct AlignmentResult {
  Eigen::Isometry3d T_ref_est = Eigen::Isometry3d::Identity();  ///< rotation R_ref_est and translation t_ref_est
  double scale = 1.0;                                           ///< 1 unless Sim(3)
  std::size_t count = 0;  ///< number of position pairs used (0 for Alignment::none)
};

/// Umeyama's closed form for positions `est` → `ref` (eq. 40-42), with scale when `with_scale`.
/// Throws fednav::Error for fewer than 3 pairs, different sizes, or a degenerate point set (all
/// positions collinear or coincident: the cross-covariance has rank < 2).
[[nodiscard]] AlignmentResult umeyama(std::span<const Eigen::Vector3d> est, std::span<const Eigen::Vector3d> ref,
                                      bool with_scale);

/// Computes the alignment of `pairs.est` to `pairs.ref` from all pairs and applies it to every
/// estimated pose, in place: translations are scaled first, then T_ref_est is applied on the left
/// (evo: `scale(s)`, then `transform(se3(r, t))`). Alignment::none leaves the poses unchanged.
AlignmentResult align(PosePairs& pairs, Alignment alignment);

}  // namespace fednav::eval
