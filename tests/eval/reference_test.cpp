// Every row of ../shared/data/trajectories/reference_metrics.json (evo's own values, settings in
// REFERENCE.md next to it) reproduced to 1e-6 relative. The test also writes the comparison table
// that docs/eval.md quotes: build-*/test_scratch/eval_reference/evo_comparison.md.
#include <fednav/core/error.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace fednav::eval {
namespace {

const std::string kDir = "trajectories";

struct Loaded {
  std::vector<TimedPose> ref;
  std::vector<TimedPose> est;
  Matching matching = Matching::by_time;
};

/// As evo loads them; evo keeps repeated timestamps (fr2_desk_groundtruth.txt has one, V102.txt four).
Loaded load(const std::string& format, const std::string& ref, const std::string& est) {
  const std::string ref_path = test::shared_data(kDir + "/" + ref);
  const std::string est_path = test::shared_data(kDir + "/" + est);
  constexpr auto order = io::TimeOrder::non_decreasing;
  if (format == "tum") {
    return {timed_poses(io::read_tum_poses(ref_path, order)), timed_poses(io::read_tum_poses(est_path, order))};
  }
  if (format == "kitti") {
    return {timed_poses(io::read_kitti_matrices(ref_path)), timed_poses(io::read_kitti_matrices(est_path)),
            Matching::by_index};
  }
  if (format == "euroc") {
    return {timed_poses(io::read_euroc_csv_poses(ref_path, order)), timed_poses(io::read_tum_poses(est_path, order))};
  }
  throw Error("unknown format " + format);
}

/// The evo metric a row key names, as our configuration and the statistics it selects.
struct Metric {
  Alignment alignment = Alignment::none;
  RpeConfig rpe;
  enum { ate, rpe_trans, rpe_rot } what = ate;
};

Metric metric_of(const std::string& key) {
  if (key == "ape_trans_noalign") return {Alignment::none, {}, Metric::ate};
  if (key == "ape_trans_se3") return {Alignment::se3, {}, Metric::ate};
  if (key == "ape_trans_sim3") return {Alignment::sim3, {}, Metric::ate};
  if (key == "rpe_trans_delta1f_noalign") return {Alignment::none, {}, Metric::rpe_trans};
  if (key == "rpe_trans_delta1f_sim3") return {Alignment::sim3, {}, Metric::rpe_trans};
  if (key == "rpe_angle_deg_delta1f_noalign") return {Alignment::none, {}, Metric::rpe_rot};
  if (key == "rpe_trans_delta10m_noalign") return {Alignment::none, {10.0, DeltaUnit::metres}, Metric::rpe_trans};
  throw Error("reference_metrics.json: unknown metric " + key);
}

double relative_difference(double ours, double reference) {
  if (ours == reference) return 0.0;
  return std::abs(ours - reference) / std::max(std::abs(ours), std::abs(reference));
}

TEST(EvoReference, EveryRowMatchesEvo) {
  FEDNAV_REQUIRE_SHARED_DATA(kDir + "/reference_metrics.json");
  const auto rows = nlohmann::json::parse(io::read_text_file(test::shared_data(kDir + "/reference_metrics.json")));
  ASSERT_TRUE(rows.is_array());
  ASSERT_EQ(rows.size(), 5u);

  std::ostringstream table;
  table << "| reference | estimate | format | metric | matched | rmse fednav | rmse evo | max. relative difference "
           "(rmse, mean, median, std, min, max, sse) |\n"
        << "|---|---|---|---|---|---|---|---|\n";
  double worst = 0.0;
  std::size_t compared = 0;
  for (const auto& row : rows) {
    const std::string format = row.at("format");
    const std::string ref = row.at("ref");
    const std::string est = row.at("est");
    SCOPED_TRACE(ref + " vs " + est);
    const Loaded data = load(format, ref, est);
    for (const auto& [key, stats] : row.items()) {
      if (!stats.is_object()) continue;
      SCOPED_TRACE(key);
      const Metric metric = metric_of(key);
      EvaluationConfig config;
      config.matching = data.matching;
      config.alignment = metric.alignment;
      config.rpe = metric.rpe;
      const EvaluationResult result = evaluate(data.ref, data.est, config);
      EXPECT_EQ(result.matched, row.at("n_matched").get<std::size_t>());
      const ErrorStatistics& ours = metric.what == Metric::ate         ? result.ate.translation
                                    : metric.what == Metric::rpe_trans ? result.rpe.translation
                                                                       : result.rpe.rotation_deg;
      const std::map<std::string, double> values = {{"rmse", ours.rmse},
                                                    {"mean", ours.mean},
                                                    {"median", ours.median},
                                                    {"std", ours.std},
                                                    {"min", ours.min},
                                                    {"max", ours.max},
                                                    {"sse", ours.rmse * ours.rmse * static_cast<double>(ours.count)}};
      double row_worst = 0.0;
      for (const auto& [name, value] : values) {
        const double reference = stats.at(name);
        const double difference = relative_difference(value, reference);
        EXPECT_LE(difference, 1e-6) << name << ": fednav " << value << ", evo " << reference;
        row_worst = std::max(row_worst, difference);
        ++compared;
      }
      worst = std::max(worst, row_worst);
      table << "| " << ref << " | " << est << " | " << format << " | " << key << " | " << result.matched << " | "
            << nlohmann::json(ours.rmse).dump() << " | " << stats.at("rmse").dump() << " | " << row_worst << " |\n";
    }
  }
  table << "\n" << compared << " values compared; largest relative difference " << worst << ".\n";
  std::ofstream(test::scratch_dir("eval_reference") + "/evo_comparison.md") << table.str();
  EXPECT_EQ(compared, 5u * 6u * 7u + 2u * 7u);
}

}  // namespace
}  // namespace fednav::eval
