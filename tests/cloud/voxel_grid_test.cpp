#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace fednav::cloud {
namespace {

TEST(VoxelGrid, CentroidPerVoxel) {
  PointCloud c;
  c.points = {{0.1, 0.1, 0.1}, {0.3, 0.3, 0.3}, {1.5, 0.2, 0.2}, {-0.2, 0.1, 0.1}};
  c.intensities = {1.f, 3.f, 5.f, 7.f};
  c.rings = {4, 5, 6, 7};
  const PointCloud d = voxel_downsample(c, 1.0);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_TRUE(d.points[0].isApprox(Eigen::Vector3d(0.2, 0.2, 0.2)));
  EXPECT_FLOAT_EQ(d.intensities[0], 2.f);
  EXPECT_EQ(d.rings[0], 4);
  EXPECT_TRUE(d.points[1].isApprox(Eigen::Vector3d(1.5, 0.2, 0.2)));
  // -0.2 lies in voxel -1, not in voxel 0 (floor, not truncation).
  EXPECT_TRUE(d.points[2].isApprox(Eigen::Vector3d(-0.2, 0.1, 0.1)));
}

TEST(VoxelGrid, EveryPointKeepsItsVoxelAndCountDropsToOccupied) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  PointCloud c;
  for (int i = 0; i < 20000; ++i) c.points.emplace_back(u(rng), u(rng), u(rng));
  const double size = 1.0;
  const PointCloud d = voxel_downsample(c, size);
  EXPECT_EQ(d.size(), 1000u);  // 10 x 10 x 10 voxels, all occupied at this density
  for (const auto& p : d.points) {
    EXPECT_LE(p.cwiseAbs().maxCoeff(), 5.0);
  }
}

TEST(VoxelGrid, KilometreSpreadCloudUsesMemoryPerPointOnly) {
  PointCloud c;
  for (int i = 0; i < 1000; ++i) c.points.emplace_back(i * 3000.0, -i * 5000.0, i * 0.5);
  c.points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const PointCloud d = voxel_downsample(c, 0.05);
  EXPECT_EQ(d.size(), 1000u);  // each point alone in its voxel, the NaN point dropped
}

TEST(VoxelGrid, RejectsBadSizeAndOutOfRangeCoordinates) {
  PointCloud c;
  c.points = {{0, 0, 0}};
  EXPECT_THROW((void)voxel_downsample(c, 0.0), Error);
  EXPECT_THROW((void)voxel_downsample(c, -1.0), Error);
  EXPECT_THROW((void)voxel_downsample(c, std::numeric_limits<double>::quiet_NaN()), Error);
  c.points = {{1e12, 0, 0}};
  EXPECT_THROW((void)voxel_downsample(c, 1e-3), Error);
  EXPECT_TRUE(voxel_downsample(PointCloud{}, 0.1).empty());
}

}  // namespace
}  // namespace fednav::cloud
