#include <fednav/ins/nav_frame.hpp>

#include <cmath>

namespace fednav::ins {

double gravity_magnitude(const NavFrameConfig& frame) {
  if (frame.gravity_model == GravityModel::kConstant) return frame.gravity_constant;
  // WGS-84 normal gravity on the ellipsoid (Somigliana), then the free-air reduction with height.
  constexpr double kGammaEquator = 9.7803253359;  // m/s²
  constexpr double kSomiglianaK = 0.00193185265241;
  constexpr double kEccentricity2 = 0.00669437999013;
  constexpr double kFreeAir = 3.086e-6;  // m/s² per m
  const double s2 = std::sin(frame.latitude_rad) * std::sin(frame.latitude_rad);
  const double gamma = kGammaEquator * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kEccentricity2 * s2);
  return gamma - kFreeAir * frame.height_m;
}

Eigen::Vector3d gravity_nav(const NavFrameConfig& frame) { return {0.0, 0.0, -gravity_magnitude(frame)}; }

Eigen::Vector3d earth_rate_nav(const NavFrameConfig& frame) {
  if (!frame.earth_rotation) return Eigen::Vector3d::Zero();
  return kEarthRate * Eigen::Vector3d(0.0, std::cos(frame.latitude_rad), std::sin(frame.latitude_rad));
}

}  // namespace fednav::ins
