#include <fednav/core/error.hpp>
#include <fednav/sim/lidar_model.hpp>

#include <cmath>
#include <numbers>

namespace fednav::sim {

LidarSimulator::LidarSimulator(const World& world, const RayCaster& caster, const io::LidarInfo& info,
                               const LidarModelConfig& config, std::uint64_t seed)
    : world_(world), caster_(caster), info_(info), config_(config), rng_(seed, 404) {
  if (info.beams < 1 || !(info.azimuth_step_deg > 0.0))
    throw Error("LiDAR: needs at least one beam and a positive azimuth step");
  columns_ = static_cast<int>(std::lround(360.0 / info.azimuth_step_deg));
  constexpr double deg = std::numbers::pi / 180.0;
  for (int i = 0; i < info.beams; ++i) {
    const double f = info.beams == 1 ? 0.5 : static_cast<double>(i) / (info.beams - 1);
    beam_dirs_.push_back((info.elevation_min_deg + f * (info.elevation_max_deg - info.elevation_min_deg)) * deg);
  }
}

LidarScan LidarSimulator::scan(Time t0, const std::function<SE3(Time)>& T_world_sensor) {
  LidarScan scan;
  scan.time = t0;
  scan.points.reserve(rays_per_scan());
  const double period = 1.0 / info_.rate_hz;
  const double cos_max = std::cos(config_.max_incidence_deg * std::numbers::pi / 180.0);
  const SE3 start_pose = T_world_sensor(t0);
  for (int k = 0; k < columns_; ++k) {
    const double dt = config_.motion_distortion ? period * k / columns_ : 0.0;
    const SE3 pose = config_.motion_distortion ? T_world_sensor(t0 + dt) : start_pose;
    const double alpha = 2.0 * std::numbers::pi * k / columns_;  // eq. 1: from +y towards +x
    for (std::size_t ring = 0; ring < beam_dirs_.size(); ++ring) {
      const double omega = beam_dirs_[ring];
      const Eigen::Vector3d d_sensor(std::cos(omega) * std::sin(alpha), std::cos(omega) * std::cos(alpha),
                                     std::sin(omega));
      const Eigen::Vector3d d_world = pose.rotation() * d_sensor;
      const auto hit = caster_.intersect(pose.translation(), d_world, info_.max_range);
      if (!hit || hit->distance < info_.min_range) continue;
      const double cosine = std::abs(hit->normal.dot(d_world));
      if (cosine < cos_max) continue;
      double range = hit->distance;
      if (config_.noise) {
        const double noise = info_.range_noise_sigma * rng_.normal();
        if (rng_.uniform() < config_.dropout) continue;
        range += noise;
      }
      const double reflectivity = world_.materials[static_cast<std::size_t>(hit->material)].reflectivity;
      const Eigen::Vector3f p = (range * d_sensor).cast<float>();
      scan.points.push_back({p.x(), p.y(), p.z(), static_cast<float>(std::clamp(reflectivity * cosine, 0.0, 1.0)),
                             static_cast<std::uint16_t>(ring), static_cast<float>(dt)});
    }
  }
  return scan;
}

}  // namespace fednav::sim
