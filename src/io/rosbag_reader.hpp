#pragma once
// The ROS 1 bag reader behind Dataset::open (src/io/rosbag_*.cpp); free of ROS headers, so that
// dataset.cpp compiles without them. Built only when FEDNAV_HAVE_ROSBAG is 1.

#include <fednav/io/dataset.hpp>

#include <cstddef>
#include <string>

namespace fednav::io::detail {

/// Reads the bag at `path` (absolute): small topics at once, scans and images indexed.
DatasetContents read_rosbag(const std::string& path, const DatasetOptions& options);
/// Decodes scan i / image i of a bag's index (the bag is opened on first use and kept open).
LidarScan load_bag_scan(const BagSource& source, std::size_t i);
CameraFrame load_bag_frame(const BagSource& source, std::size_t i);

}  // namespace fednav::io::detail
