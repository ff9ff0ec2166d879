#pragma once
/// @file
/// The spinning 16-beam LiDAR (R-Fans-16 / VLP-16 geometry). A sweep starts at its scan time and
/// turns once in 1/rate seconds; the column at azimuth index k fires at t0 + k/(columns · rate),
/// from the sensor pose at that instant (motion distortion; switchable). Each beam i has elevation
/// ω_i evenly spaced over [elevation_min, elevation_max], ring 0 the lowest. The ray direction in
/// the sensor frame follows eq. 1 (docs/paper.md §1, azimuth α from +y towards +x):
///
///     d = (cos ω sin α, cos ω cos α, sin ω)
///
/// A return has range R + N(0, σ²), and exists when min_range ≤ R ≤ max_range, the incidence angle
/// is below `max_incidence_deg` and a random dropout (probability `dropout`) did not remove it.
/// Intensity = reflectivity(material) · cos(incidence), in [0, 1].

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/sensors_yaml.hpp>
#include <fednav/sim/random.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world.hpp>

#include <functional>

namespace fednav::sim {

/// LiDAR model settings beyond the sensor description.
struct LidarModelConfig {
  double dropout = 0.01;            ///< probability that a return is lost
  double max_incidence_deg = 86.0;  ///< grazing returns beyond this are lost
  bool motion_distortion = true;    ///< false: the whole sweep from the start pose, t = 0 for all points
  bool noise = true;                ///< false: exact ranges, no dropouts
};

/// Produces sweeps of one LiDAR.
class LidarSimulator {
 public:
  /// The world and caster must outlive the simulator.
  LidarSimulator(const World& world, const RayCaster& caster, const io::LidarInfo& info, const LidarModelConfig& config,
                 std::uint64_t seed);

  /// The sweep starting at t0; `T_world_sensor` gives the sensor pose at any time.
  [[nodiscard]] LidarScan scan(Time t0, const std::function<SE3(Time)>& T_world_sensor);

  /// Rays per sweep (beams × columns).
  [[nodiscard]] std::size_t rays_per_scan() const { return beam_dirs_.size() * columns_; }

 private:
  const World& world_;
  const RayCaster& caster_;
  io::LidarInfo info_;
  LidarModelConfig config_;
  Rng rng_;
  int columns_ = 0;
  std::vector<double> beam_dirs_;  // elevation per beam, rad
};

}  // namespace fednav::sim
