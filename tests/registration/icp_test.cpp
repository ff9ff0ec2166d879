#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/registration/icp.hpp>
#include <fednav/registration/pipeline.hpp>

#include "support/test_data.hpp"
#include "synthetic_scenes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fednav::registration {
namespace {

using test::Scene;

IcpConfig config_for(IcpMethod method) {
  IcpConfig c;
  c.method = method;
  c.max_correspondence_distance = 1.0;
  c.final_correspondence_distance = 0.2;
  c.max_iterations = 100;
  return c;
}

// ICP of `source` to `target` (already moved by T_true) from guesses around T_true.
void expect_recovery(const Scene& source, const Scene& target, const SE3& T_true, IcpMethod method, double rot_tol_deg,
                     double trans_tol) {
  const IcpTarget prepared(target.points, target.normals);
  const std::vector<Vector6d> perturbations = [] {
    std::vector<Vector6d> v;
    Vector6d z = Vector6d::Zero();
    v.push_back(z);
    Vector6d a;
    a << 0.3, -0.2, 0.05, 0.02, -0.02, 0.12;
    v.push_back(a);
    v.push_back(-a);
    Vector6d b;
    b << -0.4, 0.3, 0.0, 0.0, 0.0, -0.15;
    v.push_back(b);
    return v;
  }();
  for (const Vector6d& xi : perturbations) {
    const SE3 guess = SE3::exp(xi) * T_true;
    const RegistrationResult r = icp(source.points, prepared, guess, config_for(method));
    ASSERT_TRUE(r.converged) << r.failure_reason << " from " << xi.transpose();
    EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), rot_tol_deg) << xi.transpose();
    EXPECT_LT(test::translation_error(r.T_target_source, T_true), trans_tol) << xi.transpose();
    EXPECT_GT(r.fitness, 0.9);
    EXPECT_GT(r.iterations, 0);
    EXPECT_EQ(r.failure, Failure::none);
  }
}

class IcpMethods : public ::testing::TestWithParam<IcpMethod> {};

TEST_P(IcpMethods, RecoversAKnownMotionForwardAndInverse) {
  const SE3 T_true(SO3::rot_z(0.2) * SO3::rot_y(0.02), {0.5, -0.3, 0.05});
  const bool plane = GetParam() == IcpMethod::point_to_plane;
  const Scene a = test::room_with_boxes(40.0, 1);
  // Point-to-plane: independent samples of the same surfaces. Point-to-point slides slowly along
  // planes between independent samples, so it gets the same samples (as in the sweep), with noise.
  Scene b = test::transformed(plane ? test::room_with_boxes(40.0, 2) : a, T_true);
  test::add_noise(b, 0.01, 3);
  const double rot_tol = 0.1, trans_tol = 0.01;
  expect_recovery(a, b, T_true, GetParam(), rot_tol, trans_tol);
  const Scene a_in_b_frame = test::transformed(a, SE3());
  expect_recovery(b, a_in_b_frame, T_true.inverse(), GetParam(), rot_tol, trans_tol);
}

TEST_P(IcpMethods, IdenticalCloudsGiveIdentity) {
  const Scene a = test::room_with_boxes(20.0, 4);
  const IcpTarget target(a.points, a.normals);
  IcpConfig config = config_for(GetParam());
  config.final_correspondence_distance = 0.0;  // fixed distance: the first step is already zero
  const RegistrationResult r = icp(a.points, target, SE3(), config);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_LT(r.T_target_source.log().norm(), 1e-9);
  EXPECT_NEAR(r.fitness, 1.0, 1e-12);
  EXPECT_LT(r.rmse, 1e-9);
  EXPECT_LE(r.iterations, 2);
}

TEST_P(IcpMethods, RobustKernelHandlesThirtyPercentOutliers) {
  const SE3 T_true(SO3::rot_z(-0.15), {0.3, 0.2, 0.0});
  const Scene a = test::room_with_boxes(30.0, 5);
  const bool plane = GetParam() == IcpMethod::point_to_plane;
  Scene b = test::transformed(plane ? test::room_with_boxes(30.0, 6) : a, T_true);
  // 30 % of the source replaced by random points inside the room (clutter that the target lacks).
  Scene noisy = a;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-4.0, 4.0), uz(0.0, 3.0);
  for (std::size_t i = 0; i < noisy.points.size(); i += 3) noisy.points[i] = {ux(rng), uy(rng), uz(rng)};
  const IcpTarget target(b.points, b.normals);
  IcpConfig config = config_for(GetParam());
  config.kernel = RobustKernel::geman_mcclure;
  config.kernel_scale = 0.1;
  const RegistrationResult r = icp(noisy.points, target, SE3(), config);
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.3);
  EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.03);
}

INSTANTIATE_TEST_SUITE_P(Both, IcpMethods, ::testing::Values(IcpMethod::point_to_point, IcpMethod::point_to_plane),
                         [](const auto& info) {
                           return info.param == IcpMethod::point_to_point ? std::string("PointToPoint")
                                                                          : std::string("PointToPlane");
                         });

TEST(Icp, EstimatedNormalsWorkLikeExactOnes) {
  const SE3 T_true(SO3::rot_z(0.1), {0.2, 0.1, 0.0});
  const Scene a = test::room_with_boxes(60.0, 8);
  const Scene b = test::transformed(test::room_with_boxes(60.0, 9), T_true);
  cloud::PointCloud target_cloud;
  target_cloud.points = b.points;
  const IcpTarget target(target_cloud, 12);
  ASSERT_TRUE(target.has_normals());
  const RegistrationResult r = icp(a.points, target, SE3(), config_for(IcpMethod::point_to_plane));
  ASSERT_TRUE(r.converged) << r.failure_reason;
  EXPECT_LT(test::rotation_error_deg(r.T_target_source, T_true), 0.1);
  EXPECT_LT(test::translation_error(r.T_target_source, T_true), 0.01);
}

// nearest_from skips the tree when the graph certifies the descent's point; it must still return
// the exact nearest neighbour, from near and far hints, queries on and off the cloud, with
// duplicated points (a duplicate can displace a point from its own neighbour list).
TEST(Icp, NearestFromIsTheExactNearestNeighbour) {
  cloud::PointCloud cloud;
  cloud.points = test::room_with_boxes(60.0, 8).points;
  for (std::size_t i = 0; i < cloud.points.size(); i += 50) cloud.points.push_back(cloud.points[i]);
  const IcpTarget target(cloud, 10);
  ASSERT_TRUE(target.has_neighbor_graph());
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, target.size() - 1);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::size_t found = 0;
  for (int k = 0; k < 5000; ++k) {
    const std::size_t base = pick(rng);
    const Eigen::Vector3d query = target.points()[base] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * (k % 3);
    const std::size_t hint = k % 2 == 0 ? base : pick(rng);
    for (const double max_distance : {0.05, 0.3, 10.0}) {
      const auto exact = target.nearest_within(query, max_distance);
      const auto from = target.nearest_from(query, hint, max_distance);
      ASSERT_EQ(exact.has_value(), from.has_value()) << k;
      if (!exact) continue;
      ++found;
      EXPECT_NEAR(from->squared_distance, exact->squared_distance, 1e-9) << k;
    }
  }
  EXPECT_GT(found, 5000U);
}

TEST(Icp, ThreadsGiveTheSameResult) {
  const SE3 T_true(SO3::rot_z(0.1), {0.2, 0.1, 0.0});
  const Scene a = test::room_with_boxes(30.0, 10);
  const Scene b = test::transformed(test::room_with_boxes(30.0, 11), T_true);
  const IcpTarget target(b.points, b.normals);
  IcpConfig config = config_for(IcpMethod::point_to_plane);
  const auto one = icp(a.points, target, SE3(), config);
  config.num_threads = 3;
  const auto three = icp(a.points, target, SE3(), config);
  EXPECT_EQ(one.iterations, three.iterations);
  EXPECT_EQ(one.num_inliers, three.num_inliers);
  EXPECT_TRUE(one.T_target_source.matrix().isApprox(three.T_target_source.matrix(), 1e-9));
}

TEST(Icp, InformationMatrixIsTheFinalNormalEquations) {
  const Scene a = test::room_with_boxes(20.0, 12);
  const IcpTarget target(a.points, a.normals);
  const auto r = icp(a.points, target, SE3(), config_for(IcpMethod::point_to_plane));
  ASSERT_TRUE(r.converged);
  // Identical clouds: every point pairs with itself, H = Σ Jᵀ J with J = [nᵀ, (p × n)ᵀ].
  Matrix6d H = Matrix6d::Zero();
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    Eigen::Matrix<double, 1, 6> J;
    J << a.normals[i].transpose(), a.points[i].cross(a.normals[i]).transpose();
    H += J.transpose() * J;
  }
  EXPECT_TRUE(r.information.isApprox(H, 1e-6));
  EXPECT_TRUE((r.information - r.information.transpose()).norm() < 1e-9 * r.information.norm());
  EXPECT_GT(r.degeneracy.translation_eigenvalues(0), 0.05);
}

TEST(Icp, SinglePlaneIsReportedDegenerate) {
  const Scene a = test::single_plane(50.0, 13);
  const Scene b = test::single_plane(50.0, 14);
  const IcpTarget target(b.points, b.normals);
  for (IcpMethod method : {IcpMethod::point_to_point, IcpMethod::point_to_plane}) {
    const auto r = icp(a.points, target, SE3(), config_for(method));
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.failure, Failure::degenerate) << r.failure_reason;
    EXPECT_NE(r.failure_reason.find("degenerate"), std::string::npos);
    // Two in-plane translations unobserved, z observed.
    EXPECT_LT(r.degeneracy.translation_eigenvalues(1), 1e-6);
    EXPECT_NEAR(r.degeneracy.translation_eigenvalues(2), 1.0, 1e-6);
    EXPECT_TRUE(std::isinf(r.degeneracy.translation_condition) || r.degeneracy.translation_condition > 1e6);
  }
}

TEST(Icp, FeaturelessCorridorReportsItsAxis) {
  const Scene a = test::featureless_corridor(20.0, 15);
  const Scene b = test::transformed(test::featureless_corridor(20.0, 16), SE3(SO3(), {0.0, 0.05, 0.0}));
  const IcpTarget target(b.points, b.normals);
  const auto r = icp(a.points, target, SE3(), config_for(IcpMethod::point_to_plane));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, Failure::degenerate) << r.failure_reason;
  EXPECT_GT(std::abs(r.degeneracy.weakest_translation.x()), 0.99);
  EXPECT_GT(r.degeneracy.translation_eigenvalues(1), 0.1);  // y and z are constrained
  // The constrained part is still right: the 5 cm offset in y is recovered.
  EXPECT_NEAR(r.T_target_source.translation().y(), 0.05, 0.005);
}

TEST(Icp, NoOverlapAndTooFewPointsFail) {
  const Scene a = test::room_with_boxes(10.0, 17);
  const Scene far = test::transformed(a, SE3(SO3(), {100.0, 0.0, 0.0}));
  const IcpTarget target(far.points, far.normals);
  const auto r = icp(a.points, target, SE3(), config_for(IcpMethod::point_to_plane));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, Failure::no_overlap);
  EXPECT_TRUE(r.T_target_source.matrix().isApprox(SE3().matrix()));

  const std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d::Zero());
  const auto small = icp(few, target, SE3(), config_for(IcpMethod::point_to_point));
  EXPECT_EQ(small.failure, Failure::too_few_points);
  EXPECT_FALSE(small.converged);
}

// Full-cloud point-to-plane ICP of two different real 16-line scans (sad_16line_ring second →
// first, 24k points each) from a guess 5 cm / 0.5° off: the distance settles and the noise-floor
// stop ends it within a few iterations (19 if the distance followed the rmse one step per
// iteration and only the 1e-4 epsilons stopped it), at the full cloud's fixed point within
// 0.05° / 1 cm (the reference: coarse phase and noise-floor stop off, epsilons 1e-8).
TEST(Icp, RealScanPairFromACloseGuessConvergesInFewIterations) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/second.pcd");
  const cloud::PointCloud target_cloud = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/first.pcd"));
  const cloud::PointCloud source = io::read_cloud(fednav::test::shared_data("lidar/sad_16line_ring/second.pcd"));
  const IcpTarget target(target_cloud, 10);
  IcpConfig config = default_fine_icp_config();
  // The guess of bench_icp_speed: the pipeline's result moved by 5 cm and 0.5°.
  const RegistrationResult global = register_clouds(source, target_cloud);
  ASSERT_TRUE(global.converged) << global.failure_reason;
  Vector6d xi;
  xi << 0.03, -0.03, 0.02, 0.0, 0.0, 0.5 * M_PI / 180.0;
  const SE3 guess = SE3::exp(xi) * global.T_target_source;
  IcpConfig reference_config = config;
  reference_config.translation_epsilon = reference_config.rotation_epsilon = 1e-8;
  reference_config.noise_floor_step = 0.0;
  reference_config.coarse_stride = 1;
  reference_config.max_iterations = 200;
  const RegistrationResult reference = icp(source.points, target, guess, reference_config);
  ASSERT_TRUE(reference.converged) << reference.failure_reason;
  for (bool local : {true, false}) {
    config.local_search = local;
    const RegistrationResult r = icp(source.points, target, guess, config);
    ASSERT_TRUE(r.converged) << r.failure_reason;
    EXPECT_LE(r.iterations, 10) << "local search " << local;
    EXPECT_LT(test::rotation_error_deg(r.T_target_source, reference.T_target_source), 0.05) << local;
    EXPECT_LT(test::translation_error(r.T_target_source, reference.T_target_source), 0.01) << local;
    EXPECT_GT(r.fitness, 0.8);
  }
}

TEST(Icp, BadInputThrows) {
  const Scene a = test::room_with_boxes(5.0, 18);
  const IcpTarget no_normals(a.points);
  EXPECT_THROW((void)icp(a.points, no_normals, SE3(), config_for(IcpMethod::point_to_plane)), Error);
  IcpConfig bad;
  bad.max_iterations = 0;
  EXPECT_THROW((void)icp(a.points, IcpTarget(a.points, a.normals), SE3(), bad), Error);
  for (int k = 0; k < 3; ++k) {
    IcpConfig c = config_for(IcpMethod::point_to_plane);
    if (k == 0) c.noise_floor_step = -1.0;
    if (k == 1) c.max_distance_shrink = 0.0;
    if (k == 2) c.coarse_stride = 0;
    EXPECT_THROW((void)icp(a.points, IcpTarget(a.points, a.normals), SE3(), c), Error) << k;
  }
  EXPECT_THROW(IcpTarget(a.points, std::vector<Eigen::Vector3d>(3)), Error);
}

}  // namespace
}  // namespace fednav::registration
