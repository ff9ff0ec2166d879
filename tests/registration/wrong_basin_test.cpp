// Real keyframe pairs of MulRan Riverside02 (reference: SLAM poses, decimetre level).
// - A plain ICP that converges into a wrong basin must come back as a failure, not as a success:
//   keyframes 37 → 36 (4.4 m apart along a road), point-to-plane ICP from the identity, stops
//   4.3 m off and would otherwise report converged. A right basin (46 → 45) stays a success.
// - The global pipeline on pairs whose Voxel-SIFT keypoints do not repeat (19 → 18, 4.7 m; 37 → 36)
//   fails on its keypoints alone and must find the motion through its fallbacks (coarse keypoints,
//   dense descriptors).
// - The pipeline's final stage fits at least as well as plain point-to-plane ICP on pairs both find.
#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/registration/fit.hpp>
#include <fednav/registration/pipeline.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fednav::registration {
namespace {

const std::string kDir = "lidar/mulran_riverside02_keyframes/";

// Rows of 12 numbers (KITTI pose format), T_world_keyframe.
std::vector<SE3> read_poses(const std::string& path) {
  std::ifstream in(path);
  std::vector<SE3> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) ls >> T(i / 4, i % 4);
    poses.push_back(SE3(T));
  }
  return poses;
}

cloud::PointCloud keyframe(int index) {
  const std::string name = std::to_string(index);
  return io::read_cloud(fednav::test::shared_data(kDir + "scans/" + std::string(6 - name.size(), '0') + name + ".pcd"));
}

RegistrationResult icp_plane_from_identity(int source, int target) {
  PipelineConfig config;
  config.method = Method::icp_plane;
  return register_clouds(keyframe(source), keyframe(target), config);
}

TEST(WrongBasin, MulranPairStuckOnTheRoadIsAFailure) {
  FEDNAV_REQUIRE_SHARED_DATA(kDir + "optimized_poses.txt");
  const std::vector<SE3> poses = read_poses(fednav::test::shared_data(kDir + "optimized_poses.txt"));
  ASSERT_GT(poses.size(), 46u);

  const RegistrationResult wrong = icp_plane_from_identity(37, 36);
  const SE3 T_wrong = poses[36].inverse() * poses[37];
  ASSERT_GT((wrong.T_target_source.translation() - T_wrong.translation()).norm(), 1.0)
      << "the case no longer ends in a wrong basin; pick another";
  EXPECT_FALSE(wrong.converged);
  EXPECT_EQ(wrong.failure, Failure::no_overlap) << wrong.failure_reason;
  EXPECT_NE(wrong.failure_reason.find("wrong basin"), std::string::npos) << wrong.failure_reason;

  const RegistrationResult right = icp_plane_from_identity(46, 45);
  const SE3 T_right = poses[45].inverse() * poses[46];
  ASSERT_TRUE(right.converged) << right.failure_reason;
  EXPECT_LT((right.T_target_source.translation() - T_right.translation()).norm(), 0.1);
}

TEST(RealPairs, KeypointMissesAreFoundByTheFallbacks) {
  FEDNAV_REQUIRE_SHARED_DATA(kDir + "optimized_poses.txt");
  const std::vector<SE3> poses = read_poses(fednav::test::shared_data(kDir + "optimized_poses.txt"));
  ASSERT_GT(poses.size(), 37u);
  for (int source : {19, 37}) {
    const int target = source - 1;
    const SE3 T_ref = poses[target].inverse() * poses[source];
    PipelineConfig keypoints_only;
    keypoints_only.coarse_retry_scale = 0.0;
    keypoints_only.dense_retry_spacing = 0.0;
    const RegistrationResult missed = register_clouds(keyframe(source), keyframe(target), keypoints_only);
    ASSERT_FALSE(missed.converged) << source << ": the keypoints alone now find it; pick another pair";
    EXPECT_NE(missed.failure, Failure::none);

    const RegistrationResult found = register_clouds(keyframe(source), keyframe(target));
    ASSERT_TRUE(found.converged) << source << ": " << found.failure_reason;
    const SE3 error = T_ref.inverse() * found.T_target_source;
    EXPECT_LT(error.rotation().angle() * 180.0 / M_PI, 0.5) << source;
    EXPECT_LT(error.translation().norm(), 0.2) << source;  // the reference is decimetre-level
  }
}

TEST(RealPairs, FinalStageFitsAtLeastAsWellAsPointToPlaneIcp) {
  // The fine ICP's correspondence distance follows the scale of the overlapping pairs, so it ends at
  // its floor (0.3 m) on keyframes 2–3 m apart instead of near its 1 m start, where the source
  // points outside the overlap held the RMS at 0.29–0.30 m. From the identity, plain point-to-plane
  // ICP finds the same basin on these pairs: the pipeline must fit at least as well.
  FEDNAV_REQUIRE_SHARED_DATA(kDir + "optimized_poses.txt");
  for (int source : {1, 10}) {
    const int target = source - 1;
    const cloud::PointCloud s = cloud::voxel_downsample(keyframe(source), 0.1);
    const cloud::PointCloud t = cloud::voxel_downsample(keyframe(target), 0.1);
    const RegistrationResult ours = register_clouds(keyframe(source), keyframe(target));
    const RegistrationResult plane = icp_plane_from_identity(source, target);
    ASSERT_TRUE(ours.converged) << source << ": " << ours.failure_reason;
    ASSERT_TRUE(plane.converged) << source << ": " << plane.failure_reason;
    EXPECT_LT(ours.rmse, 0.2) << source << ": the distance stayed near its start";
    EXPECT_LE(ours.rmse, plane.rmse + 1e-3) << source;
    const cloud::KdTree tree(t.points);
    EXPECT_LE(cloud_fit(ours.T_target_source, s.points, tree, 0.3).rmse,
              cloud_fit(plane.T_target_source, s.points, tree, 0.3).rmse + 1e-3)
        << source;
  }
}

}  // namespace
}  // namespace fednav::registration
