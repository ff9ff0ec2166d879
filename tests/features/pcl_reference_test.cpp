// Our ISS against PCL's ISSKeypoint3D, same parameters, on a real 16-line scan.
#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/resolution.hpp>
#include <fednav/features/iss.hpp>
#include <fednav/io/cloud_io.hpp>

#include "support/test_data.hpp"

#include <pcl/keypoints/iss_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

namespace fednav::features {
namespace {

/// Share of `a` with a point of `b` within `radius`.
double covered(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double radius) {
  if (a.empty()) return 0.0;
  const cloud::KdTree tree(b);
  std::size_t hit = 0;
  for (const auto& p : a) {
    const auto n = tree.nearest(p);
    if (n && n->squared_distance <= radius * radius) ++hit;
  }
  return static_cast<double>(hit) / static_cast<double>(a.size());
}

TEST(IssAgainstPcl, SameKeypointsOnRealSixteenLineScan) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud scan = io::read_cloud(test::shared_data("lidar/sad_16line_ring/first.pcd"));
  // Float coordinates on both sides, so that radius tests agree to the last bit.
  cloud::PointCloud ours_in = scan;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_in(new pcl::PointCloud<pcl::PointXYZ>);
  for (auto& p : ours_in.points) {
    const Eigen::Vector3f f = p.cast<float>();
    p = f.cast<double>();
    pcl_in->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
  }
  const double resolution = cloud::cloud_resolution(cloud::KdTree(ours_in.points));
  ASSERT_GT(resolution, 0.0);

  IssConfig config;
  config.salient_radius = 6.0 * resolution;
  config.non_max_radius = 4.0 * resolution;
  config.gamma_21 = 0.975;
  config.gamma_32 = 0.975;
  config.min_neighbors = 5;
  config.weighting = IssWeighting::none;  // PCL's scatter matrix
  const Keypoints ours = detect_iss(ours_in, config);

  pcl::ISSKeypoint3D<pcl::PointXYZ, pcl::PointXYZ> iss;
  iss.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  iss.setSalientRadius(config.salient_radius);
  iss.setNonMaxRadius(config.non_max_radius);
  iss.setThreshold21(config.gamma_21);
  iss.setThreshold32(config.gamma_32);
  iss.setMinNeighbors(config.min_neighbors);
  iss.setNumberOfThreads(1);
  iss.setInputCloud(pcl_in);
  pcl::PointCloud<pcl::PointXYZ> pcl_out;
  iss.compute(pcl_out);
  std::vector<Eigen::Vector3d> theirs;
  for (const auto& p : pcl_out) theirs.emplace_back(p.x, p.y, p.z);

  ASSERT_GT(theirs.size(), 20u);
  ASSERT_GT(ours.size(), 20u);
  EXPECT_GE(covered(theirs, ours.points, resolution), 0.9) << "PCL " << theirs.size() << ", ours " << ours.size();
  EXPECT_GE(covered(ours.points, theirs, resolution), 0.9) << "PCL " << theirs.size() << ", ours " << ours.size();
  RecordProperty("pcl_keypoints", static_cast<int>(theirs.size()));
  RecordProperty("our_keypoints", static_cast<int>(ours.size()));
}

}  // namespace
}  // namespace fednav::features
