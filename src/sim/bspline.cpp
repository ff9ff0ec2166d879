#include <fednav/core/error.hpp>
#include <fednav/sim/bspline.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::sim {

double cardinal_bspline(int degree, double x) {
  if (x < 0.0 || x >= degree + 1.0) return 0.0;
  if (degree == 0) return 1.0;
  // Cox–de Boor on integer knots.
  return (x * cardinal_bspline(degree - 1, x) + (degree + 1.0 - x) * cardinal_bspline(degree - 1, x - 1.0)) / degree;
}

UniformBSpline::UniformBSpline(int degree, double dt, double t_begin, std::vector<Eigen::Vector3d> control_points)
    : degree_(degree), dt_(dt), t_begin_(t_begin), control_(std::move(control_points)) {
  if (degree < 1 || !(dt > 0.0)) throw Error("B-spline: degree must be ≥ 1 and the knot spacing positive");
  if (control_.size() < static_cast<std::size_t>(degree) + 1) {
    throw Error("B-spline: needs at least degree + 1 control points");
  }
}

double UniformBSpline::t_end() const { return t_begin_ + static_cast<double>(control_.size() - degree_) * dt_; }

Eigen::Vector3d UniformBSpline::evaluate(double t, int derivative) const {
  const int p = degree_;
  if (derivative > p) return Eigen::Vector3d::Zero();
  const int m = static_cast<int>(control_.size());
  t = std::clamp(t, t_begin_, t_end());
  const double u = (t - t_begin_) / dt_;
  const int i = std::clamp(static_cast<int>(std::floor(u)), 0, m - p - 1);  // segment: points i..i+p
  // k-th backward differences of the p+1 control points of this segment, divided by Δ^k.
  std::vector<Eigen::Vector3d> d(control_.begin() + i, control_.begin() + i + p + 1);
  for (int k = 0; k < derivative; ++k) {
    for (int j = p; j > k; --j)
      d[static_cast<std::size_t>(j)] = (d[static_cast<std::size_t>(j)] - d[static_cast<std::size_t>(j - 1)]) / dt_;
  }
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  const int q = p - derivative;  // degree of the derivative's basis
  for (int j = derivative; j <= p; ++j) {
    // Control point i + j has knot t_{i+j} = t_begin + (i + j − p)Δ.
    const double x = u - (i + j - p);
    value += cardinal_bspline(q, x) * d[static_cast<std::size_t>(j)];
  }
  return value;
}

}  // namespace fednav::sim
