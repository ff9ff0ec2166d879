#include <fednav/registration/fit.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace fednav::registration {
namespace {

// A 1 m x 1 m grid of 11 x 11 points in the plane z = 0.
std::vector<Eigen::Vector3d> grid() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) points.emplace_back(0.1 * i, 0.1 * j, 0.0);
  }
  return points;
}

TEST(CloudFit, MeasuresTheDistanceOfThePairedPointsOnly) {
  const std::vector<Eigen::Vector3d> target = grid();
  const cloud::KdTree tree(target);
  const CloudFit same = cloud_fit(SE3(), target, tree, 0.3);
  EXPECT_DOUBLE_EQ(same.rmse, 0.0);
  EXPECT_DOUBLE_EQ(same.fitness, 1.0);
  // Lifted 2 cm: every point 2 cm from its partner.
  const CloudFit lifted = cloud_fit(SE3(SO3{}, Eigen::Vector3d(0.0, 0.0, 0.02)), target, tree, 0.3);
  EXPECT_NEAR(lifted.rmse, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(lifted.fitness, 1.0);
  // Half of the source 1 m away: those points are not paired and do not enter the rmse.
  std::vector<Eigen::Vector3d> source = target;
  for (std::size_t i = 0; i < source.size() / 2; ++i) source[i].z() = 1.0;
  const CloudFit half = cloud_fit(SE3(), source, tree, 0.3);
  EXPECT_DOUBLE_EQ(half.rmse, 0.0);
  EXPECT_NEAR(half.fitness, 61.0 / 121.0, 1e-12);
  const CloudFit none = cloud_fit(SE3(SO3{}, Eigen::Vector3d(0.0, 0.0, 5.0)), target, tree, 0.3);
  EXPECT_DOUBLE_EQ(none.fitness, 0.0);
  EXPECT_DOUBLE_EQ(none.rmse, 0.0);
}

}  // namespace
}  // namespace fednav::registration
