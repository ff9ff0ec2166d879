#include <fednav/lidar/scan_points.hpp>
#include <fednav/lidar/voxel_map.hpp>

#include <fednav/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

namespace fednav::lidar {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> out(n);
  for (auto& p : out) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return out;
}

TEST(VoxelMap, NearestMatchesBruteForceWithinOneVoxel) {
  VoxelMapConfig config;
  config.voxel_size = 0.5;
  config.max_points_per_voxel = 1000;  // keep every point, so brute force sees the same set
  VoxelMap map(config);
  const auto points = random_points(5000, 3.0, 1);
  map.add(points);
  ASSERT_EQ(map.num_points(), points.size());
  const auto queries = random_points(500, 3.5, 2);
  for (const auto& q : queries) {
    double best = 0.5 * 0.5;  // the search is exact up to one voxel
    const Eigen::Vector3d* expected = nullptr;
    for (const auto& p : points) {
      if ((p - q).squaredNorm() < best) {
        best = (p - q).squaredNorm();
        expected = &p;
      }
    }
    const auto found = map.nearest(q, 0.5);
    ASSERT_EQ(found.has_value(), expected != nullptr);
    if (found) {
      EXPECT_EQ(found->point, *expected);
      EXPECT_DOUBLE_EQ(found->squared_distance, best);
    }
  }
}

TEST(VoxelMap, KeepsAtMostMaxPointsPerVoxel) {
  VoxelMapConfig config;
  config.voxel_size = 1.0;
  config.max_points_per_voxel = 7;
  VoxelMap map(config);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(0.5 + 0.001 * i, 0.5, 0.5);
  map.add(points);
  map.add(points);
  EXPECT_EQ(map.num_voxels(), 1u);
  EXPECT_EQ(map.num_points(), 7u);
}

TEST(VoxelMap, CropRemovesFarVoxelsAndStaysSearchable) {
  VoxelMapConfig config;
  config.voxel_size = 0.5;
  config.max_distance = 10.0;
  VoxelMap map(config);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 2000; ++i) line.emplace_back(0.05 * i, 0.1, 0.1);  // 0 .. 100 m
  map.add(line);
  map.crop(Eigen::Vector3d(50, 0, 0));
  for (const auto& p : map.points()) EXPECT_LE((p - Eigen::Vector3d(50, 0, 0)).norm(), 10.0 + 0.5);
  EXPECT_LT(map.num_points(), 500u);
  EXPECT_GT(map.num_points(), 300u);
  EXPECT_TRUE(map.nearest(Eigen::Vector3d(50.02, 0.1, 0.1), 0.2).has_value());
  EXPECT_FALSE(map.nearest(Eigen::Vector3d(5, 0.1, 0.1), 0.4).has_value());
}

TEST(VoxelMap, PlanesOnAWallNotOnALine) {
  VoxelMap map;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<Eigen::Vector3d> wall, line;
  for (int i = 0; i < 2000; ++i) wall.emplace_back(u(rng), 5.0, u(rng));  // the plane y = 5
  for (int i = 0; i < 200; ++i) line.emplace_back(10.0 + 0.01 * i, 0.3, 0.3);
  map.add(wall);
  map.add(line);
  const auto on_wall = map.nearest(Eigen::Vector3d(1.1, 5.1, 1.3), 0.5);
  ASSERT_TRUE(on_wall);
  EXPECT_TRUE(on_wall->planar);
  EXPECT_NEAR(std::abs(on_wall->normal.y()), 1.0, 1e-9);
  const auto on_line = map.nearest(Eigen::Vector3d(10.5, 0.3, 0.3), 0.5);
  ASSERT_TRUE(on_line);
  EXPECT_FALSE(on_line->planar);
}

TEST(VoxelMap, RejectsBadConfiguration) {
  VoxelMapConfig c;
  c.voxel_size = 0.0;
  EXPECT_THROW(VoxelMap{c}, Error);
  c = {};
  c.max_points_per_voxel = 0;
  EXPECT_THROW(VoxelMap{c}, Error);
}

TEST(VoxelSubsample, OnePointPerVoxelAllVoxelsCovered) {
  const auto points = random_points(3000, 2.0, 4);
  const auto kept = voxel_subsample(points, 0.5);
  std::set<std::tuple<int, int, int>> voxels, kept_voxels;
  auto key = [](const Eigen::Vector3d& p) {
    return std::make_tuple(static_cast<int>(std::floor(p.x() / 0.5)), static_cast<int>(std::floor(p.y() / 0.5)),
                           static_cast<int>(std::floor(p.z() / 0.5)));
  };
  for (const auto& p : points) voxels.insert(key(p));
  for (const auto& p : kept) kept_voxels.insert(key(p));
  EXPECT_EQ(kept.size(), voxels.size());
  EXPECT_EQ(kept_voxels, voxels);
  EXPECT_THROW((void)voxel_subsample(points, -1.0), Error);
}

}  // namespace
}  // namespace fednav::lidar
