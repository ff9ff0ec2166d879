// bench_sim_realism: the simulated sensors beside real ones, with the same estimators
// (sim/realism.hpp); the tables of docs/sim.md, "Simulated against real".
//   build/bench/bench_sim_realism [--dataset DIR] [--hours H] [--frames N]
// 1. IMU: H hours (default 2) of a still, level simulated MPU-9250 → Allan deviation figures,
//    beside the configured values and imu_utils' Allan figures of real IMUs
//    (../shared/data/imu/allan_variance_imu_utils).
// 2. Camera: noise σ per brightness, edge widths and radial brightness of N frames (default 60,
//    evenly spread) of the simulated dataset DIR (`fednav simulate`; default: 30 s of the office
//    zigzag, seed 11, camera only, simulated into a temporary folder) beside the first 200 TUM
//    RGB-D fr3/teddy frames (../shared/data/vision/tum_fr3_teddy_first200).
#include "bench_common.hpp"

#include <fednav/io/config_map.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/imu_model.hpp>
#include <fednav/sim/realism.hpp>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <numbers>

namespace {

using namespace fednav;

// Allan figures averaged over three axes of a still IMU (gyro rates or accelerometer forces with
// gravity removed).
struct TriadFigures {
  sim::AllanFigures gyro, accel;
};

TriadFigures simulated_allan(double hours) {
  const sim::ImuModelConfig config;
  sim::ImuSimulator imu(config, 1);
  const auto n = static_cast<std::size_t>(hours * 3600.0 * config.rate_hz);
  std::vector<std::vector<double>> series(6, std::vector<double>(n));
  NavState still;
  for (std::size_t k = 0; k < n; ++k) {
    still.time = static_cast<double>(k) / config.rate_hz;
    const ImuSample s = imu.measure(still);
    for (int a = 0; a < 3; ++a) {
      series[static_cast<std::size_t>(a)][k] = s.angular_velocity[a];
      series[static_cast<std::size_t>(a) + 3][k] = s.specific_force[a];
    }
  }
  TriadFigures f;
  for (std::size_t a = 0; a < 6; ++a) {
    const sim::AllanFigures axis = sim::allan_figures(sim::allan_deviation(series[a], config.rate_hz));
    sim::AllanFigures& sum = a < 3 ? f.gyro : f.accel;
    sum.noise_density += axis.noise_density / 3.0;
    sum.random_walk += axis.random_walk / 3.0;
    sum.bias_instability += axis.bias_instability / 3.0;
  }
  return f;
}

// imu_utils' figures ("avg-axis" gyr_n, gyr_w, acc_n, acc_w) of one real IMU.
struct RealFigures {
  double gyr_n = NAN, gyr_w = NAN, acc_n = NAN, acc_w = NAN;
};

RealFigures imu_utils_figures(const std::string& path) {
  std::string text = io::read_text_file(path);
  if (text.rfind("%YAML:", 0) == 0) text = text.substr(text.find('\n'));  // OpenCV header
  io::ConfigMap map = io::ConfigMap::parse(text, path);
  RealFigures f;
  io::ConfigMap gyro = map.child("Gyr").child("avg-axis"), accel = map.child("Acc").child("avg-axis");
  gyro.require("gyr_n", f.gyr_n);
  gyro.require("gyr_w", f.gyr_w);
  accel.require("acc_n", f.acc_n);
  accel.require("acc_w", f.acc_w);
  return f;
}

void imu_table(double hours) {
  const sim::ImuModelConfig c;
  const TriadFigures s = simulated_allan(hours);
  fmt::print("IMU, Allan deviation of {:.1f} h still (simulated MPU-9250, seed 1, warm-up included)\n", hours);
  fmt::print("| figure | configured | simulated, from Allan | BMI160 | ADIS16448 | DJI A3 | Xsens MTi-100 |\n");
  fmt::print("|---|---|---|---|---|---|---|\n");
  std::map<std::string, RealFigures> real;
  const std::string dir = bench::shared_data_dir() + "/imu/allan_variance_imu_utils/";
  for (const char* name : {"BMI160", "16448", "A3", "xsens"}) {
    const std::string file = dir + name + "_imu_param.yaml";
    if (bench::present_or_skip(file, std::string("imu_utils figures of ") + name)) real[name] = imu_utils_figures(file);
  }
  const auto row = [&](const char* what, double configured, double simulated, double RealFigures::*field) {
    std::string line = fmt::format("| {} | {:.3g} | {:.3g} |", what, configured, simulated);
    for (const char* name : {"BMI160", "16448", "A3", "xsens"})
      line += real.contains(name) ? fmt::format(" {:.3g} |", real.at(name).*field) : " – |";
    fmt::print("{}\n", line);
  };
  row("gyro white noise, rad/s/√Hz", c.gyro.noise_density, s.gyro.noise_density, &RealFigures::gyr_n);
  row("gyro bias random walk, rad/s²/√Hz", c.gyro.random_walk, s.gyro.random_walk, &RealFigures::gyr_w);
  row("accel white noise, m/s²/√Hz", c.accel.noise_density, s.accel.noise_density, &RealFigures::acc_n);
  row("accel bias random walk, m/s³/√Hz", c.accel.random_walk, s.accel.random_walk, &RealFigures::acc_w);
  fmt::print("| gyro bias instability, rad/s | {:.3g} | {:.3g} | | | | |\n", c.gyro.bias_instability,
             s.gyro.bias_instability);
  fmt::print("| accel bias instability, m/s² | {:.3g} | {:.3g} | | | | |\n\n", c.accel.bias_instability,
             s.accel.bias_instability);
}

// The image statistics of one set of frames.
struct ImageStats {
  std::vector<sim::NoiseBin> noise;
  std::vector<double> widths, radial;
  std::size_t frames = 0;
};

template <class NextImage>
ImageStats image_stats(std::size_t frames, NextImage next) {
  sim::NoiseMeter noise;
  sim::RadialProfile radial;
  ImageStats s;
  for (std::size_t i = 0; i < frames; ++i) {
    const io::Image8 image = next(i);
    noise.add(image);
    radial.add(image);
    const std::vector<double> w = sim::edge_widths(image);
    s.widths.insert(s.widths.end(), w.begin(), w.end());
  }
  s.noise = noise.bins();
  s.radial = radial.relative();
  s.frames = frames;
  return s;
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? NAN : sum / static_cast<double>(v.size());
}

void camera_tables(const ImageStats& sim, const ImageStats& tum) {
  fmt::print("Camera, {} simulated frames beside {} TUM fr3/teddy frames (grey)\n", sim.frames, tum.frames);
  fmt::print("| brightness, DN | σ simulated, DN | σ TUM, DN |\n|---|---|---|\n");
  std::map<int, std::pair<double, double>> rows;
  for (const sim::NoiseBin& b : sim.noise) rows[static_cast<int>(b.brightness)].first = b.sigma;
  for (const sim::NoiseBin& b : tum.noise) rows[static_cast<int>(b.brightness)].second = b.sigma;
  for (const auto& [brightness, sigmas] : rows)
    fmt::print("| {} | {:.2f} | {:.2f} |\n", brightness, sigmas.first, sigmas.second);
  fmt::print("\n| edge width, px | simulated | TUM |\n|---|---|---|\n");
  fmt::print("| median | {:.1f} | {:.1f} |\n", bench::median_or_nan(sim.widths), bench::median_or_nan(tum.widths));
  fmt::print("| mean | {:.2f} | {:.2f} |\n", mean(sim.widths), mean(tum.widths));
  fmt::print("| edges per frame | {:.0f} | {:.0f} |\n", static_cast<double>(sim.widths.size()) / sim.frames,
             static_cast<double>(tum.widths.size()) / tum.frames);
  fmt::print("\n| radius / corner | simulated | TUM | cos⁴ (460 px focal) |\n|---|---|---|---|\n");
  for (std::size_t i = 0; i < sim.radial.size(); ++i) {
    const double r = (static_cast<double>(i) + 0.5) / static_cast<double>(sim.radial.size());
    const double angle = std::atan(r * 400.0 / 460.0), centre = std::atan(0.5 / sim.radial.size() * 400.0 / 460.0);
    fmt::print("| {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", r, sim.radial[i], tum.radial.at(i),
               std::pow(std::cos(angle) / std::cos(centre), 4));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_sim_realism: the simulated IMU and camera beside real recordings"};
  std::string dataset;
  double hours = 2.0;
  std::size_t frames = 60;
  app.add_option("--dataset", dataset, "simulated dataset (fednav simulate) for the camera tables");
  app.add_option("--hours", hours, "hours of still IMU for the Allan deviation")->capture_default_str();
  app.add_option("--frames", frames, "simulated frames to measure")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  imu_table(hours);
  const std::string tum = bench::shared_data_dir() + "/vision/tum_fr3_teddy_first200/rgb";
  if (!bench::present_or_skip(tum, "camera tables")) return 0;
  const std::string scratch = (std::filesystem::temp_directory_path() / "fednav-sim-realism").string();
  if (dataset.empty()) {
    sim::SimulationConfig config;
    config.seed = 11;
    config.duration = 30.0;
    config.pictures = false;
    config.sensors.use_lidar = false;
    std::filesystem::remove_all(scratch);
    (void)sim::simulate(config, scratch);
    dataset = scratch;
  }
  std::vector<std::string> tum_files;
  for (const auto& e : std::filesystem::directory_iterator(tum)) tum_files.push_back(e.path().string());
  std::sort(tum_files.begin(), tum_files.end());
  const ImageStats real = image_stats(tum_files.size(), [&](std::size_t i) { return io::read_png_grey(tum_files[i]); });
  const io::Dataset d = io::Dataset::open(dataset);
  const std::size_t n = std::min(frames, d.camera_index().size());
  const ImageStats simulated = image_stats(n, [&](std::size_t i) {
    const CameraFrame f = d.load_camera_frame(i * d.camera_index().size() / n);
    return io::Image8{f.width, f.height, 1, f.pixels};
  });
  camera_tables(simulated, real);
  std::filesystem::remove_all(scratch);
  return 0;
}
