#pragma once
/// @file
/// GNSS fixes into the navigation frame (navigator.hpp, "GNSS frame"): WGS 84 latitude, longitude
/// and altitude to a local east-north-up frame at the first fix, then turned by the yaw α₀ that
/// ties that frame to the INS's once both have moved far enough. Internal to the pipeline module.

#include <fednav/fusion/fixes.hpp>
#include <fednav/io/odometry_gnss.hpp>

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

namespace fednav::pipeline {

/// WGS 84 geodetic coordinates (degrees, m above the ellipsoid) to Earth-centred Earth-fixed (m).
[[nodiscard]] Eigen::Vector3d geodetic_to_ecef(double latitude_deg, double longitude_deg, double altitude_m);

/// The east-north-up tangent frame at an origin.
class LocalTangentPlane {
 public:
  LocalTangentPlane(double latitude_deg, double longitude_deg, double altitude_m);
  /// The ENU position (m) of a geodetic point.
  [[nodiscard]] Eigen::Vector3d enu(double latitude_deg, double longitude_deg, double altitude_m) const;

 private:
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d R_enu_ecef_;
};

/// The tie between the receiver's ENU frame (at its first fix) and the navigation frame.
class GnssFrame {
 public:
  /// `alignment_distance`: m both the fixes and the INS must have moved (horizontally) from the
  /// first fix before the yaw is fitted (> 0).
  explicit GnssFrame(double alignment_distance) : alignment_distance_(alignment_distance) {}

  /// Takes a fix and the INS's antenna position (nav) at its time. Until the frame is tied,
  /// nothing (the fix is held for the fit); then the fix in the navigation frame.
  [[nodiscard]] std::optional<fusion::GnssPositionFix> convert(const io::GnssFix& fix,
                                                               const Eigen::Vector3d& p_antenna_ins);
  /// α₀, rad (ENU → nav), once tied.
  [[nodiscard]] std::optional<double> yaw() const { return yaw_; }

 private:
  [[nodiscard]] fusion::GnssPositionFix to_nav(const io::GnssFix& fix, const Eigen::Vector3d& enu) const;

  double alignment_distance_;
  std::optional<LocalTangentPlane> plane_;
  Eigen::Vector3d ins_origin_ = Eigen::Vector3d::Zero();           // the INS's antenna at the first fix, nav
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> held_;  // (ENU, INS) displacements from the first fix
  std::optional<double> yaw_;
};

}  // namespace fednav::pipeline
