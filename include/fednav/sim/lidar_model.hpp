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
/// What a beam returns (each effect below has its own switch; docs/sim.md compares them with real
/// 16-line scans):
/// - the first surface along the beam axis, through glass panes (Material::glass) except for the
///   `glass_return` share of beams that the pane itself returns, and through nothing else; walking
///   people (sim/people.hpp) are surfaces too;
/// - at a depth edge, with beam divergence, the footprint is sampled by sub-rays and the returns
///   closer than `merge_distance` merge into one at their power-weighted mean range (a mixed point
///   between the two surfaces); of separated returns the strongest is kept (strongest-return mode);
/// - no return beyond `max_incidence_deg`, nor when the received power misses the detection
///   threshold (reflectivity-dependent dropouts);
/// - the range gets Gaussian noise of σ(R, θ) = min(max_sigma, (σ0 + per_metre · R) / cos θ), θ the
///   incidence angle, σ0 = LidarInfo::range_noise_sigma.
/// Intensity = reflectivity · cos(incidence), in [0, 1].

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/sensors_yaml.hpp>
#include <fednav/sim/people.hpp>
#include <fednav/sim/random.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world.hpp>

#include <functional>

namespace fednav::sim {

/// Range noise growing with range and incidence. σ0 (LidarInfo::range_noise_sigma, 2 cm) is the
/// R-Fans-16 datasheet's ±2 cm (VLP-16: ±3 cm "typical"); the datasheets give one figure over
/// their whole range and real 16-line scans show no clear growth of plane residuals up to 40 m
/// (docs/sim.md), so the growth with range is small.
struct LidarRangeNoise {
  bool enabled = true;
  double per_metre = 0.0005;  ///< m of σ per m of range
  double max_sigma = 0.10;    ///< m: the cap at grazing incidence
};

/// Beam divergence and mixed points. Velodyne's manuals give 3.0 mrad horizontal and 1.5 mrad
/// vertical (full angle; VLS-128 manual, Table F-1, the same optics family as the VLP-16). Only a
/// beam at an occlusion is sampled by sub-rays: its azimuth or ring neighbour's point lies more than
/// `edge_jump` behind this beam's surface, or this beam's point behind the neighbour's (or one of
/// the two sees nothing); elsewhere the footprint lies on one surface or across a concave corner.
struct LidarBeamDivergence {
  bool enabled = true;
  double horizontal_mrad = 3.0;  ///< full angle
  double vertical_mrad = 1.5;    ///< full angle
  int subrays = 8;               ///< rays on an ellipse at 0.7 of the footprint, besides the axis
  double edge_jump = 0.1;        ///< m
  /// m: returns closer than about the pulse length merge (a 905 nm spinning LiDAR's ~6 ns pulse is
  /// 0.9 m of round trip; an assumption, no datasheet states it).
  double merge_distance = 0.9;
};

/// Reflectivity-dependent dropouts: the received power P = ρ cos θ / R² (Lambertian target) with
/// log-normal fluctuation (speckle) against a threshold; P(detected) = Φ(ln(P / P_min) / spread),
/// P_min = reference_reflectivity / reference_range². The datasheets' "up to 100 m" names no
/// reflectivity; we take it for a 0.5-reflectivity wall at normal incidence (an assumption).
struct LidarDetection {
  bool enabled = true;
  double reference_range = 100.0;       ///< m: detected half the time there ...
  double reference_reflectivity = 0.5;  ///< ... at this reflectivity, normal incidence
  double spread = 0.5;                  ///< σ of ln P
};

/// LiDAR model settings beyond the sensor description.
struct LidarModelConfig {
  LidarRangeNoise range_noise;
  LidarBeamDivergence divergence;
  LidarDetection detection;
  bool glass_transmission = true;   ///< false: glass returns every beam, like any surface
  double glass_return = 0.1;        ///< share of beams a glass pane returns (the rest pass through)
  double max_incidence_deg = 86.0;  ///< grazing returns beyond this are lost
  bool motion_distortion = true;    ///< false: the whole sweep from the start pose, t = 0 for all points

  /// Every effect off: exact ranges along the beam axis, a return from every surface in range
  /// (glass is opaque); motion distortion and the incidence limit stay.
  [[nodiscard]] static LidarModelConfig ideal();
};

/// Produces sweeps of one LiDAR.
class LidarSimulator {
 public:
  /// The world, caster and people (optional) must outlive the simulator.
  LidarSimulator(const World& world, const RayCaster& caster, const io::LidarInfo& info, const LidarModelConfig& config,
                 std::uint64_t seed, const People* people = nullptr);

  /// The sweep starting at t0; `T_world_sensor` gives the sensor pose at any time.
  [[nodiscard]] LidarScan scan(Time t0, const std::function<SE3(Time)>& T_world_sensor);

  /// Rays per sweep (beams × columns).
  [[nodiscard]] std::size_t rays_per_scan() const { return beam_dirs_.size() * columns_; }

  /// σ(R, θ) of the range noise at range R (m) and incidence cosine cos θ.
  [[nodiscard]] double range_sigma(double range, double cosine) const;
  /// The probability that a surface of reflectivity ρ at range R and incidence cosine is detected.
  [[nodiscard]] double detection_probability(double reflectivity, double range, double cosine) const;

 private:
  struct Return;
  struct Column;
  [[nodiscard]] Return trace(const Column& column, const Eigen::Vector3d& d_world, double glass_draw) const;
  [[nodiscard]] Return footprint_return(const Column& column, const Eigen::Vector3d& d_sensor, const Return& axis,
                                        double glass_draw) const;
  // P(detected) for a received power ρ cos θ / R² (LidarDetection), and a draw of it.
  [[nodiscard]] double detected_share(double power) const;
  [[nodiscard]] bool detected(double power);
  [[nodiscard]] bool near_edge(const std::vector<Return>& grid, int k, int ring) const;

  const World& world_;
  const RayCaster& caster_;
  const People* people_;
  io::LidarInfo info_;
  LidarModelConfig config_;
  Rng rng_;
  int columns_ = 0;
  std::vector<double> beam_dirs_;            // elevation per beam, rad
  std::vector<Eigen::Vector3d> directions_;  // sensor-frame ray of (column k, ring): index k · beams + ring
  double sure_power_ = 0.0;                  // received power detected without a draw
};

}  // namespace fednav::sim
