#pragma once
// What fednav_node checks before a message reaches the navigator, and the conversions (the bag
// reader's own decoders, so that the node and `fednav run` on a bag see the same measurements).
// ROS 1 headers: C++17 files of apps/ros only.

#include <fednav/core/sensor_data.hpp>

#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <variant>

namespace fednav::ros_node {

/// Which stamps and frames are taken.
struct MessageChecks {
  double max_future = 2.0;                           ///< s a stamp may be ahead of the node's clock
  double max_age = 10.0;                             ///< s a stamp may be behind the clock
  std::string imu_frame, lidar_frame, camera_frame;  ///< expected frame_id; empty: any
};

/// Why a message was dropped: a short kind (the key of the throttled log) and the detail.
struct Rejection {
  std::string kind;
  std::string detail;
};

template <typename M>
using Checked = std::variant<M, Rejection>;

/// Seconds of a stamp, through its nanoseconds as the bag reader converts them.
[[nodiscard]] Time seconds_of(const ros::Time& t);

/// The stamp against the clock `now` (skipped while the clock is 0: no /clock yet) and the frame.
[[nodiscard]] std::optional<Rejection> check_header(const std_msgs::Header& header, const ros::Time& now,
                                                    const std::string& expected_frame, const MessageChecks& checks);

[[nodiscard]] Checked<ImuSample> to_imu(const sensor_msgs::Imu& msg);
[[nodiscard]] Checked<LidarScan> to_scan(const sensor_msgs::PointCloud2& msg, const std::string& topic);
[[nodiscard]] Checked<CameraFrame> to_frame(const sensor_msgs::Image& msg, const std::string& topic);
[[nodiscard]] Checked<CameraFrame> to_frame(const sensor_msgs::CompressedImage& msg, const std::string& topic);

/// Drops logged once per topic and kind, then at most every `period` s with the count.
class DropLog {
 public:
  explicit DropLog(double period = 10.0) : period_(period) {}
  void drop(const std::string& topic, const Rejection& why);
  [[nodiscard]] std::size_t count(const std::string& topic) const;
  [[nodiscard]] std::size_t total() const;

 private:
  struct Entry {
    std::size_t count = 0;
    double last_logged = -1e300;  // wall s
  };
  double period_;
  std::map<std::pair<std::string, std::string>, Entry> entries_;
};

}  // namespace fednav::ros_node
