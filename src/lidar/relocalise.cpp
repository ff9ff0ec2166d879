#include "lidar/relocalise.hpp"

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/lidar/scan_points.hpp>
#include <fednav/registration/icp.hpp>
#include <fednav/registration/pipeline.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace fednav::lidar {
namespace {

// Coarse stage of the wide search: point-to-plane ICP with k-d tree pairs against the map's
// subsampled points, the correspondence distance shrinking with the residual from
// `search_distance` to `final_distance`. The voxel map's own nearest-neighbour search only looks
// one voxel around a point, too short for a guess metres off.
std::optional<SE3> coarse_search(const std::vector<Eigen::Vector3d>& source, const registration::IcpTarget& target,
                                 const SE3& guess, double search_distance, double final_distance) {
  registration::IcpConfig icp;
  icp.max_iterations = 60;
  icp.max_correspondence_distance = search_distance;
  icp.final_correspondence_distance = final_distance;
  icp.kernel = registration::RobustKernel::geman_mcclure;
  icp.kernel_scale = 0.5 * final_distance;
  icp.min_close_fitness = 0.0;     // judged below, by the scan-to-map registration
  icp.fail_on_degenerate = false;  // a corridor is held along its axis by the scan-to-map stage
  const registration::RegistrationResult r = registration::icp(source, target, guess, icp);
  if (r.failure == registration::Failure::too_few_points || r.failure == registration::Failure::no_overlap)
    return std::nullopt;
  return r.T_target_source;  // not_converged still moved towards the map: the fine stage decides
}

// Global stage: the Fig. 2 pipeline between the scan and the map, independent of the guess.
std::optional<SE3> global_search(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& map,
                                 std::string& why) {
  cloud::PointCloud scan_cloud, map_cloud;
  scan_cloud.points = source;
  map_cloud.points = map;
  registration::PipelineConfig config;
  config.voxel_size = 0.0;  // both are already subsampled
  const registration::RegistrationResult r = registration::register_clouds(scan_cloud, map_cloud, config);
  if (!r.converged) {
    why = "global registration: " + r.failure_reason;
    return std::nullopt;
  }
  return r.T_target_source;
}

// Distance from `pose` to the nearest of `guesses`.
double nearest_guess_distance(const std::vector<SE3>& guesses, const SE3& pose) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const SE3& g : guesses) nearest = std::min(nearest, (pose.translation() - g.translation()).norm());
  return nearest;
}

}  // namespace

Relocalisation relocalise(const std::vector<Eigen::Vector3d>& source, const VoxelMap& map,
                          const std::vector<SE3>& guesses, GuessChoice choice, double search_distance,
                          double tracking_distance, const OdometryConfig& config) {
  Relocalisation out;
  const std::vector<Eigen::Vector3d> map_points = map.points();
  // The wide search pairs the scan with the map at the scan's own resolution: the k-d tree and the
  // normals over the map, which dominated a re-localisation, cost a fraction (MulRan keyframes:
  // a fifth of the points); the fine stage registers against the full map.
  const registration::IcpTarget target{
      cloud::PointCloud{voxel_subsample(map_points, config.registration_voxel_size), {}, {}, {}}, 10};
  auto refine = [&](const SE3& start) {
    ScanToMapResult r = register_scan(source, map, start, tracking_distance, config.icp);
    return r.ok && r.fitness >= config.relocalisation.min_fitness ? std::optional(std::move(r)) : std::nullopt;
  };
  for (const SE3& guess : guesses) {
    const auto coarse = coarse_search(source, target, guess, search_distance, tracking_distance);
    std::optional<ScanToMapResult> fit = coarse ? refine(*coarse) : std::nullopt;
    if (fit && (!out.result || fit->fitness > out.result->fitness)) out.result = std::move(fit);
    if (out.result && choice == GuessChoice::kFirstAccepted) return out;
  }
  if (out.result) return out;
  out.failure = fmt::format("no fit within {:.2f} m of the prediction{}", search_distance,
                            guesses.size() > 1 ? fmt::format(" or {} other guesses", guesses.size() - 1) : "");
  if (!config.relocalisation.global_registration) return out;
  std::string why;
  const auto global = global_search(source, map_points, why);
  if (!global) {
    out.failure += "; " + why;
    return out;
  }
  const double offset = nearest_guess_distance(guesses, *global);
  if (offset > config.relocalisation.max_global_offset) {
    out.failure += fmt::format("; the global fit is {:.1f} m from the prediction", offset);
    return out;
  }
  out.result = refine(*global);
  out.global = out.result.has_value();
  if (!out.result) out.failure += "; the global fit did not hold in the map";
  return out;
}

}  // namespace fednav::lidar
