#include <fednav/sim/camera_model.hpp>

namespace fednav::sim {

Eigen::Vector2d PinholeRadtan::distort(const Eigen::Vector2d& xy) const {
  const auto& [k1, k2, p1, p2] = info_.distortion;
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Vector2d PinholeRadtan::undistort(const Eigen::Vector2d& xy_distorted) const {
  Eigen::Vector2d xy = xy_distorted;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d error = distort(xy) - xy_distorted;
    xy -= error;
    if (error.norm() < 1e-14) break;
  }
  return xy;
}

std::optional<Eigen::Vector2d> PinholeRadtan::project(const Eigen::Vector3d& p) const {
  if (p.z() <= 1e-9) return std::nullopt;
  const Eigen::Vector2d d = distort(p.head<2>() / p.z());
  const Eigen::Vector2d uv(info_.fx * d.x() + info_.cx, info_.fy * d.y() + info_.cy);
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > info_.width - 0.5 || uv.y() > info_.height - 0.5) return std::nullopt;
  return uv;
}

Eigen::Vector3d PinholeRadtan::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d((pixel.x() - info_.cx) / info_.fx, (pixel.y() - info_.cy) / info_.fy);
  const Eigen::Vector2d xy = undistort(d);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

}  // namespace fednav::sim
