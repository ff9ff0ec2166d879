#include "pipeline/gnss_frame.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace fednav::pipeline {
namespace {

constexpr double kSemiMajor = 6378137.0;             // m, WGS 84 a
constexpr double kFlattening = 1.0 / 298.257223563;  // WGS 84 f
constexpr double kEccentricity2 = kFlattening * (2.0 - kFlattening);

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

Eigen::Vector3d geodetic_to_ecef(double latitude_deg, double longitude_deg, double altitude_m) {
  const double lat = radians(latitude_deg), lon = radians(longitude_deg);
  const double s = std::sin(lat), c = std::cos(lat);
  const double N = kSemiMajor / std::sqrt(1.0 - kEccentricity2 * s * s);  // prime-vertical radius
  return {(N + altitude_m) * c * std::cos(lon), (N + altitude_m) * c * std::sin(lon),
          (N * (1.0 - kEccentricity2) + altitude_m) * s};
}

LocalTangentPlane::LocalTangentPlane(double latitude_deg, double longitude_deg, double altitude_m)
    : origin_ecef_(geodetic_to_ecef(latitude_deg, longitude_deg, altitude_m)) {
  const double lat = radians(latitude_deg), lon = radians(longitude_deg);
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  R_enu_ecef_ << -so, co, 0.0,  //
      -sl * co, -sl * so, cl,   //
      cl * co, cl * so, sl;
}

Eigen::Vector3d LocalTangentPlane::enu(double latitude_deg, double longitude_deg, double altitude_m) const {
  return R_enu_ecef_ * (geodetic_to_ecef(latitude_deg, longitude_deg, altitude_m) - origin_ecef_);
}

std::optional<fusion::GnssPositionFix> GnssFrame::convert(const io::GnssFix& fix,
                                                          const Eigen::Vector3d& p_antenna_ins) {
  if (!plane_) {
    plane_.emplace(fix.latitude_deg, fix.longitude_deg, fix.altitude_m);
    ins_origin_ = p_antenna_ins;
  }
  const Eigen::Vector3d enu = plane_->enu(fix.latitude_deg, fix.longitude_deg, fix.altitude_m);
  if (yaw_) return to_nav(fix, enu);
  const Eigen::Vector2d d_gnss = enu.head<2>();
  const Eigen::Vector2d d_ins = (p_antenna_ins - ins_origin_).head<2>();
  held_.emplace_back(d_gnss, d_ins);
  if (d_gnss.norm() < alignment_distance_ || d_ins.norm() < alignment_distance_) return std::nullopt;
  // the rotation minimising Σ |d_ins − R(α) d_gnss|²: tan α = Σ d_gnss × d_ins / Σ d_gnss · d_ins
  double cross = 0.0, dot = 0.0;
  for (const auto& [g, i] : held_) {
    cross += g.x() * i.y() - g.y() * i.x();
    dot += g.dot(i);
  }
  yaw_ = std::atan2(cross, dot);
  held_.clear();
  return to_nav(fix, enu);
}

fusion::GnssPositionFix GnssFrame::to_nav(const io::GnssFix& fix, const Eigen::Vector3d& enu) const {
  const Eigen::Matrix3d R = yaw_rotation(*yaw_);
  fusion::GnssPositionFix out;
  out.time = fix.time;
  out.from_origin = R * enu;
  out.p_nav = ins_origin_ + out.from_origin;
  if (fix.covariance_type != io::GnssFix::CovarianceType::unknown) {
    out.covariance = R * fix.position_covariance * R.transpose();
  }
  return out;
}

}  // namespace fednav::pipeline
