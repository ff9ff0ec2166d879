#include <fednav/core/error.hpp>
#include <fednav/features/quality.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/sim/lidar_model.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world_yaml.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace fednav::features {
namespace {

/// A synthetic outdoor-like scene: ground, a wall with a corner and a few poles, densely sampled.
cloud::PointCloud scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cloud::PointCloud c;
  for (int i = 0; i < 12000; ++i) c.points.emplace_back(-10 + 20 * u(rng), -10 + 20 * u(rng), -1.5);  // ground
  for (int i = 0; i < 5000; ++i) c.points.emplace_back(-6 + 12 * u(rng), 6.0, -1.5 + 3 * u(rng));     // wall
  for (int i = 0; i < 3000; ++i) c.points.emplace_back(6.0, -2 + 8 * u(rng), -1.5 + 3 * u(rng));      // side wall
  const Eigen::Vector2d poles[] = {{2, 2}, {-3, 1}, {-1, -4}, {4, -5}, {-6, -2}};
  for (const auto& q : poles) {
    for (int i = 0; i < 400; ++i) {
      const double a = 2 * std::numbers::pi * u(rng);
      c.points.emplace_back(q.x() + 0.15 * std::cos(a), q.y() + 0.15 * std::sin(a), -1.5 + 2.0 * u(rng));
    }
  }
  for (int i = 0; i < 600; ++i) c.points.emplace_back(-2 + 0.6 * u(rng), 3 + 0.6 * u(rng), -1.5 + 0.6 * u(rng));  // box
  return c;
}

TEST(VoxelSift, FindsKeypointsOnInputPointsWithNormalisedDescriptors) {
  const cloud::PointCloud c = scene(1);
  const Keypoints k = detect_voxel_sift(c);
  ASSERT_GT(k.size(), 5u);
  ASSERT_EQ(k.source_index.size(), k.size());
  ASSERT_EQ(k.response.size(), k.size());
  ASSERT_EQ(k.descriptors.rows(), static_cast<Eigen::Index>(k.size()));
  ASSERT_EQ(k.descriptors.cols(), voxel_sift_descriptor_size(VoxelSiftConfig{}));
  for (std::size_t i = 0; i < k.size(); ++i) {
    EXPECT_EQ(k.points[i], c.points[k.source_index[i]]);
    const float n = k.descriptors.row(static_cast<Eigen::Index>(i)).norm();
    EXPECT_TRUE(std::fabs(n - 1.f) < 1e-4f || n == 0.f);
    EXPECT_GE(k.response[i], VoxelSiftConfig{}.contrast_threshold);
  }
  VoxelSiftConfig no_descriptors;
  no_descriptors.describe = false;
  const Keypoints bare = detect_voxel_sift(c, no_descriptors);
  EXPECT_EQ(bare.size(), k.size());
  EXPECT_EQ(bare.descriptors.cols(), 0);
}

TEST(VoxelSift, DescriptorIsInvariantToARigidMotion) {
  const cloud::PointCloud a = scene(2);
  const SE3 T(SO3::rot_z(0.7) * SO3::rot_x(0.05), Eigen::Vector3d(3.0, -1.0, 0.2));
  const cloud::PointCloud b = cloud::transformed(a, T);
  VoxelSiftConfig ca;
  ca.viewpoint = Eigen::Vector3d(0.5, -0.5, 0.0);
  VoxelSiftConfig cb = ca;
  cb.viewpoint = T * ca.viewpoint;
  // At the detector's own keypoints (blob-like, so their local frames are well defined).
  Keypoints ka = detect_voxel_sift(a, ca);
  ASSERT_GT(ka.size(), 5u);
  Keypoints kb;
  for (const auto& p : ka.points) kb.points.push_back(T * p);
  kb.descriptors = describe_voxel_sift(b, kb.points, cb);
  // Voxels cut the moved cloud differently, so descriptors agree closely, not exactly.
  std::vector<float> agreement;
  for (Eigen::Index i = 0; i < ka.descriptors.rows(); ++i)
    agreement.push_back(ka.descriptors.row(i).dot(kb.descriptors.row(i)));
  std::sort(agreement.begin(), agreement.end());
  EXPECT_GT(agreement[agreement.size() / 2], 0.65f);
  // And a keypoint's own partner is its best match far more often than chance (1 in N): the
  // keypoints here are blobs of one random ground, so unrelated descriptors are alike too.
  int own_best = 0;
  for (Eigen::Index i = 0; i < ka.descriptors.rows(); ++i) {
    Eigen::Index best = 0;
    (kb.descriptors * ka.descriptors.row(i).transpose()).maxCoeff(&best);
    own_best += best == i;
  }
  EXPECT_GT(3 * own_best, static_cast<int>(ka.descriptors.rows())) << own_best << " of " << ka.descriptors.rows();
}

TEST(VoxelSift, RepeatsOnARealScanTurnedAndMovedWithNoise) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud a = io::read_cloud(test::shared_data("lidar/sad_16line_ring/first.pcd"));
  const SE3 T(SO3::rot_z(30.0 * std::numbers::pi / 180.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  cloud::PointCloud b = cloud::transformed(a, T);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : b.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  VoxelSiftConfig cb;
  cb.viewpoint = T * Eigen::Vector3d::Zero();
  const Keypoints ka = detect_voxel_sift(a);
  const Keypoints kb = detect_voxel_sift(b, cb);
  ASSERT_GT(ka.size(), 30u);
  const Repeatability r = repeatability(ka, kb, T, a, b);
  EXPECT_GT(r.corrected, 0.4) << "raw " << r.raw << " chance " << r.chance;
  EXPECT_LT(r.chance, 0.2);
  const MatchPrecision m = match_precision(ka, kb, T);
  EXPECT_GT(m.precision, 0.2);
}

/// Repeatability of the detector with `config` on sad_16line_ring/first.pcd and the same scan moved by
/// T with 1 cm noise (as bench_keypoints' synthetic pairs).
Repeatability real_scan_repeatability(const SE3& T, VoxelSiftConfig config) {
  const cloud::PointCloud a = io::read_cloud(test::shared_data("lidar/sad_16line_ring/first.pcd"));
  cloud::PointCloud b = cloud::transformed(a, T);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : b.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  config.describe = false;
  VoxelSiftConfig cb = config;
  cb.viewpoint = T * config.viewpoint;
  return repeatability(detect_voxel_sift(a, config), detect_voxel_sift(b, cb), T, a, b);
}

TEST(VoxelSift, PointMassRepeatsBetterThanOccupancyOnARealScan) {
  // Point counts make M (nearly) the Gaussian sum over the points themselves, whatever the grid:
  // turning the scan moves the samples, not the function. Occupancy changes with how the grid
  // cuts the surfaces, so its keypoints come and go. PCL's ISSKeypoint3D reaches 0.60 here
  // (docs/features_table.md).
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const SE3 T(SO3::rot_z(30.0 * std::numbers::pi / 180.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  VoxelSiftConfig points;
  ASSERT_EQ(points.mass, VoxelMass::points);  // the default
  VoxelSiftConfig occupancy;
  occupancy.mass = VoxelMass::occupancy;
  const Repeatability rp = real_scan_repeatability(T, points);
  const Repeatability ro = real_scan_repeatability(T, occupancy);
  EXPECT_GT(rp.corrected, 0.62) << "raw " << rp.raw << " chance " << rp.chance;
  EXPECT_GT(rp.corrected, ro.corrected + 0.1) << "occupancy: " << ro.corrected;
}

TEST(VoxelSift, KeypointsStayWhenTheGridCutsTheScanDifferently) {
  // A shift by a fraction of a voxel moves every point relative to the voxel faces: with point
  // mass the keypoints move with the cloud.
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const SE3 T(SO3{}, Eigen::Vector3d(0.11, 0.07, 0.05));
  const Repeatability r = real_scan_repeatability(T, VoxelSiftConfig{});
  EXPECT_GT(r.corrected, 0.7) << "raw " << r.raw << " chance " << r.chance;
}

/// A 16-line scan in the built-in office world's corridor (bench_keypoints' corridor scan).
cloud::PointCloud corridor_scan() {
  const sim::World world = sim::load_world("office");
  const auto caster = sim::make_ray_caster(world);
  sim::LidarModelConfig model;
  model.motion_distortion = false;
  sim::LidarSimulator lidar(world, *caster, io::LidarInfo{}, model, 21);
  const SE3 pose(SO3{}, Eigen::Vector3d(5.0, 11.25, 0.45));
  cloud::PointCloud c;
  for (const auto& p : lidar.scan(0.0, [&](Time) { return pose; }).points) c.points.emplace_back(p.x, p.y, p.z);
  return c;
}

TEST(VoxelSift, KeypointsDoNotDependOnTheSensorsHeading) {
  // The grid is laid along the scene's dominant walls, so turning the sensor does not change how
  // the grid cuts them. With the cloud's own axes, a corridor turned 45° is cut obliquely along
  // its whole length and its few corners' keypoints change.
  const cloud::PointCloud a = corridor_scan();
  const SE3 T(SO3::rot_z(45.0 * std::numbers::pi / 180.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  cloud::PointCloud b = cloud::transformed(a, T);
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : b.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const auto corrected = [&](bool align) {
    VoxelSiftConfig ca;
    ca.align_grid = align;
    ca.describe = false;
    VoxelSiftConfig cb = ca;
    cb.viewpoint = T * Eigen::Vector3d::Zero();
    return repeatability(detect_voxel_sift(a, ca), detect_voxel_sift(b, cb), T, a, b).corrected;
  };
  const double aligned = corrected(true), own_axes = corrected(false);
  EXPECT_GT(aligned, 0.65);  // the simulated scan's own range noise and mixed edge points (sim/lidar_model.hpp)
  EXPECT_GT(aligned, own_axes + 0.3) << "own axes: " << own_axes;
}

TEST(VoxelSift, DegenerateCloudsGiveNoKeypoints) {
  EXPECT_TRUE(detect_voxel_sift(cloud::PointCloud{}).empty());
  cloud::PointCloud single;
  single.points = {{1, 2, 3}};
  EXPECT_TRUE(detect_voxel_sift(single).empty());
  cloud::PointCloud nan;
  nan.points.assign(100, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const Keypoints k = detect_voxel_sift(nan);
  EXPECT_TRUE(k.empty());
  EXPECT_EQ(k.descriptors.cols(), voxel_sift_descriptor_size(VoxelSiftConfig{}));
}

TEST(VoxelSift, KilometreSpreadCloudIsHandledInBoundedMemoryOrRefused) {
  // 2 km wide: 8,000 voxels per axis, a dense grid would hold 5e11 cells; the sparse grid holds 2,000.
  cloud::PointCloud spread;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (int i = 0; i < 2000; ++i) spread.points.emplace_back(u(rng), u(rng), 0.01 * u(rng));
  EXPECT_NO_THROW((void)detect_voxel_sift(spread));
  // Beyond 2^21 voxels on an axis the grid refuses with a clear error.
  cloud::PointCloud huge;
  huge.points = {{0, 0, 0}, {1e6, 0, 0}};
  EXPECT_THROW((void)detect_voxel_sift(huge), Error);
  VoxelSiftConfig small;
  small.max_voxels = 100;
  EXPECT_THROW((void)detect_voxel_sift(spread, small), Error);
}

TEST(VoxelSift, RejectsBadConfiguration) {
  const cloud::PointCloud c = scene(5);
  const auto bad = [&](auto mutate) {
    VoxelSiftConfig config;
    mutate(config);
    EXPECT_THROW((void)detect_voxel_sift(c, config), Error);
  };
  bad([](VoxelSiftConfig& x) { x.voxel_size = 0.0; });
  bad([](VoxelSiftConfig& x) { x.voxel_size = std::numeric_limits<double>::quiet_NaN(); });
  bad([](VoxelSiftConfig& x) { x.levels = 3; });
  bad([](VoxelSiftConfig& x) { x.base_scale = -1.0; });
  bad([](VoxelSiftConfig& x) { x.edge_ratio = 0.5; });
  bad([](VoxelSiftConfig& x) { x.descriptor_bins = 1; });
}

}  // namespace
}  // namespace fednav::features
