// Scans and images of a ROS 1 bag, read one message at a time on demand: the index kept at open
// holds each message's receive time and its rank among equal times, and a time-bounded view of the
// bag's own index finds it again without reading the rest of the bag.
#if FEDNAV_HAVE_ROSBAG

#include <fednav/core/error.hpp>

#include "io/rosbag_reader.hpp"
#include "io/rosbag_source.hpp"

#include <rosbag/view.h>

namespace fednav::io::detail {
namespace {

template <typename Message>
boost::shared_ptr<Message> read_message(const BagSource& s, const std::string& topic, const BagMessageRef& ref,
                                        const std::string& where) {
  std::lock_guard<std::mutex> lock(s.mutex);
  try {
    rosbag::View view(opened_bag(s), rosbag::TopicQuery(topic), ref.bag_time, ref.bag_time);
    std::uint32_t rank = 0;
    for (const rosbag::MessageInstance& m : view) {
      if (rank++ != ref.rank) continue;
      boost::shared_ptr<Message> msg = m.instantiate<Message>();
      if (!msg) throw FileError(s.path, where + ": the message is a " + m.getDataType() + ", not the type indexed");
      return msg;
    }
  } catch (const ros::Exception& e) {
    throw FileError(s.path, where + ": cannot read the message: " + e.what());
  }
  throw FileError(s.path, where + ": the message is no longer in the bag (was the file changed?)");
}

}  // namespace

rosbag::Bag& opened_bag(const BagSource& s) {
  if (!s.is_open) {
    try {
      s.bag.open(s.path, rosbag::bagmode::Read);
    } catch (const ros::Exception& e) {
      throw FileError(s.path, std::string("cannot open the ROS 1 bag again: ") + e.what());
    }
    s.is_open = true;
  }
  return s.bag;
}

LidarScan load_bag_scan(const BagSource& s, std::size_t i) {
  if (i >= s.lidar.size()) throw Error(s.path + ": LiDAR scan " + std::to_string(i) + " out of range");
  const std::string where = "topic " + s.lidar_topic + ", message " + std::to_string(i);
  const auto msg = read_message<sensor_msgs::PointCloud2>(s, s.lidar_topic, s.lidar[i], where);
  return decode_point_cloud(*msg, s.path, where);
}

CameraFrame load_bag_frame(const BagSource& s, std::size_t i) {
  if (i >= s.camera.size()) throw Error(s.path + ": camera frame " + std::to_string(i) + " out of range");
  const std::string where = "topic " + s.camera_topic + ", message " + std::to_string(i);
  if (s.camera_compressed) {
    const auto msg = read_message<sensor_msgs::CompressedImage>(s, s.camera_topic, s.camera[i], where);
    return decode_compressed_image(*msg, s.path, where);
  }
  const auto msg = read_message<sensor_msgs::Image>(s, s.camera_topic, s.camera[i], where);
  return decode_image(*msg, s.path, where);
}

}  // namespace fednav::io::detail

#endif  // FEDNAV_HAVE_ROSBAG
