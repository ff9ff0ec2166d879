#pragma once
// The navigator behind fednav_node, seen through a header that ROS 1's C++17 message headers can
// be compiled with: fednav's pipeline headers are C++20, the ROS files include only this one
// (navigator_bridge.cpp is the one C++20 file of the node).

#include <fednav/core/sensor_data.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fednav::ros_node {

/// What the node runs and where it starts.
struct BridgeSettings {
  std::string config_file;           ///< fednav YAML settings (`fednav config` prints them); empty: the defaults
  std::string sensors_file;          ///< fednav sensors.yaml: extrinsics, intrinsics, IMU figures (required)
  std::string method = "federated";  ///< a fused method of `fednav run` (federated, lidar-ins, ...)
  bool use_lidar = true;
  bool use_camera = true;
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  ///< m, ENU
  double start_yaw = 0.0;                                    ///< rad
  double tie_window = 0.01;                                  ///< s (pipeline::OnlineNavigatorConfig)
  std::optional<double> max_latency;                         ///< s; overrides the YAML's navigator.max_latency
  /// Each topic's messages come in stamp order: process a measurement once every sensor has passed
  /// it (pipeline::NavigatorConfig::sensors_in_order).
  bool sensors_in_order = true;
  /// The node's part (docs/ros.md, "The federation over three nodes"): "whole" (the whole
  /// navigator), "main" (the main filter: IMU only, the sub-filters' solutions in, resets out),
  /// "lidar" or "camera" (that sensor's sub-filter with its front end: resets in, solutions out).
  std::string role = "whole";
};

/// An INS state as the federation's messages carry it (fednav/NavigationState.msg).
struct NavigationStateData {
  double time = 0.0;
  std::array<double, 3> position{}, velocity{};
  std::array<double, 4> orientation{0.0, 0.0, 0.0, 1.0};  ///< x, y, z, w
  std::array<double, 3> accel_bias{}, gyro_bias{};
};

/// fusion::LocalSolution (fednav/LocalSolution.msg).
struct LocalSolutionData {
  int sub_filter = 0;  ///< fusion::SubFilterKind: 0 LiDAR, 1 VO
  double time = 0.0;
  NavigationStateData state, prior_state;
  std::vector<double> covariance, prior_covariance;  ///< n x n, row-major
  double innovation_ratio = 1.0, innovation_scale = 1.0;
  int health = 0;  ///< fusion::Health
  std::uint64_t last_reset = 0;
};

/// fusion::FusionReset (fednav/FusionReset.msg).
struct FusionResetData {
  std::uint64_t sequence = 0;
  double time = 0.0;
  NavigationStateData state;
  std::vector<double> covariance;  ///< n x n, row-major
  std::array<double, 4> beta{};
  std::array<int, 4> health{};
  bool reset = true;
};

/// One sensor's health as /diagnostics shows it.
struct SensorReport {
  std::string name;   ///< "imu", "lidar", "camera"
  std::string state;  ///< pipeline::SensorState as text ("healthy", "silent", ...)
  int level = 0;      ///< diagnostic_msgs/DiagnosticStatus level: 0 OK, 1 WARN, 2 ERROR
  std::size_t received = 0, refused = 0;
  std::optional<double> last_time;  ///< s, stamp of the latest measurement taken
  std::string message;
};

/// One output of the navigator, in the frames of nav_msgs/Odometry.
struct PoseReport {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< body in the navigation (odom) frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();          ///< m/s, body axes
  Eigen::Vector3d angular_velocity_body = Eigen::Vector3d::Zero();  ///< rad/s, body axes
  /// Row-major 6x6 in the order (x, y, z, rot x, rot y, rot z): pose in the odom frame; twist in
  /// the body frame (its angular block is 0: not estimated). Zero when no covariance is known.
  std::array<double, 36> pose_covariance{};
  std::array<double, 36> twist_covariance{};
  std::array<SensorReport, 3> sensors;  ///< imu, lidar, camera: the sensors the node subscribes to
};

/// The navigator from power-on (pipeline::OnlineNavigator) with the settings of `fednav run`.
class NavigatorBridge {
 public:
  /// Throws fednav::Error naming the file or setting that is wrong.
  explicit NavigatorBridge(const BridgeSettings& settings);
  ~NavigatorBridge();
  NavigatorBridge(const NavigatorBridge&) = delete;
  NavigatorBridge& operator=(const NavigatorBridge&) = delete;

  /// Each returns the reason when the measurement is refused at once, else nothing.
  std::optional<std::string> add(const ImuSample& sample);
  std::optional<std::string> add(LidarScan scan);
  std::optional<std::string> add(CameraFrame frame);
  /// A pose of the body from an external reference before the start
  /// (pipeline::OnlineNavigator::add_start_reference).
  void add_start_reference(double time, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
  void flush();
  /// The federation's messages (BridgeSettings::role): taken, the reason when refused.
  std::optional<std::string> add(const LocalSolutionData& solution);
  std::optional<std::string> add(const FusionResetData& reset);
  /// Called with each message to send, after the call that made it.
  void set_federation_output(std::function<void(const LocalSolutionData&)> solutions,
                             std::function<void(const FusionResetData&)> resets);

  void set_output(std::function<void(const PoseReport&)> callback);
  /// A measurement the navigator refused later (too late, an image that does not fit the camera);
  /// sensor 0 IMU, 1 LiDAR, 2 camera.
  void set_refusal(std::function<void(int sensor, const std::string& reason)> callback);

  [[nodiscard]] const io::SensorsInfo& sensors() const;
  [[nodiscard]] bool running() const;
  [[nodiscard]] std::string status() const;
  /// The health of each sensor now (before the start: waiting).
  [[nodiscard]] std::array<SensorReport, 3> health() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::ros_node
