// fednav run: every method on one dataset (fednav layout, EuRoC MAV), trajectories, metrics and figures
// (docs/design.md, "Command line").
#include "command.hpp"
#include "progress.hpp"

#include <fednav/io/dataset.hpp>
#include <fednav/io/rosbag_writer.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/pipeline/report.hpp>
#include <fednav/pipeline/run.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>

namespace fednav::cli {
namespace {

struct RunOptions {
  std::string dataset;
  std::string out;
  std::string config;
  std::string methods;         // empty: the file's, else all
  std::string federated_mode;  // empty: the file's, else hybrid
  std::string sensors;         // a sensors.yaml for a bag's mountings
  bool json = false;
};

void print_summary(const pipeline::RunResult& result) {
  std::cerr << fmt::format("fednav run: {} ({:.1f} s of recording)\n", result.dataset, result.duration);
  for (const std::string& note : result.notes) std::cerr << "  note: " << note << "\n";
  std::cerr << fmt::format("  {:<20} {:>9} {:>9} {:>9} {:>10} {:>8}\n", "method", "mean [m]", "p95 [m]", "ATE [m]",
                           "align", "CPU [s]");
  for (const pipeline::MethodRun& m : result.methods) {
    if (!m.ran) {
      std::cerr << fmt::format("  {:<20} {}\n", pipeline::to_string(m.method), m.note);
      continue;
    }
    if (m.metrics) {
      const auto& x = *m.metrics;
      std::cerr << fmt::format(
          "  {:<20} {:>9.3f} {:>9.3f} {:>9} {:>10} {:>8.2f}\n", pipeline::to_string(m.method), x.horizontal.mean,
          x.horizontal.p95, x.ate ? fmt::format("{:.3f}", x.ate->rmse) : std::string("—"), x.ate_alignment, m.seconds);
    } else {
      std::cerr << fmt::format("  {:<20} {:>9} {:>9} {:>9} {:>10} {:>8.2f}", pipeline::to_string(m.method), "—", "—",
                               "—", "", m.seconds);
      if (!m.trajectory.empty()) {
        const Eigen::Vector3d p = m.trajectory.poses().back().translation();
        std::cerr << fmt::format("  final position ({:.3f}, {:.3f}, {:.3f}) m", p.x(), p.y(), p.z());
      }
      std::cerr << "\n";
    }
  }
}

// OUT/trajectories.bag: each method's trajectory as nav_msgs/Odometry on /fednav/<method>/odom
// ('-' becomes '_': ROS names allow letters, digits, '_' and '/').
std::string write_trajectories_bag(const pipeline::RunResult& result, const std::string& out) {
  std::vector<std::string> topics;
  std::vector<io::OdometryTrack> tracks;
  for (const pipeline::MethodRun& m : result.methods) {
    if (!m.ran || m.trajectory.empty()) continue;
    std::string name = pipeline::to_string(m.method);
    std::replace(name.begin(), name.end(), '-', '_');
    tracks.push_back({"/fednav/" + name + "/odom", &m.trajectory});
  }
  const std::string path = out + "/trajectories.bag";
  io::write_odometry_bag(path, tracks, "odom", "base_link");
  return path;
}

int run(const RunOptions& o) {
  pipeline::RunConfig config = o.config.empty() ? pipeline::RunConfig{} : pipeline::read_run_config(o.config);
  if (!o.methods.empty()) config.methods = pipeline::parse_methods(o.methods);
  if (!o.federated_mode.empty()) config.federated_mode = o.federated_mode;
  io::DatasetOptions open_options;
  open_options.sensors_file = o.sensors;
  const io::Dataset dataset = io::Dataset::open(o.dataset, open_options);
  const pipeline::RunResult result = pipeline::run(dataset, config, stage_progress());
  pipeline::write_run(result, o.out);
  const std::string bag = io::rosbag_supported() ? ", " + write_trajectories_bag(result, o.out) : std::string();
  std::string figures;
  for (const std::string& path : pipeline::write_figures(dataset.groundtruth_series(), result, o.out))
    figures += ", " + path;
  print_summary(result);
  std::cerr << "  wrote " << o.out << "/<method>.tum, " << o.out << "/metrics.json" << bag << figures << " and "
            << o.out << "/config.yaml\n";
  if (o.json) std::cout << pipeline::metrics_json(result) << "\n";
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  add_command(
      app, "run",
      "Run every positioning method on one dataset (fednav layout or EuRoC MAV): free INS, LiDAR odometry,\n"
      "direct and ORB visual odometry, INS/LiDAR, the federated filters and the centralised EKF. Writes\n"
      "OUT/<method>.tum, OUT/metrics.json (horizontal error without alignment, ATE after SE(3)/Sim(3)),\n"
      "OUT/trajectories.png (top view), OUT/errors.png (error over time, with ground truth) and\n"
      "OUT/config.yaml (the settings used, also in metrics.json under \"config\").",
      [options](CLI::App& sub) {
        sub.add_option("--dataset", options->dataset, "dataset folder")->required();
        sub.add_option("--out", options->out, "output folder (created)")->required();
        sub.add_option("--config", options->config,
                       "settings file (sections run and navigator; fednav config prints the defaults);\n"
                       "--methods and --federated-mode override it");
        sub.add_option("--methods", options->methods,
                       "comma-separated: all (default), ins, lidar, lidar-paper, visual, visual-orb, lidar-ins, "
                       "federated, federated-paper, federated-classic, federated-adaptive, centralized, odom-ins, "
                       "odom-gnss-ins");
        sub.add_option("--sensors", options->sensors,
                       "ROS bags: a sensors.yaml giving the mountings /tf_static lacks (odometry0, gnss0, ...),\n"
                       "read instead of one beside the bag");
        sub.add_option(
            "--federated-mode", options->federated_mode,
            "main-filter mode of 'federated' and 'federated-paper': hybrid (default: the paper's hybrid filter,\n"
            "corrected), paper-wls (eqs. 18-19 as printed), classic, classic-no-reset, adaptive");
        sub.add_flag("--json", options->json, "print the metrics object on stdout");
      },
      [options]() { return run(*options); });
}

}  // namespace fednav::cli
