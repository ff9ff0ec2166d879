// fednav eval: absolute and relative trajectory error of an estimate against ground truth, computed
// as evo_ape / evo_rpe compute them with the same settings (docs/design.md).
#include "command.hpp"

#include <fednav/core/error.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/trajectory_io.hpp>

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace fednav::cli {
namespace {

struct EvalOptions {
  std::string gt;
  std::string est;
  std::string format = "tum";
  std::string align = "none";
  double max_dt = 0.01;
  double delta = 1.0;
  std::string delta_unit = "f";
  std::string gt_times;
  std::string est_times;
  bool json = false;
};

/// The two pose lists and how to match them, loaded as evo loads them (repeated timestamps kept).
struct Inputs {
  std::vector<eval::TimedPose> gt;
  std::vector<eval::TimedPose> est;
  eval::Matching matching = eval::Matching::by_time;
};

std::vector<eval::TimedPose> read_kitti(const std::string& path, const std::string& times_path) {
  const auto matrices = io::read_kitti_matrices(path);
  if (times_path.empty()) return eval::timed_poses(matrices);
  const std::vector<Time> times = io::read_times(times_path);
  if (times.size() != matrices.size()) {
    throw FileError(times_path, std::to_string(times.size()) + " times for the " + std::to_string(matrices.size()) +
                                    " poses of " + path);
  }
  return eval::timed_poses(matrices, times);
}

Inputs load(const EvalOptions& o) {
  constexpr auto order = io::TimeOrder::non_decreasing;
  if (o.format != "kitti" && (!o.gt_times.empty() || !o.est_times.empty())) {
    throw Error("--gt-times and --est-times are for --format kitti only");
  }
  if (o.format == "tum") {
    return {eval::timed_poses(io::read_tum_poses(o.gt, order)), eval::timed_poses(io::read_tum_poses(o.est, order))};
  }
  if (o.format == "euroc") {
    return {eval::timed_poses(io::read_euroc_csv_poses(o.gt, order)),
            eval::timed_poses(io::read_tum_poses(o.est, order))};
  }
  if (o.format == "kitti") {
    if (o.gt_times.empty() != o.est_times.empty()) {
      throw Error("--format kitti: give both --gt-times and --est-times (matching by time) or neither (by index)");
    }
    return {read_kitti(o.gt, o.gt_times), read_kitti(o.est, o.est_times),
            o.gt_times.empty() ? eval::Matching::by_index : eval::Matching::by_time};
  }
  throw Error("--format '" + o.format + "' is not one of tum, kitti, euroc");
}

/// evo keeps poses with a repeated timestamp; say so, since a Trajectory would refuse them.
void note_repeated_times(const std::vector<eval::TimedPose>& poses, const std::string& path) {
  std::size_t repeated = 0;
  for (std::size_t i = 1; i < poses.size(); ++i) repeated += poses[i].time == poses[i - 1].time ? 1 : 0;
  if (repeated > 0) {
    std::cerr << "fednav eval: note: " << path << ": " << repeated
              << " repeated timestamp(s), kept as evo keeps them\n";
  }
}

nlohmann::json to_json(const eval::ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"p95", s.p95}};
}

std::string table_row(const std::string& name, const eval::ErrorStatistics& s) {
  return fmt::format("{:<22}{:>12.6g}{:>12.6g}{:>12.6g}{:>12.6g}{:>12.6g}{:>12.6g}{:>12.6g}{:>8}\n", name, s.rmse,
                     s.mean, s.median, s.std, s.min, s.max, s.p95, s.count);
}

int run_eval(const EvalOptions& o) {
  eval::EvaluationConfig config;
  config.association.max_dt = o.max_dt;
  config.alignment = eval::parse_alignment(o.align);
  config.rpe.delta = o.delta;
  config.rpe.unit = eval::parse_delta_unit(o.delta_unit);
  const Inputs inputs = load(o);
  config.matching = inputs.matching;
  note_repeated_times(inputs.gt, o.gt);
  note_repeated_times(inputs.est, o.est);

  eval::EvaluationResult r;
  try {
    r = eval::evaluate(inputs.gt, inputs.est, config);
  } catch (const Error& e) {
    throw Error(o.est + " against " + o.gt + ": " + e.what());
  }

  std::string text = fmt::format("{} matched poses ({} against {}), alignment {}", r.matched, o.est, o.gt, o.align);
  if (config.alignment == eval::Alignment::sim3) text += fmt::format(" (scale {:.6g})", r.alignment.scale);
  text += fmt::format(", RPE delta {} {} ({} pairs)\n", o.delta, o.delta_unit, r.rpe.pairs.size());
  text += fmt::format("{:<22}{:>12}{:>12}{:>12}{:>12}{:>12}{:>12}{:>12}{:>8}\n", "metric", "rmse", "mean", "median",
                      "std", "min", "max", "p95", "count");
  text += table_row("ATE 3D [m]", r.ate.translation);
  text += table_row("ATE horizontal [m]", r.ate.horizontal);
  text += table_row("RPE translation [m]", r.rpe.translation);
  text += table_row("RPE rotation [deg]", r.rpe.rotation_deg);

  if (!o.json) {
    std::cout << text;
    return 0;
  }
  std::cerr << text;
  std::vector<double> transform(16);
  const Eigen::Matrix4d T = r.alignment.T_ref_est.matrix();
  for (int i = 0; i < 16; ++i) transform[static_cast<std::size_t>(i)] = T(i / 4, i % 4);
  print_json({{"matched", r.matched},
              {"ate", to_json(r.ate.translation)},
              {"ate_xy", to_json(r.ate.horizontal)},
              {"rpe",
               {{"trans", to_json(r.rpe.translation)},
                {"rot_deg", to_json(r.rpe.rotation_deg)},
                {"delta", o.delta},
                {"delta_unit", o.delta_unit},
                {"pairs", r.rpe.pairs.size()}}},
              {"alignment", {{"method", o.align}, {"scale", r.alignment.scale}, {"T_ref_est", transform}}}});
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  add_command(
      app, "eval",
      "Absolute (ATE) and relative (RPE) trajectory error of an estimate against ground truth, computed as\n"
      "evo_ape / evo_rpe compute them with the same settings; the alignment applies to both metrics.\n"
      "Statistics: rmse, mean, median, std, min, max, p95 (metres; RPE rotation in degrees).",
      [options](CLI::App& sub) {
        sub.add_option("--gt", options->gt, "ground-truth (reference) trajectory file")->required();
        sub.add_option("--est", options->est, "estimated trajectory file")->required();
        sub.add_option("--format", options->format,
                       "file format: tum (both 't x y z qx qy qz qw', t in s), kitti (both 12 numbers per line,\n"
                       "3x4 [R|t] row-major, no times), euroc (ground truth EuRoC/ASL csv 't[ns],p xyz,q wxyz,...',\n"
                       "estimate TUM)")
            ->check(CLI::IsMember({"tum", "kitti", "euroc"}))
            ->default_str("tum");
        sub.add_option("--align", options->align,
                       "alignment of the estimate to the ground truth by Umeyama's method on the matched\n"
                       "positions: none, se3 (rotation + translation), sim3 (also scale, for monocular estimates)")
            ->check(CLI::IsMember({"none", "se3", "sim3"}))
            ->default_str("none");
        sub.add_option("--max-dt", options->max_dt,
                       "largest time difference of a matched pose pair, s (evo's --t_max_diff)")
            ->check(CLI::PositiveNumber)
            ->default_str("0.01");
        sub.add_option("--delta", options->delta,
                       "RPE step between the poses of a pair: frames (positive integer) or metres of travelled\n"
                       "path of the estimate, see --delta-unit")
            ->check(CLI::PositiveNumber)
            ->default_str("1");
        sub.add_option("--delta-unit", options->delta_unit, "unit of --delta: f (frames) or m (metres)")
            ->check(CLI::IsMember({"f", "m"}))
            ->default_str("f");
        sub.add_option("--gt-times", options->gt_times,
                       "--format kitti: times file of the ground truth (one time in s per line, e.g. KITTI's\n"
                       "times.txt); with --est-times the poses are matched by time, without both index by index\n"
                       "(the two files must then have the same number of poses)");
        sub.add_option("--est-times", options->est_times, "--format kitti: times file of the estimate");
        sub.add_flag("--json", options->json,
                     "print one JSON object on stdout: {matched, ate, ate_xy, rpe {trans, rot_deg}, alignment};\n"
                     "the table then goes to stderr");
      },
      [options]() { return run_eval(*options); });
}

}  // namespace fednav::cli
