#pragma once
/// @file
/// Re-localisation of a scan in the local map when tracking cannot be trusted (odometry.hpp,
/// RelocalisationConfig): a wide, coarse-to-fine search from the prediction, then the global
/// registration of the paper's Fig. 2 pipeline. Internal to the lidar module.

#include <fednav/core/se3.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/lidar/scan_to_map.hpp>
#include <fednav/lidar/voxel_map.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace fednav::lidar {

/// What a re-localisation found.
struct Relocalisation {
  std::optional<ScanToMapResult> result;  ///< the final scan-to-map registration, when one was found
  bool global = false;                    ///< found by the global registration
  std::string failure;                    ///< why nothing was found
};

/// How the guesses of a re-localisation are chosen between.
enum class GuessChoice {
  /// The first accepted, in the order given (the prediction first, then other hypotheses of the
  /// motion). Not by fitness: a scan dominated by the ground pairs about as well wherever it slides
  /// along a road.
  kFirstAccepted,
  /// The accepted one with the largest fitness: headings spread around an uncertain prediction,
  /// where a wrong heading leaves the walls and kerbs unpaired.
  kBestFitness,
};

/// Registers `source` (body frame) in `map` from each of `guesses` with pairs up to
/// `search_distance` apart shrinking to `tracking_distance`, keeping one accepted fit as `choice`
/// says; when none is accepted and the configuration allows it, globally, within
/// max_global_offset of the nearest guess. Every candidate ends with the scan-to-map registration
/// at `tracking_distance`.
[[nodiscard]] Relocalisation relocalise(const std::vector<Eigen::Vector3d>& source, const VoxelMap& map,
                                        const std::vector<SE3>& guesses, GuessChoice choice, double search_distance,
                                        double tracking_distance, const OdometryConfig& config);

}  // namespace fednav::lidar
