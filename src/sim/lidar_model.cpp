#include <fednav/core/error.hpp>
#include <fednav/sim/lidar_model.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fednav::sim {

// What the beam axis (or a footprint) returns: range, incidence cosine, reflectivity, the
// received power ρ cos θ / R², and the world point and surface normal it hit.
struct LidarSimulator::Return {
  bool valid = false;
  double distance = 0.0, cosine = 0.0, reflectivity = 0.0, power = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
};

// One firing column: the sensor pose and the people at its time.
struct LidarSimulator::Column {
  Eigen::Vector3d origin;
  Eigen::Matrix3d R;
  std::vector<Eigen::Vector2d> people;
  double dt = 0.0;
};

LidarModelConfig LidarModelConfig::ideal() {
  LidarModelConfig c;
  c.range_noise.enabled = false;
  c.divergence.enabled = false;
  c.detection.enabled = false;
  c.glass_transmission = false;
  return c;
}

LidarSimulator::LidarSimulator(const World& world, const RayCaster& caster, const io::LidarInfo& info,
                               const LidarModelConfig& config, std::uint64_t seed, const People* people)
    : world_(world), caster_(caster), people_(people), info_(info), config_(config), rng_(seed, 404) {
  if (info.beams < 1 || !(info.azimuth_step_deg > 0.0))
    throw Error("LiDAR: needs at least one beam and a positive azimuth step");
  if (config.glass_return < 0.0 || config.glass_return > 1.0) throw Error("LiDAR: glass_return must be in [0, 1]");
  if (config.detection.enabled && !(config.detection.reference_range > 0.0 &&
                                    config.detection.reference_reflectivity > 0.0 && config.detection.spread > 0.0))
    throw Error("LiDAR: detection needs a positive reference range, reflectivity and spread");
  const LidarDetection& d = config.detection;
  sure_power_ = std::exp(6.0 * d.spread) * d.reference_reflectivity / (d.reference_range * d.reference_range);
  columns_ = static_cast<int>(std::lround(360.0 / info.azimuth_step_deg));
  constexpr double deg = std::numbers::pi / 180.0;
  for (int i = 0; i < info.beams; ++i) {
    const double f = info.beams == 1 ? 0.5 : static_cast<double>(i) / (info.beams - 1);
    beam_dirs_.push_back((info.elevation_min_deg + f * (info.elevation_max_deg - info.elevation_min_deg)) * deg);
  }
  for (int k = 0; k < columns_; ++k) {
    const double alpha = 2.0 * std::numbers::pi * k / columns_;  // eq. 1: from +y towards +x
    for (const double omega : beam_dirs_)
      directions_.emplace_back(std::cos(omega) * std::sin(alpha), std::cos(omega) * std::cos(alpha), std::sin(omega));
  }
}

double LidarSimulator::range_sigma(double range, double cosine) const {
  const LidarRangeNoise& n = config_.range_noise;
  return std::min(n.max_sigma, (info_.range_noise_sigma + n.per_metre * range) / std::max(cosine, 1e-6));
}

double LidarSimulator::detection_probability(double reflectivity, double range, double cosine) const {
  return detected_share(reflectivity * cosine / (range * range));
}

double LidarSimulator::detected_share(double power) const {
  const LidarDetection& d = config_.detection;
  if (!(power > 0.0)) return 0.0;
  const double threshold = d.reference_reflectivity / (d.reference_range * d.reference_range);
  return 0.5 * std::erfc(-std::log(power / threshold) / (d.spread * std::numbers::sqrt2));
}

bool LidarSimulator::detected(double power) {
  // Far above the threshold (6 σ of the fluctuation: nearly every indoor return) no draw is needed.
  return power > sure_power_ || rng_.uniform() < detected_share(power);
}

LidarSimulator::Return LidarSimulator::trace(const Column& column, const Eigen::Vector3d& d_world,
                                             double glass_draw) const {
  const double max_range = info_.max_range;
  const auto person = people_ ? people_->intersect(column.people, column.origin, d_world, max_range) : std::nullopt;
  const auto make = [&](double s, const Eigen::Vector3d& normal, double reflectivity) {
    const double along = normal.dot(d_world);  // the normal turned towards the sensor
    const double cosine = std::abs(along);
    return Return{true,
                  s,
                  cosine,
                  reflectivity,
                  reflectivity * cosine / (s * s),
                  column.origin + s * d_world,
                  along > 0.0 ? Eigen::Vector3d(-normal) : normal};
  };
  double start = 0.0;  // past the glass panes crossed so far
  for (int pane = 0; pane < 16 && start < max_range; ++pane) {
    const auto hit = caster_.intersect(column.origin + start * d_world, d_world, max_range - start);
    const double s = hit ? start + hit->distance : std::numeric_limits<double>::infinity();
    if (person && person->distance < s) return make(person->distance, person->normal, people_->config().reflectivity);
    if (!hit) return {};
    const Material& m = world_.materials[static_cast<std::size_t>(hit->material)];
    if (m.glass && config_.glass_transmission && glass_draw >= config_.glass_return) {
      start = s + 1e-4;
      continue;
    }
    return make(s, hit->normal, m.reflectivity);
  }
  return {};
}

bool LidarSimulator::near_edge(const std::vector<Return>& grid, int k, int ring) const {
  const int rings = static_cast<int>(beam_dirs_.size());
  const Return& c = grid[static_cast<std::size_t>(k * rings + ring)];
  // A depth edge: one point lies behind the other's surface (an occlusion). At a concave corner
  // (wall and floor) each point is in front of the other's surface, on one plane neither is behind.
  const double jump = config_.divergence.edge_jump;
  const auto differs = [&](int kn, int rn) {
    const Return& n = grid[static_cast<std::size_t>(kn * rings + rn)];
    if (c.valid != n.valid) return true;
    return c.valid && (c.normal.dot(n.point - c.point) < -jump || n.normal.dot(c.point - n.point) < -jump);
  };
  return differs((k + columns_ - 1) % columns_, ring) || differs((k + 1) % columns_, ring) ||
         (ring > 0 && differs(k, ring - 1)) || (ring + 1 < rings && differs(k, ring + 1));
}

LidarSimulator::Return LidarSimulator::footprint_return(const Column& column, const Eigen::Vector3d& d_sensor,
                                                        const Return& axis, double glass_draw) const {
  const LidarBeamDivergence& b = config_.divergence;
  // Footprint axes: along the scan (horizontal) and across it.
  const Eigen::Vector3d e_h = Eigen::Vector3d(-d_sensor.y(), d_sensor.x(), 0.0).normalized();
  const Eigen::Vector3d e_v = d_sensor.cross(e_h);
  const double a_h = 0.7 * 0.5e-3 * b.horizontal_mrad, a_v = 0.7 * 0.5e-3 * b.vertical_mrad;
  std::vector<Return> samples{axis};
  for (int j = 0; j < b.subrays; ++j) {
    const double phi = 2.0 * std::numbers::pi * j / b.subrays;
    const Eigen::Vector3d d = (d_sensor + a_h * std::cos(phi) * e_h + a_v * std::sin(phi) * e_v).normalized();
    samples.push_back(trace(column, column.R * d, glass_draw));
  }
  std::erase_if(samples, [](const Return& r) { return !r.valid; });
  std::sort(samples.begin(), samples.end(), [](const Return& x, const Return& y) { return x.distance < y.distance; });
  // Returns within the merge distance form one echo at their power-weighted mean; the strongest
  // echo is reported, with the footprint's mean power (a partly covered footprint returns less).
  Return best;
  double best_power = 0.0;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i + 1;
    while (j < samples.size() && samples[j].distance - samples[j - 1].distance < b.merge_distance) ++j;
    Return echo;
    double power = 0.0;
    for (std::size_t m = i; m < j; ++m) {
      const Return& s = samples[m];
      power += s.power;
      echo.distance += s.power * s.distance;
      echo.cosine += s.power * s.cosine;
      echo.reflectivity += s.power * s.reflectivity;
    }
    if (power > best_power) {
      echo.valid = true;
      echo.distance /= power;
      echo.cosine /= power;
      echo.reflectivity /= power;
      echo.power = power / (b.subrays + 1);
      echo.point = samples[i].point;
      echo.normal = samples[i].normal;
      best = echo;
      best_power = power;
    }
    i = j;
  }
  return best;
}

LidarScan LidarSimulator::scan(Time t0, const std::function<SE3(Time)>& T_world_sensor) {
  LidarScan scan;
  scan.time = t0;
  scan.points.reserve(rays_per_scan());
  const double period = 1.0 / info_.rate_hz;
  const double cos_max = std::cos(config_.max_incidence_deg * std::numbers::pi / 180.0);
  const SE3 start_pose = T_world_sensor(t0);
  const int rings = static_cast<int>(beam_dirs_.size());
  const auto direction = [&](int k, int ring) -> const Eigen::Vector3d& {
    return directions_[static_cast<std::size_t>(k * rings + ring)];
  };
  // First the beam axes of the whole sweep, then each beam with its neighbours known (edges).
  std::vector<Column> columns(static_cast<std::size_t>(columns_));
  std::vector<Return> axes(rays_per_scan());
  std::vector<float> glass_draws(rays_per_scan());
  for (int k = 0; k < columns_; ++k) {
    Column& c = columns[static_cast<std::size_t>(k)];
    c.dt = config_.motion_distortion ? period * k / columns_ : 0.0;
    const SE3 pose = config_.motion_distortion ? T_world_sensor(t0 + c.dt) : start_pose;
    c.origin = pose.translation();
    c.R = pose.rotation().matrix();
    if (people_) c.people = people_->positions(t0 + c.dt);
    for (int ring = 0; ring < rings; ++ring) {
      const auto i = static_cast<std::size_t>(k * rings + ring);
      glass_draws[i] = static_cast<float>(rng_.uniform());
      axes[i] = trace(c, c.R * direction(k, ring), glass_draws[i]);
    }
  }
  for (int k = 0; k < columns_; ++k) {
    const Column& c = columns[static_cast<std::size_t>(k)];
    for (int ring = 0; ring < rings; ++ring) {
      const auto i = static_cast<std::size_t>(k * rings + ring);
      const Eigen::Vector3d d_sensor = direction(k, ring);
      Return r = axes[i];
      if (config_.divergence.enabled && near_edge(axes, k, ring)) r = footprint_return(c, d_sensor, r, glass_draws[i]);
      if (!r.valid || r.distance < info_.min_range || r.cosine < cos_max) continue;
      if (config_.detection.enabled && !detected(r.power)) continue;
      double range = r.distance;
      if (config_.range_noise.enabled) range += range_sigma(range, r.cosine) * rng_.normal();
      const Eigen::Vector3f p = (range * d_sensor).cast<float>();
      scan.points.push_back({p.x(), p.y(), p.z(), static_cast<float>(std::clamp(r.reflectivity * r.cosine, 0.0, 1.0)),
                             static_cast<std::uint16_t>(ring), static_cast<float>(c.dt)});
    }
  }
  return scan;
}

}  // namespace fednav::sim
