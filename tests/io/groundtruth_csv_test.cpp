#include <fednav/core/error.hpp>
#include <fednav/io/groundtruth_csv.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

std::string truth_error_of(const std::string& text) {
  try {
    (void)parse_groundtruth_csv(text, "groundtruth/data.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GroundtruthCsv, RoundTripsPoseAndVelocity) {
  NavState a;
  a.time = 12.345678901;
  a.T_world_body = SE3(SO3::exp(Eigen::Vector3d(0.1, -0.2, 0.3)), Eigen::Vector3d(1.25, -3.5, 0.125));
  a.v_world = Eigen::Vector3d(0.5, 0.25, -0.125);
  NavState b = a;
  b.time = 12.35;
  const std::string path = test::scratch_dir("groundtruth_csv") + "/data.csv";
  write_groundtruth_csv(path, {a, b});
  const std::vector<NavState> back = read_groundtruth_csv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(to_nanoseconds(back[0].time), to_nanoseconds(a.time));
  EXPECT_TRUE(back[0].T_world_body.matrix().isApprox(a.T_world_body.matrix(), 1e-15));
  EXPECT_EQ(back[0].v_world, a.v_world);
  EXPECT_DOUBLE_EQ(back[1].time, 12.35);
}

TEST(GroundtruthCsv, ReadsEurocStateGroundtruthWith17Columns) {
  const auto states = parse_groundtruth_csv(
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x "
      "[m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad "
      "s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n"
      "1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,-0.002276,-0.009616,-0."
      "005214,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n",
      "data.csv");
  ASSERT_EQ(states.size(), 1u);
  EXPECT_EQ(states[0].T_world_body.translation(), Eigen::Vector3d(0.515356, 1.996773, 0.971104));
  EXPECT_EQ(states[0].v_world, Eigen::Vector3d(-0.002276, -0.009616, -0.005214));
  const Eigen::Quaterniond q = states[0].T_world_body.rotation().quaternion();
  EXPECT_NEAR(std::abs(q.dot(Eigen::Quaterniond(0.161996, 0.789985, -0.205376, 0.554528).normalized())), 1.0, 1e-12);
}

TEST(GroundtruthCsv, BadInputNamesFileLineAndProblem) {
  EXPECT_THAT(truth_error_of(""), HasSubstr("groundtruth/data.csv: no ground-truth states"));
  EXPECT_THAT(truth_error_of("1,0,0,0,1,0,0,0,0,0\n"),
              HasSubstr("groundtruth/data.csv:1: expected at least 11 columns"));
  EXPECT_THAT(truth_error_of("1,0,0,0,1,0,0,0,0,0,nan\n"), HasSubstr("groundtruth/data.csv:1: field 11"));
  EXPECT_THAT(truth_error_of("5,0,0,0,1,0,0,0,0,0,0\n5,0,0,0,1,0,0,0,0,0,0\n"),
              HasSubstr("data.csv:2: duplicate timestamp"));
  EXPECT_THAT(truth_error_of("5,0,0,0,1,0,0,0,0,0,0\n4,0,0,0,1,0,0,0,0,0,0\n"), HasSubstr("data.csv:2: timestamp"));
  EXPECT_THAT(truth_error_of("5,0,0,0,0,0,0,0,0,0,0\n"), HasSubstr("data.csv:1: quaternion"));
  EXPECT_THROW((void)read_groundtruth_csv("/nonexistent/data.csv"), FileError);
}

TEST(GroundtruthCsv, ReadsRealEurocGroundTruth) {
  FEDNAV_REQUIRE_SHARED_DATA("trajectories/V102_groundtruth.csv");
  const auto states = read_groundtruth_csv(test::shared_data("trajectories/V102_groundtruth.csv"));
  ASSERT_EQ(states.size(), 16702u);
  // 200 Hz.
  EXPECT_NEAR((states.back().time - states.front().time) / static_cast<double>(states.size() - 1), 0.005, 1e-5);
}

}  // namespace
}  // namespace fednav::io
