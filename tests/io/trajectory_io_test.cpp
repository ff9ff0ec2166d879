#include <fednav/core/error.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

template <class Parse>
std::string error_of(Parse parse) {
  try {
    parse();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string tum_error(const std::string& text) {
  return error_of([&] { (void)parse_tum(text, "est.tum"); });
}

TEST(TumIo, ParsesSkippingCommentsAndBlankLines) {
  const Trajectory t =
      parse_tum("# timestamp tx ty tz qx qy qz qw\n\n  1.5 1 2 3 0 0 0 1\n# mid\n2.5 4 5 6 0 0 1 0\n", "est.tum");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.time(0), 1.5);
  EXPECT_EQ(t.pose(0).translation(), Eigen::Vector3d(1, 2, 3));
  // (qx qy qz qw) = (0 0 1 0): half a turn about z.
  EXPECT_TRUE((t.pose(1).rotation() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX()));
}

TEST(TumIo, NormalisesQuaternionsAndRoundTrips) {
  const Trajectory t =
      parse_tum("1311868164.363181 0.1 -0.2 0.3 0 0 0.2 0.4\n1311868164.399026 1 2 3 0.1 0.2 0.3 0.9\n", "est.tum");
  EXPECT_NEAR(t.pose(0).rotation().quaternion().norm(), 1.0, 1e-15);
  const std::string path = test::scratch_dir("trajectory_io") + "/round.tum";
  write_tum(path, t);
  const Trajectory back = read_tum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.time(0), t.time(0));  // full precision
  EXPECT_EQ(back.time(1), t.time(1));
  EXPECT_TRUE(back.pose(1).matrix().isApprox(t.pose(1).matrix(), 1e-15));
}

TEST(TumIo, BadInputNamesFileLineAndProblem) {
  EXPECT_THAT(tum_error(""), HasSubstr("est.tum: no poses (empty file or only comments)"));
  EXPECT_THAT(tum_error("# only a comment\n\n"), HasSubstr("est.tum: no poses"));
  EXPECT_THAT(tum_error("1 2 3 4 5 6 7\n"), HasSubstr("est.tum:1: expected 8 columns (t x y z qx qy qz qw), got 7"));
  EXPECT_THAT(tum_error("#\n1 0 0 0 0 0 0 1 9\n"), HasSubstr("est.tum:2: expected 8 columns"));
  EXPECT_THAT(tum_error("1 0 0 nan 0 0 0 1\n"), HasSubstr("est.tum:1: field 4"));
  EXPECT_THAT(tum_error("1 0 0 x 0 0 0 1\n"), HasSubstr("'x' is not a number"));
  EXPECT_THAT(tum_error("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), HasSubstr("est.tum:2: timestamp 1.000000 goes back"));
  EXPECT_THAT(tum_error("2 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n"), HasSubstr("est.tum:2: duplicate timestamp"));
  EXPECT_THAT(tum_error("1 0 0 0 0 0 0 0\n"), HasSubstr("est.tum:1: quaternion"));
  EXPECT_THAT(tum_error("1 0 0 0 1e200 1e200 0 0\n"), HasSubstr("cannot be normalised"));
  EXPECT_THAT(error_of([] { (void)read_tum("/nonexistent/est.tum"); }), HasSubstr("/nonexistent/est.tum: cannot open"));
}

TEST(TumIo, PoseListKeepsRepeatedTimestampsOnlyWhenAsked) {
  const std::string text = "1 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n";
  EXPECT_EQ(parse_tum_poses(text, "a.tum", TimeOrder::non_decreasing).size(), 3u);
  EXPECT_THROW((void)parse_tum_poses(text, "a.tum", TimeOrder::increasing), ParseError);
  EXPECT_THAT(
      error_of([] { (void)parse_tum_poses("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "a.tum", TimeOrder::non_decreasing); }),
      HasSubstr("a.tum:2: timestamp 1.000000 goes back in time"));
}

const char* kKittiLine = "1 0 0 1.5 0 1 0 2.5 0 0 1 3.5\n";
const char* kKittiTurn = "0 -1 0 4 1 0 0 5 0 0 1 6\n";  // 90° about z

TEST(KittiIo, ParsesWithIndexOrTimes) {
  const std::string text = std::string(kKittiLine) + kKittiTurn;
  const Trajectory by_index = parse_kitti(text, "poses.txt");
  ASSERT_EQ(by_index.size(), 2u);
  EXPECT_DOUBLE_EQ(by_index.time(1), 1.0);
  EXPECT_EQ(by_index.pose(0).translation(), Eigen::Vector3d(1.5, 2.5, 3.5));
  EXPECT_TRUE((by_index.pose(1).rotation() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  const Trajectory timed = parse_kitti(text, "poses.txt", {0.5, 0.6});
  EXPECT_DOUBLE_EQ(timed.time(1), 0.6);
  EXPECT_THAT(error_of([&] { (void)parse_kitti(text, "poses.txt", {0.5}); }),
              HasSubstr("poses.txt: 2 poses but 1 times"));
  // The matrices are kept as written.
  const auto matrices = parse_kitti_matrices("0.9999999 0 0 0 0 1 0 0 0 0 1 0\n", "poses.txt");
  EXPECT_EQ(matrices[0](0, 0), 0.9999999);
}

TEST(KittiIo, RoundTrips) {
  const std::string dir = test::scratch_dir("trajectory_io_kitti");
  const Trajectory t = parse_kitti(std::string(kKittiLine) + kKittiTurn, "poses.txt");
  write_kitti(dir + "/poses.txt", t);
  const Trajectory back = read_kitti(dir + "/poses.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back.pose(1).matrix().isApprox(t.pose(1).matrix(), 1e-15));
  std::ofstream(dir + "/times.txt") << "# times\n0.0\n0.1\n";
  EXPECT_DOUBLE_EQ(read_kitti(dir + "/poses.txt", dir + "/times.txt").time(1), 0.1);
}

TEST(KittiIo, BadInputNamesFileLineAndProblem) {
  const auto kitti_error = [](const std::string& text) {
    return error_of([&] { (void)parse_kitti(text, "poses.txt"); });
  };
  EXPECT_THAT(kitti_error(""), HasSubstr("poses.txt: no poses"));
  EXPECT_THAT(kitti_error("1 0 0 0 0 1 0 0 0 0 1\n"), HasSubstr("poses.txt:1: expected 12 columns"));
  EXPECT_THAT(kitti_error(std::string(kKittiLine) + "1 0 0 0 0 1 0 0 0 0 1 nan\n"), HasSubstr("poses.txt:2: field 12"));
  EXPECT_THAT(kitti_error("2 0 0 0 0 1 0 0 0 0 1 0\n"), HasSubstr("poses.txt:1: the 3x3 block is not a rotation"));
  EXPECT_THAT(kitti_error("-1 0 0 0 0 1 0 0 0 0 1 0\n"), HasSubstr("not a rotation matrix"));
  EXPECT_THAT(error_of([] { (void)parse_times("0\n0.1\n0.1\n", "times.txt"); }),
              HasSubstr("times.txt:3: duplicate timestamp"));
  EXPECT_THAT(error_of([] { (void)parse_times("0 1\n", "times.txt"); }), HasSubstr("times.txt:1: expected 1 columns"));
}

TEST(EurocCsvIo, ReadsPoseColumnsOfAnyWidth) {
  const std::string text =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n"
      "1403715524907143168,0.5,1.9,0.9,0,0,0,1\n"
      "1403715524912143104,0.6,2.0,1.0,1,0,0,0\n";
  const Trajectory t = parse_euroc_csv(text, "gt.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.time(0), from_nanoseconds(1403715524907143168));
  EXPECT_EQ(t.pose(1).translation(), Eigen::Vector3d(0.6, 2.0, 1.0));
  // (w x y z) = (0 0 0 1): half a turn about z.
  EXPECT_TRUE((t.pose(0).rotation() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(t.pose(1).rotation().matrix().isIdentity());
}

TEST(EurocCsvIo, BadInputNamesFileLineAndProblem) {
  const auto euroc_error = [](const std::string& text) {
    return error_of([&] { (void)parse_euroc_csv(text, "gt.csv"); });
  };
  EXPECT_THAT(euroc_error("#t\n"), HasSubstr("gt.csv: no poses"));
  EXPECT_THAT(euroc_error("1,0,0,0,1,0,0\n"), HasSubstr("gt.csv:1: expected at least 8 columns"));
  EXPECT_THAT(euroc_error("1,0,0,0,1,0,0,0,5\n2,0,0,0,1,0,0,0\n"), HasSubstr("gt.csv:2: has 8 columns, line 1 has 9"));
  EXPECT_THAT(euroc_error("1.5,0,0,0,1,0,0,0\n"), HasSubstr("gt.csv:1: timestamp '1.5' is not an integer"));
  EXPECT_THAT(euroc_error("2,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n"), HasSubstr("gt.csv:2: timestamp"));
  EXPECT_THAT(euroc_error("2,0,0,0,1,0,0,0\n2,0,0,0,1,0,0,0\n"), HasSubstr("gt.csv:2: duplicate timestamp"));
  EXPECT_THAT(euroc_error("2,0,0,0,1,0,inf,0\n"), HasSubstr("gt.csv:1: field 7"));
}

TEST(TrajectoryIo, ReadsEvoTestData) {
  FEDNAV_REQUIRE_SHARED_DATA("trajectories/V102_groundtruth.csv");
  const auto gt = read_euroc_csv(test::shared_data("trajectories/V102_groundtruth.csv"));
  EXPECT_EQ(gt.size(), 16702u);
  EXPECT_NEAR(gt.pose(0).translation().x(), 0.515356, 1e-12);
  const auto kitti = read_kitti(test::shared_data("trajectories/KITTI_00_gt.txt"),
                                test::shared_data("trajectories/KITTI_00_gt_times.txt"));
  EXPECT_EQ(kitti.size(), 4541u);
  EXPECT_NEAR(kitti.time(2), 0.2073381, 1e-12);
  // The TUM ground truth repeats one timestamp (line 10863): a Trajectory refuses it, the pose list keeps it.
  const std::string fr2 = test::shared_data("trajectories/fr2_desk_groundtruth.txt");
  EXPECT_THAT(error_of([&] { (void)read_tum(fr2); }), HasSubstr("fr2_desk_groundtruth.txt:10863: duplicate timestamp"));
  EXPECT_EQ(read_tum_poses(fr2, TimeOrder::non_decreasing).size(), 20957u);
}

}  // namespace
}  // namespace fednav::io
