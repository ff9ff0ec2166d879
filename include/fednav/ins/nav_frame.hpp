#pragma once
/// @file
/// The navigation frame of the INS: a local level frame, East-North-Up (z up), fixed to the floor
/// of the building. Indoors the robot moves a few hundred metres at most, so the frame is treated as
/// flat and non-rotating with respect to the Earth's surface: no transport rate, no curvature, and
/// a gravity vector that is constant in the frame (g_nav = [0, 0, −g]); its gradient with height
/// (3·10⁻⁶ g per metre) is neglected, which keeps the error model the exact linearisation of the
/// mechanisation. The Earth's rotation can be switched on (it is 7.29·10⁻⁵ rad/s, near the gyro
/// bias of a MEMS IMU, and matters only for tactical-grade sensors).

#include <Eigen/Core>

namespace fednav::ins {

/// How the magnitude of gravity is chosen.
enum class GravityModel {
  kConstant,  ///< `gravity_constant` as given
  kNormal,    ///< WGS-84 normal gravity (Somigliana) at `latitude_rad`, minus the free-air term at `height_m`
};

/// The navigation frame's physical constants.
struct NavFrameConfig {
  GravityModel gravity_model = GravityModel::kConstant;  ///< which gravity magnitude to use
  double gravity_constant = 9.80665;  ///< m/s², used with GravityModel::kConstant (standard gravity)
  double latitude_rad = 0.0;          ///< geodetic latitude of the site, rad (normal gravity, Earth rate)
  double height_m = 0.0;              ///< ellipsoidal height of the site, m (normal gravity)
  bool earth_rotation = false;        ///< include the Earth rate ω_ie (attitude and Coriolis terms)
};

/// Magnitude of gravity, m/s² (positive).
[[nodiscard]] double gravity_magnitude(const NavFrameConfig& frame);
/// Gravity vector in ENU, [0, 0, −g].
[[nodiscard]] Eigen::Vector3d gravity_nav(const NavFrameConfig& frame);
/// Earth rate in ENU, Ω·[0, cos L, sin L] (zero when `earth_rotation` is off), rad/s.
[[nodiscard]] Eigen::Vector3d earth_rate_nav(const NavFrameConfig& frame);

/// WGS-84 Earth rotation rate, rad/s.
inline constexpr double kEarthRate = 7.292115e-5;

}  // namespace fednav::ins
