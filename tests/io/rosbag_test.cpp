// ROS 1 bags as datasets: the real lz4 PointCloud2 bag (embag) against a second decoding path, the
// real Husky bag (IMU, wheel odometry, GPS), a bag written here and read back, and bad bags.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#if FEDNAV_HAVE_ROSBAG
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_msgs/TFMessage.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#endif

#include <cmath>
#include <filesystem>
#include <fstream>
#include <variant>
#include <vector>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

#define FEDNAV_REQUIRE_ROSBAG()                                                            \
  do {                                                                                     \
    if (!rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support"; \
  } while (0)

TEST(NoRosbagSupport, ABagIsAClearError) {
  if (rosbag_supported()) GTEST_SKIP() << "built with ROS 1 bag support";
  const std::string dir = test::scratch_dir("rosbag_without");
  const std::string bag = dir + "/x.bag";
  std::ofstream(bag) << "#ROSBAG V2.0\n";
  try {
    (void)Dataset::open(bag);
    FAIL() << "opened";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fednav was built without ROS 1 bag support"));
  }
}

#if FEDNAV_HAVE_ROSBAG

const char* const kEmbag = "ros/embag_lz4_pointcloud2/test.bag";
const char* const kHusky = "fusion/husky_imu_wheelodom_gps_rl_test1/test1.bag";

// The clouds of a topic decoded independently, through sensor_msgs' own field iterators.
std::vector<std::vector<LidarPoint>> reference_clouds(const std::string& path, const std::string& topic,
                                                      std::vector<double>& stamps) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<std::vector<LidarPoint>> clouds;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    sensor_msgs::PointCloud2 msg = *m.instantiate<sensor_msgs::PointCloud2>();
    stamps.push_back(from_nanoseconds(static_cast<std::int64_t>(msg.header.stamp.toNSec())));
    std::vector<LidarPoint> points;
    sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
    for (; x != x.end(); ++x, ++y, ++z) {
      if (std::isfinite(*x) && std::isfinite(*y) && std::isfinite(*z)) points.push_back({*x, *y, *z, 0, 0, 0});
    }
    clouds.push_back(points);
  }
  return clouds;
}

TEST(Rosbag, ReadsTheRealLz4PointCloudBag) {
  FEDNAV_REQUIRE_ROSBAG();
  FEDNAV_REQUIRE_SHARED_DATA(kEmbag);
  const std::string path = test::shared_data(kEmbag);
  const Dataset d = Dataset::open(path);
  EXPECT_EQ(d.layout(), DatasetLayout::rosbag);
  EXPECT_EQ(d.lidar_format(), ScanFormat::rosbag);
  // MANIFEST.md: five /luminar_pointcloud clouds over 0.36 s of bag time (0.40 s of header
  // stamps); /base_pose_ground_truth (Odometry) x 5.
  ASSERT_EQ(d.lidar_index().size(), 5U);
  EXPECT_NEAR(d.lidar_index().back().time - d.lidar_index().front().time, 0.38, 0.03);
  EXPECT_EQ(d.groundtruth().size(), 5U);
  EXPECT_TRUE(d.imu().empty());
  EXPECT_TRUE(d.odometry().empty());
  EXPECT_THAT(d.notes(), Contains(HasSubstr("/base_scan (sensor_msgs/LaserScan)")));
  ASSERT_TRUE(d.sensors().lidar.has_value());

  std::vector<double> stamps;
  const auto reference = reference_clouds(path, "/luminar_pointcloud", stamps);
  ASSERT_EQ(reference.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(d.lidar_index()[i].time, stamps[i], 1e-6);
    const LidarScan scan = d.load_lidar_scan(i);
    EXPECT_EQ(scan.time, d.lidar_index()[i].time);
    ASSERT_EQ(scan.points.size(), reference[i].size()) << "scan " << i;
    EXPECT_GT(scan.points.size(), 1000U);
    for (std::size_t k = 0; k < scan.points.size(); k += 97) {
      EXPECT_EQ(scan.points[k].x, reference[i][k].x);
      EXPECT_EQ(scan.points[k].y, reference[i][k].y);
      EXPECT_EQ(scan.points[k].z, reference[i][k].z);
    }
  }
  // Loading out of order and twice gives the same scan.
  EXPECT_EQ(d.load_lidar_scan(3).points.size(), d.load_lidar_scan(3).points.size());
  EXPECT_EQ(d.load_lidar_scan(0).points.front().x, reference[0].front().x);
}

// (How long opening takes is measured outside the tests; docs/io.md quotes it.)
TEST(Rosbag, ReadsTheRealHuskyBag) {
  FEDNAV_REQUIRE_ROSBAG();
  FEDNAV_REQUIRE_SHARED_DATA(kHusky);
  const std::string path = test::shared_data(kHusky);
  const Dataset d = Dataset::open(path);
  // MANIFEST.md: /imu/data 11865 at 30 Hz, /husky_velocity_controller/odom 3952 at 10 Hz, /fix 989, 395.3 s.
  ASSERT_EQ(d.imu().size(), 11865U);
  ASSERT_EQ(d.odometry().size(), 3952U);
  ASSERT_EQ(d.gnss().size(), 989U);
  EXPECT_TRUE(d.groundtruth().empty());
  EXPECT_TRUE(d.lidar_index().empty());
  EXPECT_TRUE(d.camera_index().empty());
  ASSERT_TRUE(d.sensors().imu.has_value());
  EXPECT_NEAR(d.sensors().imu->rate_hz, 30.0, 0.5);
  EXPECT_NEAR(d.imu().back().time - d.imu().front().time, 395.3, 0.5);
  EXPECT_NEAR(d.imu().front().time, 1432235498.0, 1.0);

  // First values against a direct reading of the same messages.
  rosbag::Bag bag(test::shared_data(kHusky), rosbag::bagmode::Read);
  const auto first = [&](const std::string& topic) { return *rosbag::View(bag, rosbag::TopicQuery(topic)).begin(); };
  const auto imu = first("/imu/data").instantiate<sensor_msgs::Imu>();
  EXPECT_EQ(d.imu().front().time, from_nanoseconds(static_cast<std::int64_t>(imu->header.stamp.toNSec())));
  EXPECT_EQ(d.imu().front().angular_velocity.x(), imu->angular_velocity.x);
  EXPECT_EQ(d.imu().front().specific_force.y(), imu->linear_acceleration.y);
  EXPECT_NEAR(d.imu().front().specific_force.norm(), 9.8, 0.3);
  // the AHRS orientation of every message, and noise densities σ/√rate from the covariances
  ASSERT_EQ(d.imu_orientation().size(), 11865U);
  const Eigen::Quaterniond q(imu->orientation.w, imu->orientation.x, imu->orientation.y, imu->orientation.z);
  EXPECT_LT(d.imu_orientation().front().R_ref_imu.quaternion().angularDistance(q.normalized()), 1e-9);
  EXPECT_EQ(d.imu_orientation().front().covariance(2, 2), imu->orientation_covariance[8]);
  EXPECT_NEAR(d.sensors().imu->accelerometer_noise_density, 0.0179, 2e-4);  // √(9.604e-3 / 30 Hz)
  EXPECT_NEAR(d.sensors().imu->gyroscope_noise_density, 0.00365, 5e-5);     // √(4e-4 / 30 Hz)
  EXPECT_FALSE(d.sensors().odometry.has_value()) << "no /tf_static, no sensors.yaml";
  EXPECT_THAT(d.notes(), Contains(HasSubstr("odometry: frame 'base_link' not related to the body frame")));
  const auto odom = first("/husky_velocity_controller/odom").instantiate<nav_msgs::Odometry>();
  EXPECT_EQ(d.odometry().front().linear_velocity.x(), odom->twist.twist.linear.x);
  EXPECT_EQ(d.odometry().front().twist_covariance(0, 0), odom->twist.covariance[0]);
  EXPECT_EQ(d.odometry().front().T_odom_child.translation().x(), odom->pose.pose.position.x);
  const auto fix = first("/fix").instantiate<sensor_msgs::NavSatFix>();
  EXPECT_EQ(d.gnss().front().latitude_deg, fix->latitude);
  EXPECT_EQ(d.gnss().front().longitude_deg, fix->longitude);
  EXPECT_NEAR(d.gnss().front().latitude_deg, 42.376, 0.01);
  EXPECT_NEAR(d.gnss().front().longitude_deg, -71.147, 0.01);
  EXPECT_EQ(d.gnss().front().status, GnssFix::Status::sbas_fix);
  EXPECT_NEAR(d.gnss().front().position_covariance(0, 0), 0.8, 0.5);
  EXPECT_THAT(d.notes(), Contains(HasSubstr("no sensor_msgs/PointCloud2 topic")));
}

// A small bag written here: IMU, two clouds (Velodyne and Ouster point layouts), an image, a
// compressed image, odometry, a fix, ground truth, and /tf_static.
sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
  return f;
}

ros::Time stamp(double t) { return ros::Time(t); }

template <typename T>
void put(std::vector<std::uint8_t>& data, std::size_t at, T value) {
  std::memcpy(data.data() + at, &value, sizeof(T));
}

sensor_msgs::PointCloud2 velodyne_cloud(double t) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp(t);
  c.header.frame_id = "velodyne";
  c.height = 1, c.width = 3, c.point_step = 22, c.row_step = 66, c.is_dense = true;
  using F = sensor_msgs::PointField;
  c.fields = {field("x", 0, F::FLOAT32),          field("y", 4, F::FLOAT32),    field("z", 8, F::FLOAT32),
              field("intensity", 12, F::FLOAT32), field("ring", 16, F::UINT16), field("time", 18, F::FLOAT32)};
  c.data.resize(66);
  for (int k = 0; k < 3; ++k) {
    put<float>(c.data, 22 * k + 0, 1.5f + k);
    put<float>(c.data, 22 * k + 4, -2.25f * k);
    put<float>(c.data, 22 * k + 8, 0.125f);
    put<float>(c.data, 22 * k + 12, 10.0f * k);
    put<std::uint16_t>(c.data, 22 * k + 16, static_cast<std::uint16_t>(k + 5));
    put<float>(c.data, 22 * k + 18, 0.01f * k);
  }
  return c;
}

sensor_msgs::PointCloud2 ouster_cloud(double t) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp(t);
  c.header.frame_id = "os_sensor";
  c.height = 2, c.width = 1, c.point_step = 24, c.row_step = 24, c.is_dense = false;
  using F = sensor_msgs::PointField;
  c.fields = {field("x", 0, F::FLOAT32), field("y", 4, F::FLOAT32),   field("z", 8, F::FLOAT32),
              field("t", 12, F::UINT32), field("ring", 16, F::UINT8), field("reflectivity", 18, F::UINT16)};
  c.data.assign(48, 0);
  put<float>(c.data, 0, 3.0f);
  put<std::uint32_t>(c.data, 12, 50'000'000u);  // 50 ms
  put<std::uint8_t>(c.data, 16, 7);
  put<float>(c.data, 24, std::nanf(""));  // no return: dropped
  return c;
}

sensor_msgs::Imu imu_message(double t, double k) {
  sensor_msgs::Imu m;
  m.header.stamp = stamp(t);
  m.header.frame_id = "imu_link";
  m.angular_velocity.x = 0.1 * k, m.angular_velocity.y = -0.2, m.angular_velocity.z = 0.3;
  m.linear_acceleration.x = 0.5, m.linear_acceleration.y = k, m.linear_acceleration.z = 9.81;
  return m;
}

sensor_msgs::Image rgb_image(double t) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(t);
  m.header.frame_id = "camera";
  m.width = 2, m.height = 2, m.encoding = "rgb8", m.step = 8;  // 2 bytes of row padding
  m.data = {255, 0, 0, 0, 255, 0, 9, 9, 0, 0, 255, 100, 100, 100, 9, 9};
  return m;
}

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, double x) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent, t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.rotation.z = std::sqrt(0.5), t.transform.rotation.w = std::sqrt(0.5);  // 90° about z
  return t;
}

std::string write_test_bag(const std::string& dir, rosbag::CompressionType compression) {
  const std::string path = dir + "/small.bag";
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  tf2_msgs::TFMessage tf;
  tf.transforms = {transform("imu_link", "base", 1.0), transform("base", "velodyne", 2.0)};
  tf.transforms[0].header.stamp = stamp(100.0);
  bag.write("/tf_static", stamp(100.0), tf);
  for (int k = 0; k < 5; ++k) bag.write("/imu", stamp(100.0 + 0.01 * k), imu_message(100.0 + 0.01 * k, k));
  bag.write("/velodyne_points", stamp(100.02), velodyne_cloud(100.02));
  bag.write("/velodyne_points", stamp(100.05), velodyne_cloud(100.05));
  bag.write("/z_os/points", stamp(100.03), ouster_cloud(100.03));
  bag.write("/camera/image", stamp(100.04), rgb_image(100.04));
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp(100.01);
  odom.header.frame_id = "odom", odom.child_frame_id = "base";
  odom.pose.pose.position.x = 4.0, odom.pose.pose.orientation.w = 1.0;
  odom.twist.twist.linear.x = 0.7, odom.twist.twist.angular.z = -0.1;
  odom.twist.covariance[0] = 0.01, odom.pose.covariance[35] = 0.02;
  bag.write("/odom", stamp(100.01), odom);
  sensor_msgs::NavSatFix fix;
  fix.header.stamp = stamp(100.02);
  fix.latitude = 48.1, fix.longitude = 11.5, fix.altitude = 520.0;
  fix.position_covariance = {1, 0, 0, 0, 2, 0, 0, 0, 4};
  fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  bag.write("/fix", stamp(100.02), fix);
  geometry_msgs::PoseStamped pose;
  pose.header.stamp = stamp(100.0);
  pose.header.frame_id = "world";
  pose.pose.position.z = 1.25, pose.pose.orientation.w = 1.0;
  bag.write("/vicon/pose", stamp(100.0), pose);
  bag.close();
  return path;
}

TEST(Rosbag, WrittenBagReadsBackExactly) {
  FEDNAV_REQUIRE_ROSBAG();
  for (const auto compression :
       {rosbag::compression::Uncompressed, rosbag::compression::LZ4, rosbag::compression::BZ2}) {
    SCOPED_TRACE(static_cast<int>(compression));
    const std::string path = write_test_bag(test::scratch_dir("rosbag_roundtrip"), compression);
    const Dataset d = Dataset::open(path);
    ASSERT_EQ(d.imu().size(), 5U);
    EXPECT_EQ(d.imu()[3].time, from_nanoseconds(static_cast<std::int64_t>(ros::Time(100.03).toNSec())));
    EXPECT_EQ(d.imu()[3].angular_velocity, Eigen::Vector3d(0.1 * 3, -0.2, 0.3));
    EXPECT_EQ(d.imu()[3].specific_force, Eigen::Vector3d(0.5, 3, 9.81));

    // Two PointCloud2 topics: the first by name (/velodyne_points) is used, with a note.
    EXPECT_THAT(d.notes(), Contains(HasSubstr("/velodyne_points, /z_os/points; /velodyne_points used")));
    ASSERT_EQ(d.lidar_index().size(), 2U);
    EXPECT_EQ(d.lidar_index()[1].time, from_nanoseconds(static_cast<std::int64_t>(ros::Time(100.05).toNSec())));
    const LidarScan scan = d.load_lidar_scan(1);
    ASSERT_EQ(scan.points.size(), 3U);
    for (int k = 0; k < 3; ++k) {
      const LidarPoint& p = scan.points[static_cast<std::size_t>(k)];
      EXPECT_EQ(p.x, 1.5f + k);
      EXPECT_EQ(p.y, -2.25f * k);
      EXPECT_EQ(p.z, 0.125f);
      EXPECT_EQ(p.intensity, 10.0f * k);
      EXPECT_EQ(p.ring, k + 5);
      EXPECT_EQ(p.time_offset, 0.01f * k);
    }
    // T_imu_velodyne from /tf_static: two 90° turns about z and the translations (1, 0, 0), (2, 0, 0).
    ASSERT_TRUE(d.sensors().lidar.has_value());
    const SE3& T = d.sensors().lidar->T_body_sensor;
    EXPECT_LT((T.translation() - Eigen::Vector3d(1.0, 2.0, 0.0)).norm(), 1e-12);
    EXPECT_LT((T.rotation().matrix() * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitX()).norm(), 1e-12);
    // The camera frame is not in /tf_static: identity, with a note.
    EXPECT_THAT(d.notes(), Contains(HasSubstr("camera: frame 'camera' not related")));

    ASSERT_EQ(d.camera_index().size(), 1U);
    const CameraFrame image = d.load_camera_frame(0);
    ASSERT_EQ(image.width, 2);
    ASSERT_EQ(image.height, 2);
    EXPECT_EQ(image.pixels, (std::vector<std::uint8_t>{76, 150, 29, 100}));  // BT.601 grey of red, green, blue, grey

    ASSERT_EQ(d.odometry().size(), 1U);
    EXPECT_EQ(d.odometry()[0].T_odom_child.translation(), Eigen::Vector3d(4.0, 0.0, 0.0));
    EXPECT_EQ(d.odometry()[0].linear_velocity, Eigen::Vector3d(0.7, 0.0, 0.0));
    EXPECT_EQ(d.odometry()[0].angular_velocity, Eigen::Vector3d(0.0, 0.0, -0.1));
    EXPECT_EQ(d.odometry()[0].twist_covariance(0, 0), 0.01);
    EXPECT_EQ(d.odometry()[0].pose_covariance(5, 5), 0.02);
    ASSERT_EQ(d.gnss().size(), 1U);
    EXPECT_EQ(d.gnss()[0].latitude_deg, 48.1);
    EXPECT_EQ(d.gnss()[0].position_covariance.diagonal(), Eigen::Vector3d(1, 2, 4));
    EXPECT_EQ(d.gnss()[0].covariance_type, GnssFix::CovarianceType::diagonal_known);
    ASSERT_EQ(d.groundtruth().size(), 1U);
    EXPECT_EQ(d.groundtruth()[0].T_world_body.translation(), Eigen::Vector3d(0.0, 0.0, 1.25));

    // The stream merges IMU, scans and the image by time; its IMU is read from the bag again, through
    // the bag the scans are read from, interleaved with them.
    DatasetOptions options;
    options.bag_held_bytes = 0;  // the IMU read from the bag at each pass
    const Dataset fresh = Dataset::open(path, options);
    auto stream = fresh.stream();
    std::size_t items = 0;
    std::vector<ImuSample> streamed;
    while (const auto m = stream.next()) {
      ++items;
      if (const auto* imu = std::get_if<ImuSample>(&*m)) streamed.push_back(*imu);
    }
    EXPECT_EQ(items, 5U + 2U + 1U);
    ASSERT_EQ(streamed.size(), d.imu().size());
    for (std::size_t k = 0; k < streamed.size(); ++k) EXPECT_EQ(streamed[k].specific_force, d.imu()[k].specific_force);
  }
}

// Every small topic of the real Husky bag read from the bag at each pass (nothing held) gives the
// samples the held series give, pass after pass, interleaved with each other.
TEST(Rosbag, StreamedSeriesEqualTheHeldOnes) {
  FEDNAV_REQUIRE_ROSBAG();
  FEDNAV_REQUIRE_SHARED_DATA(kHusky);
  const Dataset held = Dataset::open(test::shared_data(kHusky));
  DatasetOptions options;
  options.bag_held_bytes = 0;
  const Dataset streamed = Dataset::open(test::shared_data(kHusky), options);
  ASSERT_EQ(streamed.imu_series().size(), held.imu().size());
  ASSERT_EQ(streamed.odometry_series().size(), held.odometry().size());
  ASSERT_EQ(streamed.gnss_series().size(), held.gnss().size());
  ASSERT_EQ(streamed.imu_orientation_series().size(), held.imu_orientation().size());
  for (int pass = 0; pass < 2; ++pass) {
    const auto imu = streamed.imu_series().reader();
    const auto odometry = streamed.odometry_series().reader();
    const auto gnss = streamed.gnss_series().reader();
    std::size_t k = 0;
    for (const ImuSample& expected : held.imu()) {
      const std::optional<ImuSample> got = imu->next();
      ASSERT_TRUE(got) << k;
      ASSERT_EQ(got->time, expected.time) << k;
      ASSERT_EQ(got->specific_force, expected.specific_force) << k;
      if (k < held.odometry().size()) {
        ASSERT_EQ(odometry->next()->linear_velocity, held.odometry()[k].linear_velocity);
      }
      if (k < held.gnss().size()) {
        ASSERT_EQ(gnss->next()->latitude_deg, held.gnss()[k].latitude_deg);
      }
      ++k;
    }
    EXPECT_FALSE(imu->next());
  }
  EXPECT_EQ(streamed.imu_orientation_series().first()->R_ref_imu.quaternion().coeffs(),
            held.imu_orientation().front().R_ref_imu.quaternion().coeffs());
}

TEST(Rosbag, TopicsOptionChoosesTheOusterCloud) {
  FEDNAV_REQUIRE_ROSBAG();
  const std::string path = write_test_bag(test::scratch_dir("rosbag_topics"), rosbag::compression::Uncompressed);
  DatasetOptions options;
  options.topics.lidar = "/z_os/points";
  const Dataset d = Dataset::open(path, options);
  ASSERT_EQ(d.lidar_index().size(), 1U);
  const LidarScan scan = d.load_lidar_scan(0);
  ASSERT_EQ(scan.points.size(), 1U);  // the NaN point is dropped
  EXPECT_EQ(scan.points[0].x, 3.0f);
  EXPECT_EQ(scan.points[0].ring, 7);
  EXPECT_FLOAT_EQ(scan.points[0].time_offset, 0.05f);  // Ouster t: ns after the header stamp
  EXPECT_THAT(d.notes(), Contains(HasSubstr("fields not used: reflectivity")));

  options.topics.lidar = "/nope";
  EXPECT_THROW((void)Dataset::open(path, options), FileError);
  options.topics.lidar = "/imu";
  try {
    (void)Dataset::open(path, options);
    FAIL() << "opened";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/imu (DatasetOptions::topics.lidar) is a sensor_msgs/Imu"));
  }
}

// Opens a bag that must fail; returns the message.
std::string open_error(const std::string& path) {
  try {
    (void)Dataset::open(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "opened";
}

TEST(Rosbag, BadMessagesAreErrorsNamingFileAndTopic) {
  FEDNAV_REQUIRE_ROSBAG();
  const std::string dir = test::scratch_dir("rosbag_bad");
  {
    rosbag::Bag bag(dir + "/back.bag", rosbag::bagmode::Write);
    bag.write("/imu", stamp(10.0), imu_message(10.0, 0));
    bag.write("/imu", stamp(10.1), imu_message(9.9, 1));  // header stamp goes back
  }
  EXPECT_THAT(open_error(dir + "/back.bag"), HasSubstr(dir + "/back.bag: topic /imu: header stamps go back"));
  {
    rosbag::Bag bag(dir + "/noxyz.bag", rosbag::bagmode::Write);
    sensor_msgs::PointCloud2 c = velodyne_cloud(1.0);
    c.fields.erase(c.fields.begin() + 1);  // no y
    bag.write("/points", stamp(1.0), c);
  }
  EXPECT_THAT(open_error(dir + "/noxyz.bag"), HasSubstr("topic /points, message 0: PointCloud2 without x, y, z"));
  {
    rosbag::Bag bag(dir + "/yuv.bag", rosbag::bagmode::Write);
    sensor_msgs::Image m = rgb_image(1.0);
    m.encoding = "yuv422";
    bag.write("/cam", stamp(1.0), m);
  }
  EXPECT_THAT(open_error(dir + "/yuv.bag"),
              HasSubstr("topic /cam, message 0: image encoding 'yuv422' is not supported"));
  {
    rosbag::Bag bag(dir + "/jpeg.bag", rosbag::bagmode::Write);
    sensor_msgs::CompressedImage m;
    m.header.stamp = stamp(1.0);
    m.format = "jpeg";
    m.data = {1, 2, 3};
    bag.write("/cam/compressed", stamp(1.0), m);
  }
  EXPECT_THAT(open_error(dir + "/jpeg.bag"), HasSubstr("topic /cam/compressed, message 0: cannot decode"));
  std::ofstream(dir + "/text.bag") << "not a bag\n";
  EXPECT_THAT(open_error(dir + "/text.bag"), HasSubstr(dir + "/text.bag: cannot open the ROS 1 bag"));
}

TEST(Rosbag, CompressedPngImagesDecode) {
  FEDNAV_REQUIRE_ROSBAG();
  const std::string dir = test::scratch_dir("rosbag_png");
  cv::Mat grey(3, 4, CV_8UC1);
  for (int k = 0; k < 12; ++k) grey.data[k] = static_cast<std::uint8_t>(20 * k);
  sensor_msgs::CompressedImage m;
  m.header.stamp = stamp(5.0);
  m.format = "mono8; png compressed";
  cv::imencode(".png", grey, m.data);
  {
    rosbag::Bag bag(dir + "/png.bag", rosbag::bagmode::Write);
    bag.write("/cam/compressed", stamp(5.0), m);
  }
  const Dataset d = Dataset::open(dir + "/png.bag");
  ASSERT_EQ(d.camera_index().size(), 1U);
  const CameraFrame f = d.load_camera_frame(0);
  ASSERT_EQ(f.width, 4);
  ASSERT_EQ(f.height, 3);
  EXPECT_EQ(f.pixels, std::vector<std::uint8_t>(grey.data, grey.data + 12));
  ASSERT_TRUE(d.sensors().camera.has_value());
  EXPECT_EQ(d.sensors().camera->width, 4);
}

// A truncated copy of the real Husky bag: a clear error naming the file, or its readable prefix
// with a note saying so; never a crash.
TEST(Rosbag, TruncatedBagIsAClearErrorOrAReadablePrefix) {
  FEDNAV_REQUIRE_ROSBAG();
  FEDNAV_REQUIRE_SHARED_DATA(kHusky);
  const std::string dir = test::scratch_dir("rosbag_truncated");
  const std::string path = dir + "/half.bag";
  const auto size = fs::file_size(test::shared_data(kHusky));
  {
    std::ifstream in(test::shared_data(kHusky), std::ios::binary);
    std::vector<char> bytes(size / 2);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    const Dataset d = Dataset::open(path);
    EXPECT_THAT(d.notes(), Contains(HasSubstr("damaged")));
    EXPECT_LT(d.imu().size(), 11865U);
    DatasetOptions streamed;
    streamed.bag_held_bytes = 0;
    const Dataset s = Dataset::open(path, streamed);
    EXPECT_EQ(s.imu().size(), d.imu().size()) << "a pass ends where the pass at open ended";
    EXPECT_EQ(s.odometry().size(), d.odometry().size());
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

// The lz4 bag with bytes overwritten inside a chunk: an error naming the file or a note.
TEST(Rosbag, CorruptedChunkIsAClearErrorOrANote) {
  FEDNAV_REQUIRE_ROSBAG();
  FEDNAV_REQUIRE_SHARED_DATA(kEmbag);
  const std::string dir = test::scratch_dir("rosbag_corrupted");
  const std::string path = dir + "/corrupted.bag";
  fs::copy_file(test::shared_data(kEmbag), path);
  fs::permissions(path, fs::perms::owner_write, fs::perm_options::add);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path) / 2));
    const std::string garbage(4096, '\x5a');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  try {
    const Dataset d = Dataset::open(path);
    for (std::size_t i = 0; i < d.lidar_index().size(); ++i) {
      try {
        (void)d.load_lidar_scan(i);
      } catch (const FileError& e) {
        EXPECT_THAT(e.what(), HasSubstr(path));
      }
    }
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

#endif  // FEDNAV_HAVE_ROSBAG

}  // namespace
}  // namespace fednav::io
