// `fednav eval` end to end: the binary of this build tree on evo's reference data and on bad input.
// Skips (with a message) when the fednav program has not been built.
#include <fednav/io/text_table.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fednav::eval {
namespace {

using ::testing::HasSubstr;

const std::string kBinary = std::string(FEDNAV_BINARY_DIR) + "/fednav";

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

CliRun run(const std::string& args) {
  // CTest runs test suites in parallel processes: the folder is named after the case.
  static int counter = 0;
  const std::string dir =
      test::scratch_dir(std::string("eval_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                        "_" + std::to_string(counter++));
  const std::string command = kBinary + " eval " + args + " >" + dir + "/out 2>" + dir + "/err";
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = io::read_text_file(dir + "/out");
  r.err = io::read_text_file(dir + "/err");
  return r;
}

#define FEDNAV_REQUIRE_BINARY()                                                             \
  do {                                                                                      \
    if (!std::filesystem::exists(kBinary)) GTEST_SKIP() << "fednav not built: " << kBinary; \
  } while (0)

std::string shared(const std::string& name) { return test::shared_data("trajectories/" + name); }

nlohmann::json reference_row(const std::string& est) {
  const auto rows = nlohmann::json::parse(io::read_text_file(shared("reference_metrics.json")));
  for (const auto& row : rows) {
    if (row.at("est") == est) return row;
  }
  return {};
}

void expect_stats(const nlohmann::json& ours, const nlohmann::json& evo) {
  for (const char* name : {"rmse", "mean", "median", "std", "min", "max"}) {
    const double a = ours.at(name);
    const double b = evo.at(name);
    EXPECT_LE(std::abs(a - b), 1e-6 * std::abs(b)) << name << ": " << a << " vs evo " << b;
  }
  EXPECT_TRUE(ours.contains("p95"));
}

TEST(EvalCli, JsonMatchesEvoOnTum) {
  FEDNAV_REQUIRE_BINARY();
  FEDNAV_REQUIRE_SHARED_DATA("trajectories/reference_metrics.json");
  const CliRun r = run("--gt " + shared("fr2_desk_groundtruth.txt") + " --est " + shared("fr2_desk_ORB_kf_mono.txt") +
                       " --align sim3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);  // exactly one JSON object on stdout
  const auto evo = reference_row("fr2_desk_ORB_kf_mono.txt");
  EXPECT_EQ(json.at("matched"), evo.at("n_matched"));
  expect_stats(json.at("ate"), evo.at("ape_trans_sim3"));
  expect_stats(json.at("rpe").at("trans"), evo.at("rpe_trans_delta1f_sim3"));
  EXPECT_TRUE(json.at("ate_xy").contains("rmse"));
  EXPECT_TRUE(json.at("rpe").at("rot_deg").contains("median"));
  EXPECT_THAT(r.err, HasSubstr("ATE 3D [m]"));  // the table goes to stderr with --json
}

TEST(EvalCli, KittiEurocAndDistanceDelta) {
  FEDNAV_REQUIRE_BINARY();
  FEDNAV_REQUIRE_SHARED_DATA("trajectories/reference_metrics.json");
  const CliRun kitti = run("--format kitti --gt " + shared("KITTI_00_gt.txt") + " --est " + shared("KITTI_00_ORB.txt") +
                           " --delta 10 --delta-unit m --json");
  ASSERT_EQ(kitti.code, 0) << kitti.err;
  const auto orb = reference_row("KITTI_00_ORB.txt");
  const auto kitti_json = nlohmann::json::parse(kitti.out);
  EXPECT_EQ(kitti_json.at("matched"), 4541);
  expect_stats(kitti_json.at("ate"), orb.at("ape_trans_noalign"));
  expect_stats(kitti_json.at("rpe").at("trans"), orb.at("rpe_trans_delta10m_noalign"));

  const CliRun euroc = run("--format euroc --gt " + shared("V102_groundtruth.csv") + " --est " + shared("V102.txt") +
                           " --align se3 --json");
  ASSERT_EQ(euroc.code, 0) << euroc.err;
  const auto euroc_json = nlohmann::json::parse(euroc.out);
  EXPECT_EQ(euroc_json.at("matched"), 798);
  expect_stats(euroc_json.at("ate"), reference_row("V102.txt").at("ape_trans_se3"));
  EXPECT_THAT(euroc.err, HasSubstr("V102.txt: 4 repeated timestamp(s), kept as evo keeps them"));
}

TEST(EvalCli, TableWithoutJsonAndHelp) {
  FEDNAV_REQUIRE_BINARY();
  const std::string dir = test::scratch_dir("eval_cli_table");
  std::ofstream(dir + "/gt.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 1 0 0 0 0 1\n3 3 1 1 0 0 0 1\n";
  std::ofstream(dir + "/est.tum") << "0 0 0 0.1 0 0 0 1\n1 1 0 0.1 0 0 0 1\n2 2 1 0.1 0 0 0 1\n3 3 1 1.1 0 0 0 1\n";
  const CliRun r = run("--gt " + dir + "/gt.tum --est " + dir + "/est.tum");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("4 matched poses"));
  EXPECT_THAT(r.out, HasSubstr("ATE 3D [m]"));
  EXPECT_THAT(r.out, HasSubstr("RPE rotation [deg]"));
  const CliRun help = run("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* option : {"--gt", "--est", "--format", "--align", "--max-dt", "--delta", "--delta-unit",
                             "--gt-times", "--est-times", "--json"}) {
    EXPECT_THAT(help.out, HasSubstr(option));
  }
  EXPECT_THAT(help.out, HasSubstr("0.01"));
}

/// One bad case: non-zero exit and one line on stderr holding every expected part.
void expect_error(const std::string& args, const std::vector<std::string>& parts) {
  const CliRun r = run(args);
  EXPECT_NE(r.code, 0) << args;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("fednav eval: "));
  for (const std::string& part : parts) EXPECT_THAT(r.err, HasSubstr(part)) << args;
}

TEST(EvalCli, BadInputIsOneLineNamingFileAndProblem) {
  FEDNAV_REQUIRE_BINARY();
  const std::string dir = test::scratch_dir("eval_cli_bad");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string good = write("good.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 1 0 0 0 0 1\n3 3 1 1 0 0 0 1\n");
  const std::string gt = " --gt " + good + " --est ";
  expect_error(gt + dir + "/missing.tum", {"missing.tum", "cannot open"});
  expect_error(gt + write("empty.tum", ""), {"empty.tum", "no poses"});
  expect_error(gt + write("columns.tum", "0 0 0 0 0 0 1\n"), {"columns.tum:1", "expected 8 columns"});
  expect_error(gt + write("nan.tum", "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n"), {"nan.tum:2", "field 2"});
  expect_error(gt + write("back.tum", "0 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"),
               {"back.tum:3", "goes back in time"});
  expect_error(gt + write("late.tum", "100 0 0 0 0 0 0 1\n101 1 0 0 0 0 0 1\n"),
               {"late.tum", "good.tum", "no overlapping timestamps"});
  expect_error(gt + write("two.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n") + " --align se3",
               {"two.tum", "at least 3 matched poses, got 2"});
  expect_error(
      gt + write("line.tum", "0 0 0 0 0 0 0 1\n1 1 1 1 0 0 0 1\n2 2 2 2 0 0 0 1\n3 3 3 3 0 0 0 1\n") + " --align se3",
      {"line.tum", "collinear"});
  expect_error("--format kitti --gt " + write("a.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n") +
                   " --est " + write("b.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n"),
               {"b.kitti", "the reference has 2 poses, the estimate 1"});
  expect_error(gt + good + " --delta 1.5", {"positive integer"});
  expect_error(gt + good + " --gt-times " + good, {"--format kitti only"});
  // A repeated timestamp is kept, as evo keeps it, with a note.
  const CliRun repeated =
      run(gt + write("repeat.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 1 0 0 0 0 1\n"));
  EXPECT_EQ(repeated.code, 0) << repeated.err;
  EXPECT_THAT(repeated.err, HasSubstr("repeat.tum: 1 repeated timestamp(s)"));
}

}  // namespace
}  // namespace fednav::eval
