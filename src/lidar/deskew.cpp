#include <fednav/lidar/deskew.hpp>

#include <fednav/core/error.hpp>

#include <cmath>
#include <string>

namespace fednav::lidar {

Vector6d body_twist(const SE3& T_world_a, const SE3& T_world_b, double dt) {
  if (!(dt > 0.0)) return Vector6d::Zero();
  return (T_world_a.inverse() * T_world_b).log() / dt;
}

std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points_lidar, const std::vector<double>& times,
                                    const SE3& T_body_lidar, const Vector6d& twist_body, double reference_time) {
  if (points_lidar.size() != times.size()) {
    throw Error("deskew: " + std::to_string(points_lidar.size()) + " points but " + std::to_string(times.size()) +
                " times");
  }
  std::vector<Eigen::Vector3d> out(points_lidar.size());
  const bool moving = !twist_body.isZero(0.0);
  // Points come column by column, many sharing one firing time: exp is evaluated once per time.
  double cached_time = std::nan("");
  Eigen::Matrix3d R = T_body_lidar.rotation().matrix();
  Eigen::Vector3d t = T_body_lidar.translation();
  for (std::size_t i = 0; i < points_lidar.size(); ++i) {
    if (moving && !(times[i] == cached_time)) {
      cached_time = times[i];
      const SE3 T = SE3::exp((cached_time - reference_time) * twist_body) * T_body_lidar;
      R = T.rotation().matrix();
      t = T.translation();
    }
    out[i] = R * points_lidar[i] + t;
  }
  return out;
}

}  // namespace fednav::lidar
