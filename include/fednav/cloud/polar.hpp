#pragma once
/// @file
/// LiDAR returns in polar form (range, elevation, azimuth) and back (paper eq. 1, corrected as in
/// docs/paper.md §1: the printed equation repeats sin α for y and uses α in z).

#include <Eigen/Core>

namespace fednav::cloud {

/// One return in the sensor frame.
struct PolarPoint {
  double range = 0.0;      ///< R, m (≥ 0)
  double elevation = 0.0;  ///< ω, rad, vertical beam angle above the x-y plane, in [−π/2, π/2]
  double azimuth = 0.0;    ///< α, rad, horizontal angle measured from the +y axis towards +x, in (−π, π]
};

/// Eq. 1 (corrected): x = R cos ω sin α, y = R cos ω cos α, z = R sin ω.
[[nodiscard]] Eigen::Vector3d polar_to_cartesian(const PolarPoint& q);

/// The inverse of eq. 1. At the origin every angle is 0; on the z axis the azimuth is 0.
[[nodiscard]] PolarPoint cartesian_to_polar(const Eigen::Vector3d& p);

}  // namespace fednav::cloud
