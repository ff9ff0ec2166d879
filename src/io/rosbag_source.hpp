#pragma once
// What the bag reader keeps of a bag after Dataset::open: where each scan and image is, and the
// open bag they are read from; and the decoders of the large messages. ROS headers: include only
// from src/io/rosbag_*.cpp.

#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset.hpp>

#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace fednav::io::detail {

/// A message of a bag: its receive time (what the bag's index is ordered by) and its rank among the
/// messages of its topic with that same receive time.
struct BagMessageRef {
  ros::Time bag_time;
  std::uint32_t rank = 0;
};

struct BagSource {
  std::string path;
  std::string lidar_topic, camera_topic;
  bool camera_compressed = false;            ///< sensor_msgs/CompressedImage rather than sensor_msgs/Image
  std::vector<BagMessageRef> lidar, camera;  ///< parallel to DatasetContents::lidar / camera
  // Scans and images are read through one open bag; rosbag::Bag is not thread-safe.
  mutable std::mutex mutex;
  mutable rosbag::Bag bag;
  mutable bool is_open = false;
};

/// Seconds of a ROS time, converted from its nanoseconds as the fednav and EuRoC layouts' CSV
/// columns are (from_nanoseconds), so that a dataset written as a bag reads back with the same times.
inline Time to_seconds(const ros::Time& t) { return from_nanoseconds(static_cast<std::int64_t>(t.toNSec())); }

/// The points of a cloud (x, y, z required; intensity, ring and the per-point time fields `time`,
/// `t`, `timestamp` used when present), time_offset relative to the header stamp. Non-finite points
/// are dropped. `where` names topic and message in errors; throws FileError(path, ...).
LidarScan decode_point_cloud(const sensor_msgs::PointCloud2& msg, const std::string& path, const std::string& where);
/// The per-point fields a cloud has that fednav does not use (for a note).
std::vector<std::string> unused_cloud_fields(const sensor_msgs::PointCloud2& msg);

/// An image as 8-bit grey (mono8, rgb8, bgr8, rgba8, bgra8, mono16, 8UC1, 16UC1).
CameraFrame decode_image(const sensor_msgs::Image& msg, const std::string& path, const std::string& where);
/// A compressed image (png or jpeg) as 8-bit grey.
CameraFrame decode_compressed_image(const sensor_msgs::CompressedImage& msg, const std::string& path,
                                    const std::string& where);

}  // namespace fednav::io::detail
