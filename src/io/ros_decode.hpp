#pragma once
// The decoders of ROS 1 messages into fednav's measurements, shared by the bag reader
// (src/io/rosbag_*.cpp) and fednav_node (apps/ros), so that a live topic and a bag give the same
// measurement. ROS headers: include only from files compiled as C++17 with fednav_rosbag.

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>

#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fednav::io::detail {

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
