#include <fednav/cloud/polar.hpp>

#include <cmath>

namespace fednav::cloud {

Eigen::Vector3d polar_to_cartesian(const PolarPoint& q) {
  const double horizontal = q.range * std::cos(q.elevation);
  return {horizontal * std::sin(q.azimuth), horizontal * std::cos(q.azimuth), q.range * std::sin(q.elevation)};
}

PolarPoint cartesian_to_polar(const Eigen::Vector3d& p) {
  const double horizontal = std::hypot(p.x(), p.y());
  PolarPoint q;
  q.range = p.norm();
  q.elevation = std::atan2(p.z(), horizontal);
  q.azimuth = horizontal > 0.0 ? std::atan2(p.x(), p.y()) : 0.0;
  return q;
}

}  // namespace fednav::cloud
