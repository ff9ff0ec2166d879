// bench_sim: simulate 60 s of the office (zigzag path) with every sensor and report the rates
// against real time; then the camera renderer's block speed-up against one ray per pixel.
//   build/bench/bench_sim [--out DIR] [--seconds S]   (default: a folder under the system temp, 60 s)
#include <fednav/core/order_statistics.hpp>
#include <fednav/sim/camera_renderer.hpp>
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/simulator.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace fednav;

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The whole simulator: `seconds` of the office on the zigzag path into `out`, rates per sensor.
void bench_simulation(const std::string& out, double seconds) {
  std::filesystem::remove_all(out);
  sim::SimulationConfig config;
  config.world = "office";
  config.path = "zigzag";
  config.duration = seconds;
  const double cpu0 = cpu_seconds();
  const sim::SimulationResult r = sim::simulate(config, out);
  const double cpu = cpu_seconds() - cpu0;
  fmt::print("simulate office/zigzag, {:.0f} s of data, all sensors, one thread\n", r.duration);
  fmt::print("  total          {:7.1f} s wall, {:7.1f} s CPU  -> {:.2f}x real time (wall), {:.2f}x (CPU)\n",
             r.seconds_total, cpu, r.duration / r.seconds_total, r.duration / cpu);
  fmt::print("  IMU+mag+truth  {:7.2f} s wall  {:10.0f} IMU samples/s\n", r.seconds_imu,
             static_cast<double>(r.imu) / r.seconds_imu);
  fmt::print(
      "  LiDAR          {:7.2f} s wall  {:10.1f} scans/s   (10 Hz sensor: {:.1f}x real time), incl. .bin writing\n",
      r.seconds_lidar, static_cast<double>(r.lidar) / r.seconds_lidar,
      static_cast<double>(r.lidar) / r.seconds_lidar / 10.0);
  fmt::print(
      "  camera         {:7.2f} s wall  {:10.1f} frames/s  (30 Hz sensor: {:.1f}x real time), incl. PNG writing\n",
      r.seconds_camera, static_cast<double>(r.camera) / r.seconds_camera,
      static_cast<double>(r.camera) / r.seconds_camera / 30.0);
}

// Camera rendering alone: block quadtree (default) against one ray per pixel, median per frame.
void bench_rendering() {
  const sim::World world = sim::load_world("office");
  const auto caster = sim::make_ray_caster(world);
  const sim::TextureBank textures(world, 1);
  const sim::PathSpec path = sim::load_path("zigzag");
  const sim::GroundTruth truth(path.route(), path.motion);
  const sim::SensorSuite suite = sim::default_sensor_suite();
  const auto pose = [&](Time t) { return truth.at(t).T_world_body * suite.camera.T_body_sensor; };
  for (int block : {8, 1}) {
    sim::CameraRenderConfig rc = suite.render;
    rc.block = block;
    sim::CameraRenderer renderer(world, *caster, textures, suite.camera, rc, 1);
    std::vector<double> times;
    std::size_t rays = 0;
    for (int k = 0; k < 15; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      (void)renderer.render(10.0 + 4.0 * k, pose);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      rays += renderer.rays_cast();
    }
    const double median = upper_median(times, 0.0);
    fmt::print("  render only, block {}: median {:6.2f} ms/frame ({:.0f} frames/s), {:.0f} rays/frame\n", block,
               1e3 * median, 1.0 / median, static_cast<double>(rays) / 15.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = (std::filesystem::temp_directory_path() / "fednav_bench_sim").string();
  double seconds = 60.0;
  CLI::App app{"Simulator speed against real time, and the camera renderer's block speed-up"};
  app.add_option("--out", out, "dataset folder written (replaced)")->capture_default_str();
  app.add_option("--seconds", seconds, "simulated seconds")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    bench_simulation(out, seconds);
    bench_rendering();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
