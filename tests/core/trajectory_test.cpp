#include <fednav/core/error.hpp>
#include <fednav/core/trajectory.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace fednav {
namespace {

TEST(Trajectory, RefusesNonIncreasingAndNonFiniteTimes) {
  Trajectory traj;
  traj.push_back(1.0, SE3());
  EXPECT_THROW(traj.push_back(1.0, SE3()), Error);
  EXPECT_THROW(traj.push_back(0.5, SE3()), Error);
  EXPECT_THROW(traj.push_back(std::numeric_limits<double>::quiet_NaN(), SE3()), Error);
  EXPECT_THROW(traj.push_back(2.0, SE3(SO3(), Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0))), Error);
  EXPECT_EQ(traj.size(), 1u);
}

TEST(Trajectory, InterpolateNearestAndLength) {
  Trajectory traj;
  traj.push_back(0.0, SE3(SO3(), Eigen::Vector3d(0, 0, 0)));
  traj.push_back(1.0, SE3(SO3(), Eigen::Vector3d(3, 4, 0)));
  traj.push_back(2.0, SE3(SO3(), Eigen::Vector3d(3, 4, 1)));
  EXPECT_DOUBLE_EQ(traj.path_length(), 6.0);
  const auto mid = traj.interpolate(0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_LT((mid->translation() - Eigen::Vector3d(1.5, 2, 0)).norm(), 1e-12);
  EXPECT_FALSE(traj.interpolate(-0.1).has_value());
  EXPECT_FALSE(traj.interpolate(2.1).has_value());
  EXPECT_EQ(traj.nearest_index(0.4), 0u);
  EXPECT_EQ(traj.nearest_index(0.6), 1u);
  EXPECT_EQ(traj.nearest_index(9.0), 2u);
  EXPECT_EQ(traj.nearest_index(-9.0), 0u);
}

}  // namespace
}  // namespace fednav
