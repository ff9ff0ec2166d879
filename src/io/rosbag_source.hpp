#pragma once
// What the bag reader keeps of a bag after Dataset::open: where each scan and image is, and the
// open bag they and the small topics' series (rosbag_series.hpp) are read from (the decoders are in ros_decode.hpp).
// ROS headers: include only from src/io/rosbag_*.cpp.

#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset.hpp>

#include "io/ros_decode.hpp"

#include <rosbag/bag.h>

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

/// The bag of `source`, opened on first use; the caller holds source.mutex. Throws FileError.
rosbag::Bag& opened_bag(const BagSource& source);

}  // namespace fednav::io::detail
