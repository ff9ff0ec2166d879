// What fednav_node drops and why: wrong frames, stamps far from the clock, NaN fields, clouds
// without x/y/z or without a finite point, images of an unsupported encoding; and the throttled
// count of drops per topic.
#include "message_checks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace fednav::ros_node {
namespace {

using ::testing::HasSubstr;

std_msgs::Header header(double t, const std::string& frame) {
  std_msgs::Header h;
  h.stamp.fromNSec(static_cast<std::uint64_t>(std::llround(t * 1e9)));
  h.frame_id = frame;
  return h;
}

template <typename M>
Rejection rejection(const Checked<M>& c) {
  EXPECT_TRUE(std::holds_alternative<Rejection>(c));
  return std::holds_alternative<Rejection>(c) ? std::get<Rejection>(c) : Rejection{};
}

TEST(MessageChecks, StampsAndFrames) {
  MessageChecks checks;
  checks.imu_frame = "imu_link";
  const ros::Time now(100.0);
  EXPECT_FALSE(check_header(header(101.5, "imu_link"), now, "imu_link", checks));
  EXPECT_FALSE(check_header(header(91.0, "imu_link"), now, "imu_link", checks));
  const auto future = check_header(header(103.0, "imu_link"), now, "imu_link", checks);
  ASSERT_TRUE(future);
  EXPECT_EQ(future->kind, "stamp in the future");
  EXPECT_THAT(future->detail, HasSubstr("3.000 s ahead"));
  const auto past = check_header(header(80.0, "imu_link"), now, "imu_link", checks);
  ASSERT_TRUE(past);
  EXPECT_EQ(past->kind, "stamp in the past");
  const auto frame = check_header(header(100.0, "base"), now, "imu_link", checks);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->kind, "wrong frame");
  EXPECT_THAT(frame->detail, HasSubstr("'base', expected 'imu_link'"));
  EXPECT_FALSE(check_header(header(100.0, "base"), now, "", checks));                       // any frame
  EXPECT_FALSE(check_header(header(5000.0, "imu_link"), ros::Time(), "imu_link", checks));  // no clock yet
}

TEST(MessageChecks, ImuWithNanIsDropped) {
  sensor_msgs::Imu m;
  m.header = header(3.25, "imu_link");
  m.linear_acceleration.z = 9.81;
  const auto ok = to_imu(m);
  ASSERT_TRUE(std::holds_alternative<ImuSample>(ok));
  EXPECT_EQ(std::get<ImuSample>(ok).time, 3.25);
  EXPECT_EQ(std::get<ImuSample>(ok).specific_force.z(), 9.81);
  m.angular_velocity.y = std::nan("");
  EXPECT_EQ(rejection(to_imu(m)).kind, "non-finite field");
}

sensor_msgs::PointCloud2 cloud(const std::vector<float>& xyz) {
  sensor_msgs::PointCloud2 c;
  c.header = header(2.0, "velodyne");
  c.height = 1, c.width = static_cast<std::uint32_t>(xyz.size() / 3), c.point_step = 12;
  c.row_step = 12 * c.width;
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name, f.offset = static_cast<std::uint32_t>(4 * c.fields.size()), f.datatype = f.FLOAT32, f.count = 1;
    c.fields.push_back(f);
  }
  c.data.resize(4 * xyz.size());
  std::memcpy(c.data.data(), xyz.data(), c.data.size());
  return c;
}

TEST(MessageChecks, CloudsWithoutXyzOrFinitePointsAreDropped) {
  const auto ok = to_scan(cloud({1, 2, 3, std::nanf(""), 0, 0}), "/velodyne_points");
  ASSERT_TRUE(std::holds_alternative<LidarScan>(ok));
  EXPECT_EQ(std::get<LidarScan>(ok).points.size(), 1U);
  EXPECT_EQ(rejection(to_scan(cloud({std::nanf(""), 0, 0}), "/velodyne_points")).kind, "no finite point");
  sensor_msgs::PointCloud2 no_z = cloud({1, 2, 3});
  no_z.fields.pop_back();
  const Rejection r = rejection(to_scan(no_z, "/velodyne_points"));
  EXPECT_EQ(r.kind, "undecodable");
  EXPECT_THAT(r.detail, HasSubstr("/velodyne_points"));
}

TEST(MessageChecks, UnsupportedImageEncodingIsDropped) {
  sensor_msgs::Image m;
  m.header = header(1.0, "camera");
  m.width = 2, m.height = 2, m.step = 2, m.encoding = "mono8";
  m.data = {1, 2, 3, 4};
  const auto ok = to_frame(m, "/camera/image_raw");
  ASSERT_TRUE(std::holds_alternative<CameraFrame>(ok));
  EXPECT_EQ(std::get<CameraFrame>(ok).pixels, (std::vector<std::uint8_t>{1, 2, 3, 4}));
  m.encoding = "yuv422";
  const Rejection r = rejection(to_frame(m, "/camera/image_raw"));
  EXPECT_EQ(r.kind, "undecodable");
  EXPECT_THAT(r.detail, HasSubstr("yuv422"));
  sensor_msgs::CompressedImage c;
  c.header = m.header;
  c.format = "tiff";
  EXPECT_THAT(rejection(to_frame(c, "/camera/image_raw/compressed")).detail, HasSubstr("tiff"));
}

TEST(MessageChecks, DropsAreCountedPerTopic) {
  DropLog log(1e9);  // logs the first of each kind only
  log.drop("/imu/data", {"non-finite field", "x"});
  log.drop("/imu/data", {"non-finite field", "y"});
  log.drop("/imu/data", {"wrong frame", "z"});
  log.drop("/velodyne_points", {"no finite point", "w"});
  EXPECT_EQ(log.count("/imu/data"), 3U);
  EXPECT_EQ(log.count("/velodyne_points"), 1U);
  EXPECT_EQ(log.count("/camera/image_raw"), 0U);
  EXPECT_EQ(log.total(), 4U);
}

}  // namespace
}  // namespace fednav::ros_node
