#pragma once
/// @file
/// A uniform B-spline in time over 3-vectors, with exact derivatives. Degree p gives a C^(p−1)
/// curve; the ground truth uses p = 5, so that position, velocity, acceleration (and jerk) are
/// continuous and analytically consistent (the OpenVINS simulator does the same with SE(3) splines).
///
/// Control point j has the basis function B_p((t − t_j)/Δ) with t_j = t_begin + (j − p)Δ, where
/// B_p is the cardinal B-spline on [0, p+1]. The curve is defined on [t_begin, t_begin + (m − p)Δ]
/// for m control points. By the convex-hull property, |velocity| never exceeds the largest
/// |P_j − P_{j−1}|/Δ, and p+1 equal consecutive control points give an exactly still stretch.

#include <Eigen/Core>

#include <vector>

namespace fednav::sim {

/// Uniform B-spline of any degree ≥ 1 over 3-vectors.
class UniformBSpline {
 public:
  /// Throws fednav::Error when there are fewer than degree + 1 control points or dt ≤ 0.
  UniformBSpline(int degree, double dt, double t_begin, std::vector<Eigen::Vector3d> control_points);

  /// The k-th time derivative (k = 0: value) at t, clamped to the domain.
  [[nodiscard]] Eigen::Vector3d evaluate(double t, int derivative = 0) const;

  [[nodiscard]] double t_begin() const { return t_begin_; }
  [[nodiscard]] double t_end() const;
  [[nodiscard]] int degree() const { return degree_; }

 private:
  int degree_;
  double dt_;
  double t_begin_;
  std::vector<Eigen::Vector3d> control_;
};

/// The cardinal B-spline of degree d on [0, d + 1] (integer knots).
[[nodiscard]] double cardinal_bspline(int degree, double x);

}  // namespace fednav::sim
