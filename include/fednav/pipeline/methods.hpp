#pragma once
/// @file
/// The methods `fednav run` compares on one dataset (docs/design.md, "Command
/// line"), each giving one trajectory of the body in the navigation frame.

#include <string>
#include <vector>

namespace fednav::pipeline {

/// One positioning method.
enum class Method {
  kIns,                ///< "ins": free-inertial strapdown from the static alignment, no aiding
  kLidar,              ///< "lidar": LiDAR odometry alone (the paper's "LiDAR odometry only"), scan-to-map
  kLidarPaper,         ///< "lidar-paper": LiDAR odometry alone, the paper's scan-after-scan Fig. 2 registration
  kVisual,             ///< "visual": direct monocular VO alone, metric scale from its first seconds
  kVisualOrb,          ///< "visual-orb": the ORB feature-based VO baseline, the same way
  kLidarIns,           ///< "lidar-ins": sub-filter 1 alone (INS/LiDAR), the camera unused
  kFederated,          ///< "federated": the paper's hybrid federated filter (dynamic weights)
  kFederatedPaper,     ///< "federated-paper": "federated" with the LiDAR odometry of "lidar-paper"
  kFederatedClassic,   ///< "federated-classic": Carlson's federated filter, fixed β, fusion-reset
  kFederatedAdaptive,  ///< "federated-adaptive": minimum-variance weights
  kCentralized,        ///< "centralized": one EKF over every measurement (the optimal reference)
  kOdometryIns,      ///< "odom-ins": sub-filter 3 alone (INS/wheel odometry), with the IMU's own orientation when given
  kOdometryGnssIns,  ///< "odom-gnss-ins": sub-filters 3 and 4 (INS/wheel odometry, INS/GNSS) under the hybrid main
                     ///< filter
};

/// The name of a method, as above.
[[nodiscard]] std::string to_string(Method method);
/// All methods, in the order above.
[[nodiscard]] std::vector<Method> all_methods();
/// Parses a comma-separated list ("all" = every method); throws fednav::Error naming an unknown
/// name and the valid ones, or on an empty list.
[[nodiscard]] std::vector<Method> parse_methods(const std::string& list);

/// True for the methods whose LiDAR odometry runs in the paper's mode (lidar::OdometryMode::kPaper).
[[nodiscard]] bool uses_paper_lidar(Method method);
/// True for the methods that need LiDAR scans / camera frames. The federated methods and the
/// centralised EKF run with every aiding sensor the dataset has (LiDAR, camera, wheel odometry,
/// GNSS; skipped with none).
[[nodiscard]] bool needs_lidar(Method method);
[[nodiscard]] bool needs_camera(Method method);
/// True for the methods that run the federated navigator.
[[nodiscard]] bool is_filter(Method method);

}  // namespace fednav::pipeline
