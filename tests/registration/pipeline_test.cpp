#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/registration/pipeline.hpp>

#include "support/test_data.hpp"
#include "synthetic_scenes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fednav::registration {
namespace {

using test::Scene;

// Keypoints on a scene with descriptors that identify them, a fraction deliberately wrong.
struct KeypointPair {
  features::Keypoints source, target;
};

KeypointPair keypoints_for(const Scene& source, const SE3& T_true, std::size_t count, double wrong_fraction,
                           unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> any(0, source.points.size() - 1);
  std::normal_distribution<float> g(0.0F, 1.0F);
  std::normal_distribution<double> position_noise(0.0, 0.03);
  const int dim = 16;
  KeypointPair kp;
  kp.source.descriptors.resize(static_cast<Eigen::Index>(count), dim);
  kp.target.descriptors.resize(static_cast<Eigen::Index>(count), dim);
  const auto wrong = static_cast<std::size_t>(wrong_fraction * static_cast<double>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p = source.points[any(rng)];
    kp.source.points.push_back(p);
    Eigen::Vector3d q = T_true * p + Eigen::Vector3d(position_noise(rng), position_noise(rng), position_noise(rng));
    if (i < wrong) q = T_true * source.points[any(rng)];  // described alike, somewhere else
    kp.target.points.push_back(q);
    const auto r = static_cast<Eigen::Index>(i);
    for (int d = 0; d < dim; ++d) {
      kp.source.descriptors(r, d) = g(rng);
      kp.target.descriptors(r, d) = kp.source.descriptors(r, d) + 0.05F * g(rng);
    }
  }
  return kp;
}

TEST(RegisterKeypoints, GlobalRegistrationAtLargeYawForwardAndInverse) {
  for (double yaw_deg : {0.0, 95.0, 180.0}) {
    const SE3 T_true(SO3::rot_z(yaw_deg * M_PI / 180.0), {1.0, 1.0, 0.0});
    const Scene a = test::room_with_boxes(30.0, 1);
    Scene b = test::transformed(a, T_true);
    test::add_noise(b, 0.01, 2);
    const KeypointPair kp = keypoints_for(a, T_true, 150, 0.3, 3);
    const IcpTarget target(b.points, b.normals);
    const RegistrationResult r = register_keypoints(kp.source, kp.target, a.points, target);
    ASSERT_TRUE(r.converged) << yaw_deg << ": " << r.failure_reason;
    EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.1) << yaw_deg;
    EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.01) << yaw_deg;
    EXPECT_GT(r.timings.ransac, 0.0);

    // Inverse: the target registered to the source.
    const IcpTarget back(a.points, a.normals);
    const RegistrationResult inv = register_keypoints(kp.target, kp.source, b.points, back);
    ASSERT_TRUE(inv.converged) << yaw_deg << ": " << inv.failure_reason;
    EXPECT_LT(test::rotation_error_deg(inv.T_target_source, T_true.inverse()), 0.1) << yaw_deg;
    EXPECT_LT(test::translation_error(inv.T_target_source, T_true.inverse()), 0.01) << yaw_deg;
  }
}

TEST(RegisterKeypoints, FailureCasesAreReported) {
  const Scene a = test::room_with_boxes(10.0, 4);
  const IcpTarget target(a.points, a.normals);
  const KeypointPair kp = keypoints_for(a, SE3(), 5, 0.0, 5);
  const RegistrationResult few = register_keypoints(kp.source, kp.target, a.points, target);
  EXPECT_FALSE(few.converged);
  EXPECT_EQ(few.failure, Failure::too_few_keypoints);

  // Descriptors that match but positions with no common rigid motion: no consensus.
  KeypointPair scrambled = keypoints_for(a, SE3(), 100, 0.0, 6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (auto& q : scrambled.target.points) q = {u(rng), u(rng), u(rng)};
  const RegistrationResult none = register_keypoints(scrambled.source, scrambled.target, a.points, target);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.failure, Failure::no_consensus) << none.failure_reason;
}

// A consensus below RansacConfig::min_inliers (4 matches agreeing, 8 scattered) is kept only when
// the fine ICP verifies it: the right motion passes, wrong ones are reported as no_consensus,
// never as converged. (Not covered, and not detectable by overlap: a wrong motion onto a symmetric
// copy of the scene, e.g. this room turned by 180°, which the ≥ min_inliers path accepts as well.)
TEST(RegisterKeypoints, SmallConsensusIsKeptOnlyWhenTheFineIcpVerifiesIt) {
  const Scene a = test::room_with_boxes(30.0, 21);
  const SE3 T_true(SO3::rot_z(100.0 * M_PI / 180.0), {1.0, 1.0, 0.0});
  Scene b = test::transformed(a, T_true);
  test::add_noise(b, 0.01, 22);
  const IcpTarget target(b.points, b.normals);
  std::mt19937 rng(23);
  std::uniform_int_distribution<std::size_t> any(0, a.points.size() - 1);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::normal_distribution<float> g(0.0F, 1.0F);
  // Four well-spread scene points (RANSAC's pre-rejection wants edges of at least 0.5 m).
  std::vector<Eigen::Vector3d> agreeing;
  while (agreeing.size() < 4) {
    const Eigen::Vector3d p = a.points[any(rng)];
    bool spread = true;
    for (const Eigen::Vector3d& q : agreeing) spread = spread && (p - q).norm() > 2.0;
    if (spread) agreeing.push_back(p);
  }
  // Wrong motions the overlap check of the normal path (0.5) lets through or ICP cannot repair:
  // 90° and 5.8 m off (0.58 of the source ends within 0.3 m of the target), 17° and 8 m off.
  const std::vector<SE3> wrong = {T_true * SE3(SO3::rot_z(M_PI / 2.0), {5.0, 3.0, 0.0}),
                                  T_true * SE3(SO3::rot_z(0.3), {8.0, 0.0, 0.0})};
  std::vector<SE3> consensus = {T_true};
  consensus.insert(consensus.end(), wrong.begin(), wrong.end());
  for (const SE3& T_consensus : consensus) {
    features::Keypoints src, tgt;
    const int count = 12, dim = 8;
    src.descriptors.resize(count, dim);
    tgt.descriptors.resize(count, dim);
    for (int i = 0; i < count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Eigen::Vector3d p = k < agreeing.size() ? agreeing[k] : a.points[any(rng)];
      src.points.push_back(p);
      tgt.points.push_back(k < agreeing.size() ? T_consensus * p : Eigen::Vector3d(u(rng), u(rng), u(rng)));
      for (int d = 0; d < dim; ++d) src.descriptors(i, d) = tgt.descriptors(i, d) = g(rng);
    }
    PipelineConfig config;
    const RegistrationResult r = register_keypoints(src, tgt, a.points, target, config);
    if (T_consensus.translation() == T_true.translation()) {
      ASSERT_TRUE(r.converged) << r.failure_reason;
      EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.1);
      EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.01);
      config.small_consensus_min_inliers = 0;  // off: 4 inliers are below the minimum of 6
      const RegistrationResult off = register_keypoints(src, tgt, a.points, target, config);
      EXPECT_FALSE(off.converged);
      EXPECT_EQ(off.failure, Failure::no_consensus) << off.failure_reason;
    } else {
      EXPECT_FALSE(r.converged) << "a wrong small consensus was reported as converged";
      EXPECT_EQ(r.failure, Failure::no_consensus) << r.failure_reason;
      EXPECT_NE(r.failure_reason.find("not verified"), std::string::npos) << r.failure_reason;
      EXPECT_GT(test::rotation_error_deg(r.T_target_source, T_true), 10.0);
    }
  }
  PipelineConfig bad;
  bad.small_consensus_min_inliers = 2;
  features::Keypoints none;
  EXPECT_THROW((void)register_keypoints(none, none, a.points, target, bad), Error);
}

TEST(RegisterClouds, IcpMethodsAndBadInput) {
  const SE3 T_true(SO3::rot_z(0.1), {0.3, -0.2, 0.0});
  const Scene a = test::room_with_boxes(40.0, 8);
  const Scene b = test::transformed(test::room_with_boxes(40.0, 9), T_true);
  cloud::PointCloud source, target;
  source.points = a.points;
  target.points = b.points;
  PipelineConfig config;
  for (Method m : {Method::icp, Method::icp_plane}) {
    config.method = m;
    const RegistrationResult r = register_clouds(source, target, config, SE3());
    ASSERT_TRUE(r.converged) << to_string(m) << ": " << r.failure_reason;
    EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.2) << to_string(m);
    EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.02) << to_string(m);
    EXPECT_GT(r.timings.downsample, 0.0);
    EXPECT_GE(r.timings.total, r.timings.fine_icp);
  }
  cloud::PointCloud tiny;
  tiny.points = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  for (Method m : {Method::voxel_sift, Method::icp, Method::icp_plane}) {
    config.method = m;
    const RegistrationResult r = register_clouds(tiny, target, config);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.failure, Failure::too_few_points) << to_string(m);
  }
  EXPECT_EQ(parse_method("icp-plane"), Method::icp_plane);
  EXPECT_THROW((void)parse_method("ndt"), Error);
}

// The paper's experiment on a real 16-line scan: the scan against itself moved 1 m, 1 m and turned
// in yaw, with 1 cm noise on the copy; forward and inverse.
class RealScanSweep : public ::testing::TestWithParam<double> {};

TEST_P(RealScanSweep, VoxelSiftPipelineRecoversTheMotion) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud scan = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/first.pcd"));
  const SE3 T_true(SO3::rot_z(GetParam() * M_PI / 180.0), {1.0, 1.0, 0.0});
  cloud::PointCloud moved = cloud::transformed(scan, T_true);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : moved.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const RegistrationResult r = register_clouds(scan, moved);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.5);
  EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.05);
  const RegistrationResult inv = register_clouds(moved, scan);
  ASSERT_TRUE(inv.converged) << inv.failure_reason;
  EXPECT_LT(test::rotation_error_deg(inv.T_target_source, T_true.inverse()), 0.5);
  EXPECT_LT(test::translation_error(inv.T_target_source, T_true.inverse()), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Yaw, RealScanSweep, ::testing::Values(0.0, 45.0, 120.0, 180.0));

// The room scan at 170° is a hard case: with sparse keypoints (~23, 7 mutual matches, 4 of them
// right) the consensus falls below the minimum, with or without the looser fallback matching, and
// only the small-consensus check (default) lets the fine ICP verify it. With the current Voxel-SIFT
// defaults the consensus is larger and the motion is recovered either way. It must be recovered
// with the defaults; without the small consensus, the result must be right or a failure that says so,
// never a wrong transform reported as converged.
TEST(RegisterClouds, RoomScanAt170DegreesIsRightOrReportedAsNoConsensus) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/pcl_room_scan_pair/room_scan1.pcd");
  const cloud::PointCloud raw = io::read_cloud(fednav::test::shared_data("lidar/pcl_room_scan_pair/room_scan1.pcd"));
  const SE3 T_true(SO3::rot_z(170.0 * M_PI / 180.0), {1.0, 1.0, 0.0});
  cloud::PointCloud moved = cloud::transformed(raw, T_true);
  std::mt19937 rng(1701);  // the sweep's seed at 170°
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : moved.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  PipelineConfig config;
  const RegistrationResult verified = register_clouds(raw, moved, config);
  ASSERT_TRUE(verified.converged) << verified.failure_reason;
  EXPECT_LT(test::rotation_error_deg(verified.T_target_source, T_true), 0.5);
  EXPECT_LT(test::translation_error(verified.T_target_source, T_true), 0.05);
  config.small_consensus_min_inliers = 0;
  for (bool fallback : {true, false}) {
    if (!fallback) config.fallback_matching.reset();
    const RegistrationResult r = register_clouds(raw, moved, config);
    if (r.converged) {
      EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.5) << "fallback " << fallback;
      EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.05) << "fallback " << fallback;
    } else {
      EXPECT_EQ(r.failure, Failure::no_consensus) << r.failure_reason;
      EXPECT_NE(r.failure_reason.find("inliers"), std::string::npos) << r.failure_reason;
    }
  }
}

TEST(RegisterClouds, IdenticalRealScansGiveIdentity) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud scan = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/first.pcd"));
  for (Method m : {Method::voxel_sift, Method::icp_plane}) {
    PipelineConfig config;
    config.method = m;
    const RegistrationResult r = register_clouds(scan, scan, config);
    ASSERT_TRUE(r.converged) << to_string(m) << ": " << r.failure_reason;
    EXPECT_LT(r.T_target_source.log().norm(), 1e-6) << to_string(m);
  }
}

// The fine stage on a thinned copy of large clouds (max_fine_points) still recovers the motion,
// and really runs on no more than that many source points.
TEST(RegisterClouds, ThinnedFineStageStillRecoversTheMotion) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud scan = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/first.pcd"));
  const SE3 T_true(SO3::rot_z(30.0 * M_PI / 180.0), {1.0, 1.0, 0.0});
  const cloud::PointCloud moved = cloud::transformed(scan, T_true);
  PipelineConfig config;
  config.max_fine_points = 3000;
  const RegistrationResult r = register_clouds(scan, moved, config);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_LE(r.num_inliers, 3000u);
  EXPECT_GT(r.num_inliers, 2000u);
  EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.1);
  EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.02);
}

TEST(RegisterClouds, NoOverlapFailsClearly) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud scan = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/first.pcd"));
  // The target: a synthetic room 500 m away, nothing in common with the scan.
  const Scene room = test::transformed(test::room_with_boxes(30.0, 12), SE3(SO3(), {500.0, 0.0, 0.0}));
  cloud::PointCloud target;
  target.points = room.points;
  for (Method m : {Method::voxel_sift, Method::icp, Method::icp_plane}) {
    PipelineConfig config;
    config.method = m;
    const RegistrationResult r = register_clouds(scan, target, config);
    EXPECT_FALSE(r.converged) << to_string(m);
    EXPECT_NE(r.failure, Failure::none) << to_string(m);
    EXPECT_FALSE(r.failure_reason.empty()) << to_string(m);
  }
}

}  // namespace
}  // namespace fednav::registration
