// fednav simulate: writes a dataset (fednav layout, docs/design.md) from the built-in or a
// YAML world, a path, the simulated sensors and a seed; deterministic per seed.
#include "command.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/rosbag_writer.hpp>
#include <fednav/io/sensors_yaml.hpp>
#include <fednav/sim/simulator.hpp>

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace fednav::cli {
namespace {

struct SimulateOptions {
  std::string world = "office";
  std::string path = "zigzag";
  std::uint64_t seed = 1;
  double duration = 0.0;
  std::string faults;
  std::string sensors;
  std::string out;
  std::string format = "folder";
  bool no_camera = false, no_lidar = false, no_pictures = false, global_shutter = false, exact_calibration = false;
  bool json = false;
};

void progress_bar(double fraction) {
  static int last = -1;
  const int percent = static_cast<int>(fraction * 100.0);
  if (percent == last) return;
  last = percent;
  const int filled = percent * 40 / 100;
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(40 - filled), ' ') << "] " << percent << "%"
            << (percent >= 100 ? "\n" : "") << std::flush;
}

// --format rosbag: the dataset is simulated into a folder beside the bag, written as the bag (and
// its X.sensors.yaml), and the folder removed.
std::string folder_for(const SimulateOptions& o) {
  if (o.format == "folder") return o.out;
  if (o.format != "rosbag") throw Error("simulate: --format '" + o.format + "' is not folder or rosbag");
  if (std::filesystem::path(o.out).extension() != ".bag")
    throw Error(o.out + ": --format rosbag needs --out ending in .bag");
  if (!io::rosbag_supported()) throw Error(o.out + ": fednav was built without ROS 1 bag support");
  return o.out + ".folder";
}

void write_bag(const std::string& folder, const std::string& bag) {
  {
    const io::Dataset dataset = io::Dataset::open(folder);
    const io::RosbagWriteResult w = io::write_rosbag(dataset, bag);
    std::cerr << fmt::format("  written as {} ({} IMU, {} clouds, {} images, {} ground truth messages) and {}\n", bag,
                             w.imu, w.lidar, w.camera, w.groundtruth, w.sensors_yaml);
  }
  std::filesystem::remove_all(folder);
}

int run(const SimulateOptions& o) {
  const std::string folder = folder_for(o);
  sim::SimulationConfig config;
  config.world = o.world;
  config.path = o.path;
  config.seed = o.seed;
  if (o.duration > 0.0) config.duration = o.duration;
  config.faults = sim::parse_faults(o.faults);
  if (!o.sensors.empty()) sim::apply(io::read_sensors_yaml(o.sensors), config.sensors);
  if (o.no_camera) config.sensors.use_camera = false;
  if (o.no_lidar) config.sensors.use_lidar = false;
  if (o.global_shutter) config.sensors.camera.line_delay = 0.0;
  if (o.exact_calibration) config.sensors.calibration.enabled = false;
  config.pictures = !o.no_pictures && o.format == "folder";
  const sim::SimulationResult r =
      sim::simulate(config, folder, stderr_is_terminal() ? std::function<void(double)>(progress_bar) : nullptr);
  std::cerr << fmt::format(
      "fednav simulate: {:.1f} s of '{}' on path '{}' (seed {}) -> {}\n"
      "  imu {} samples, magnetometer {}, lidar {} scans, camera {} frames, ground truth {}\n"
      "  {:.1f} s wall clock (imu {:.1f} s, lidar {:.1f} s, camera {:.1f} s)\n",
      r.duration, o.world, o.path, o.seed, r.out, r.imu, r.mag, r.lidar, r.camera, r.groundtruth, r.seconds_total,
      r.seconds_imu, r.seconds_lidar, r.seconds_camera);
  if (folder != o.out) write_bag(folder, o.out);
  if (o.json)
    print_json({{"out", o.out},
                {"imu", r.imu},
                {"lidar", r.lidar},
                {"camera", r.camera},
                {"mag", r.mag},
                {"groundtruth", r.groundtruth},
                {"duration", r.duration},
                {"seconds", r.seconds_total}});
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  add_command(
      app, "simulate",
      "Simulate the robot (IMU 200 Hz, magnetometer, 16-beam LiDAR 10 Hz, camera 30 Hz, ground truth) in an\n"
      "indoor world and write a dataset folder (EuRoC-style fednav layout) plus preview pictures in OUT/preview/.",
      [options](CLI::App& sub) {
        sub.add_option("--world", options->world, "built-in world (office, box_room) or world YAML file")
            ->capture_default_str();
        sub.add_option("--path", options->path, "built-in path (zigzag, circle) or path YAML file")
            ->capture_default_str();
        sub.add_option("--seed", options->seed, "random seed: same seed, same bytes")->capture_default_str();
        sub.add_option("--duration", options->duration, "simulated seconds (default: the whole path)");
        sub.add_option("--faults", options->faults,
                       "faults kind:start:duration, comma-separated; kinds camera-blackout, camera-freeze, "
                       "lidar-dropout, imu-gap (e.g. camera-blackout:60:20,imu-gap:30:0.5)");
        sub.add_option("--sensors", options->sensors, "sensors.yaml overriding rates, intrinsics, mounting, noise");
        sub.add_flag("--no-camera", options->no_camera, "leave the camera out");
        sub.add_flag("--no-lidar", options->no_lidar, "leave the LiDAR out");
        sub.add_flag("--global-shutter", options->global_shutter, "expose all rows at once (default: rolling shutter)");
        sub.add_flag("--exact-calibration", options->exact_calibration,
                     "make the data with the nominal extrinsics and no time offsets (default: drawn errors, "
                     "true values in OUT/truth/calibration.yaml)");
        sub.add_flag("--no-pictures", options->no_pictures, "do not write OUT/preview/*.png");
        sub.add_option("--out", options->out, "output folder (created; an existing dataset is overwritten), or X.bag")
            ->required();
        sub.add_option(
               "--format", options->format,
               "folder (the fednav layout) or rosbag (one ROS 1 bag, --out X.bag, with X.sensors.yaml beside it)")
            ->capture_default_str();
        sub.add_flag("--json", options->json, "print {\"out\",\"imu\",\"lidar\",\"camera\",...} on stdout");
      },
      [options]() { return run(*options); });
}

}  // namespace fednav::cli
