#pragma once
/// @file
/// Writing ROS 1 bags (built with the bag reader: io::rosbag_supported()).
///
/// write_rosbag() writes a whole dataset as one bag with the topics, types and frames a robot's
/// drivers publish and Dataset::open reads back (docs/io.md, "Writing bags"):
///
///     /imu/data            sensor_msgs/Imu          frame imu_link (the body: fednav's body is the IMU)
///     /imu/mag             sensor_msgs/MagneticField (T, not µT)
///     /velodyne_points     sensor_msgs/PointCloud2  x y z intensity (float32) ring (uint16) time (float32 s)
///     /camera/image_raw    sensor_msgs/Image        mono8
///     /camera/camera_info  sensor_msgs/CameraInfo   plumb_bob, one per image
///     /ground_truth/odom   nav_msgs/Odometry        pose of imu_link in world, twist in imu_link
///     /tf_static           tf2_msgs/TFMessage       imu_link → velodyne, imu_link → camera
///
/// Header stamps are the measurement times rounded to the nanosecond; a cloud is received (its bag
/// time) at the end of its sweep, as a driver publishes it, everything else at its stamp. The IMU's
/// noise figures have no message: they go to `X.sensors.yaml` beside `X.bag`, where the reader
/// looks for them.

#include <fednav/core/trajectory.hpp>
#include <fednav/io/dataset.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace fednav::io {

/// Topic and frame names of a written bag.
struct RosbagWriteOptions {
  std::string imu_topic = "/imu/data";
  std::string mag_topic = "/imu/mag";
  std::string lidar_topic = "/velodyne_points";
  std::string camera_topic = "/camera/image_raw";
  std::string camera_info_topic = "/camera/camera_info";
  /// The reader takes an Odometry topic as ground truth only when its name says so.
  std::string groundtruth_topic = "/ground_truth/odom";
  std::string body_frame = "imu_link";
  std::string lidar_frame = "velodyne";
  std::string camera_frame = "camera";
  std::string world_frame = "world";
  bool lz4 = true;  ///< LZ4-compressed chunks (else uncompressed)
};

/// What write_rosbag wrote.
struct RosbagWriteResult {
  std::size_t imu = 0, mag = 0, lidar = 0, camera = 0, groundtruth = 0;  ///< messages per topic
  std::string sensors_yaml;                                              ///< the sensors file written beside the bag
};

/// Writes `dataset` as the bag `path` (ending in .bag) and `X.sensors.yaml` beside it. Throws
/// FileError naming the file when it cannot write, fednav::Error when built without ROS 1 bags.
RosbagWriteResult write_rosbag(const Dataset& dataset, const std::string& path, const RosbagWriteOptions& options = {});

/// One trajectory of an odometry bag.
struct OdometryTrack {
  std::string topic;  ///< e.g. "/fednav/federated/odom"
  const Trajectory* trajectory = nullptr;
};

/// Writes trajectories as nav_msgs/Odometry (pose of `child_frame` in `frame`, no twist, zero
/// covariance), each message received at its stamp. Throws as write_rosbag.
void write_odometry_bag(const std::string& path, const std::vector<OdometryTrack>& tracks, const std::string& frame,
                        const std::string& child_frame);

/// The sensors file write_rosbag puts beside a bag: `X.sensors.yaml` for `X.bag`.
[[nodiscard]] std::string sensors_yaml_beside(const std::string& bag_path);

}  // namespace fednav::io
