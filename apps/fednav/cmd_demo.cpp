// fednav demo: simulates the built-in office on the paper's two paths, runs every method, prints
// the paper's Tables 2–3 beside ours and writes a report with the trajectory plots (Figs. 11–12)
// and the error plots.
#include "command.hpp"
#include "progress.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/pipeline/report.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace fednav::cli {
namespace {

struct DemoOptions {
  std::string out = "fednav-demo";
  std::uint64_t seed = 1;
  double duration = 0.0;
  std::string paths = "zigzag,circle";
  std::string methods;  // empty: the file's, else all
  std::string config;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

std::string report(const DemoOptions& o, const std::vector<pipeline::NamedRun>& runs) {
  std::string text = fmt::format(
      "# fednav demo\n\nThe built-in office world, simulated with seed {} on the paper's paths, every method run on "
      "the same data (`fednav demo --out {} --seed {}`).\nHorizontal position error in metres against the ground "
      "truth, no alignment (the robot starts at a known pose); the paper's printed values (Tables 2–3) beside.\n\n",
      o.seed, o.out, o.seed);
  text += "The paper's table with the paper's front ends (scan-to-scan Fig. 2 LiDAR odometry):\n\n" +
          pipeline::paper_table(runs, pipeline::FrontEnds::kPaper);
  text += "\nThe paper's table with our front ends (scan-to-map LiDAR odometry):\n\n" +
          pipeline::paper_table(runs, pipeline::FrontEnds::kOurs);
  text += "\nEvery method:\n\n" + pipeline::results_table(runs);
  text +=
      "\nPer path: the trajectories seen from above over the ground truth, and the horizontal error of each "
      "method over time.\n\n";
  for (const auto& r : runs) {
    text +=
        fmt::format("## {0}\n\n![{0} trajectories]({0}/trajectories.png)\n\n![{0} errors]({0}/errors.png)\n\n", r.path);
    for (const std::string& note : r.result->notes) text += "- " + note + "\n";
    for (const auto& m : r.result->methods) text += "- " + pipeline::to_string(m.method) + ": " + m.note + "\n";
    text += "\n";
  }
  return text;
}

int run(const DemoOptions& o) {
  pipeline::RunConfig base = o.config.empty() ? pipeline::RunConfig{} : pipeline::read_run_config(o.config);
  if (!o.methods.empty()) base.methods = pipeline::parse_methods(o.methods);
  std::filesystem::create_directories(o.out);
  std::vector<pipeline::RunResult> results;
  results.reserve(8);
  std::vector<pipeline::NamedRun> runs;
  std::vector<std::string> paths = split(o.paths);
  for (const std::string& path : paths) {
    sim::SimulationConfig config;
    config.world = "office";
    config.path = path;
    config.seed = o.seed;
    if (o.duration > 0.0) config.duration = o.duration;
    const std::string data_dir = o.out + "/data/" + path;
    std::cerr << fmt::format("fednav demo: simulating the office on the {} path -> {}\n", path, data_dir);
    const auto bar = stage_progress();
    const sim::SimulationResult simulated = sim::simulate(
        config, data_dir, bar ? std::function<void(double)>([bar](double f) { bar("simulate", f); }) : nullptr);
    std::cerr << fmt::format("  {:.0f} s simulated in {:.1f} s\n", simulated.duration, simulated.seconds_total);
    const io::Dataset dataset = io::Dataset::open(data_dir);
    pipeline::RunConfig run_config = base;
    std::cerr << fmt::format("fednav demo: running {} methods on {}\n", run_config.methods.size(), path);
    results.push_back(pipeline::run(dataset, run_config, bar));
    const std::string out_dir = o.out + "/" + path;
    pipeline::write_run(results.back(), out_dir);
    pipeline::write_figures(dataset.groundtruth_series(), results.back(), out_dir);
    runs.push_back({path, &results.back()});
  }
  std::cout << "\nHorizontal position error [m], no alignment (paper: Tables 2-3)\n\nWith the paper's front ends:\n\n"
            << pipeline::paper_table(runs, pipeline::FrontEnds::kPaper) << "\nWith our front ends:\n\n"
            << pipeline::paper_table(runs, pipeline::FrontEnds::kOurs) << "\nEvery method:\n\n"
            << pipeline::results_table(runs) << "\n";
  const std::string report_path = o.out + "/report.md";
  std::ofstream file(report_path);
  file << report(o, runs);
  if (!file) throw FileError(report_path, "cannot write the report");
  std::cout << "Report: " << report_path << " (metrics.json, trajectories and plots per path beside it)\n";
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  add_command(
      app, "demo",
      "Simulate the built-in office on the paper's zigzag and circle paths, run every method, print the paper's\n"
      "Tables 2-3 beside ours and write OUT/report.md with the trajectory plots (Figs. 11-12) and the error plots.",
      [options](CLI::App& sub) {
        sub.add_option("--out", options->out, "output folder (created)")->capture_default_str();
        sub.add_option("--seed", options->seed, "simulation seed")->capture_default_str();
        sub.add_option("--duration", options->duration, "simulated seconds per path (default: the whole path)");
        sub.add_option("--paths", options->paths, "comma-separated built-in paths")->capture_default_str();
        sub.add_option("--methods", options->methods, "methods to run (see fednav run --help; default all)");
        sub.add_option("--config", options->config,
                       "settings file (sections run and navigator; fednav config prints the defaults);\n"
                       "--methods overrides it");
      },
      [options]() { return run(*options); });
}

}  // namespace fednav::cli
