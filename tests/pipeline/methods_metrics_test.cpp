#include <fednav/core/error.hpp>
#include <fednav/pipeline/methods.hpp>
#include <fednav/pipeline/metrics.hpp>

#include <gtest/gtest.h>

namespace fednav::pipeline {
namespace {

TEST(Methods, ParsesListsAndNamesTheValidOnes) {
  EXPECT_EQ(parse_methods("lidar,federated"), (std::vector<Method>{Method::kLidar, Method::kFederated}));
  EXPECT_EQ(parse_methods("all"), all_methods());
  EXPECT_EQ(parse_methods("ins,ins"), std::vector<Method>{Method::kIns});
  for (Method m : all_methods()) EXPECT_EQ(parse_methods(to_string(m)), std::vector<Method>{m});
  try {
    (void)parse_methods("lidar,kalman");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kalman"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("federated-classic"), std::string::npos);
  }
  EXPECT_THROW((void)parse_methods(","), Error);
}

// A planar curve (not a line: SE(3) alignment needs non-collinear positions).
std::vector<NavState> curve(int n, double dt) {
  std::vector<NavState> gt;
  for (int i = 0; i < n; ++i) {
    NavState s;
    s.time = i * dt;
    s.T_world_body = SE3(SO3::rot_z(0.1 * i), Eigen::Vector3d(0.3 * i * dt, 0.05 * (i * dt) * (i * dt), 0.0));
    gt.push_back(s);
  }
  return gt;
}

TEST(Metrics, ConstantOffsetGivesItsLengthAndZeroAlignedError) {
  const auto gt = curve(101, 0.1);
  Trajectory estimate;
  for (const NavState& s : gt)
    estimate.push_back(s.time,
                       SE3(s.T_world_body.rotation(), s.T_world_body.translation() + Eigen::Vector3d(0.3, -0.4, 2.0)));
  const MethodMetrics m = compute_metrics(gt, estimate, false);
  EXPECT_EQ(m.horizontal.count, 101u);
  EXPECT_NEAR(m.horizontal.mean, 0.5, 1e-12);  // |(0.3, −0.4)|; the vertical offset is not horizontal
  EXPECT_NEAR(m.horizontal.p95, 0.5, 1e-12);
  EXPECT_NEAR(m.coverage, 1.0, 1e-12);
  ASSERT_TRUE(m.ate.has_value());
  EXPECT_LT(m.ate->rmse, 1e-9);  // SE(3) alignment removes a constant offset
  EXPECT_EQ(m.ate_alignment, "se3");
}

TEST(Metrics, LinearDriftMatchesAHandComputation) {
  const auto gt = curve(11, 1.0);  // t = 0..10 s
  Trajectory estimate;
  for (const NavState& s : gt)  // drift 0.1 m/s along x
    estimate.push_back(
        s.time, SE3(s.T_world_body.rotation(), s.T_world_body.translation() + Eigen::Vector3d(0.1 * s.time, 0, 0)));
  const MethodMetrics m = compute_metrics(gt, estimate, false, 1.0);
  // errors 0, 0.1, ..., 1.0: mean 0.5, numpy p95 = 0.95, final 1.0
  EXPECT_NEAR(m.horizontal.mean, 0.5, 1e-12);
  EXPECT_NEAR(m.horizontal.p95, 0.95, 1e-12);
  EXPECT_NEAR(m.final_horizontal, 1.0, 1e-12);
  const auto series = horizontal_errors(gt, estimate, 1.0);
  ASSERT_EQ(series.size(), 11u);
  EXPECT_NEAR(series[3].second, 0.3, 1e-12);
}

TEST(Metrics, ScaledEstimateNeedsSim3) {
  const auto gt = curve(50, 0.2);
  Trajectory estimate;
  for (const NavState& s : gt)
    estimate.push_back(s.time, SE3(s.T_world_body.rotation(), 0.5 * s.T_world_body.translation()));
  const MethodMetrics se3 = compute_metrics(gt, estimate, false);
  const MethodMetrics sim3 = compute_metrics(gt, estimate, true);
  ASSERT_TRUE(se3.ate && sim3.ate);
  EXPECT_GT(se3.ate->rmse, 0.1);
  EXPECT_LT(sim3.ate->rmse, 1e-9);
}

TEST(Metrics, RefusesEstimatesThatDoNotOverlap) {
  const auto gt = curve(10, 0.1);
  Trajectory later;
  later.push_back(100.0, SE3());
  later.push_back(101.0, SE3());
  EXPECT_THROW((void)compute_metrics(gt, later, false), Error);
}

}  // namespace
}  // namespace fednav::pipeline
