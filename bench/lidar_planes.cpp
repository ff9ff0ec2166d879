// bench_lidar_planes: plane residuals of real 16-line scans (sad_16line_ring) against simulated
// office sweeps, per range bin: points are binned by range, cut into voxels (larger with range, so
// that a patch spans several rings), a plane is fitted to each planar patch (PCA) and the
// |residual| of its points collected. Prints the median and 90th percentile per bin, as a
// Markdown table (docs/sim.md, "LiDAR against real scans").
//   build/bench/bench_lidar_planes [--scans N]   (simulated sweeps along the zigzag, default 20)
#include "bench_common.hpp"

#include <fednav/core/order_statistics.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/lidar_model.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

namespace {

using namespace fednav;

// Range bins (m) and the voxel edge used in each (about three ring spacings of 2° at the bin's start,
// at least 1 m).
constexpr std::array<double, 6> kBinEdges = {0.0, 5.0, 10.0, 20.0, 40.0, 80.0};
constexpr std::array<double, 5> kVoxel = {1.0, 1.0, 1.5, 3.0, 6.0};
constexpr std::size_t kBins = kVoxel.size();

// |residuals| per range bin, and the patch count.
struct Residuals {
  std::array<std::vector<double>, kBins> values;
  std::array<int, kBins> patches{};
};

// A patch is kept when it spans two directions (second eigenvalue over (0.15 m)²) and is flat
// (RMS off-plane below 0.1 m: walls, floors, façades, not bushes).
void add_patch(const std::vector<Eigen::Vector3d>& points, std::size_t bin, Residuals& out) {
  if (points.size() < 8) return;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.eigenvalues()(1) < 0.15 * 0.15 || eig.eigenvalues()(0) > 0.1 * 0.1) return;
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  for (const auto& p : points) out.values[bin].push_back(std::abs(normal.dot(p - mean)));
  ++out.patches[bin];
}

// Adds the patches of one scan (points in the sensor frame).
void add_scan(const std::vector<Eigen::Vector3d>& points, Residuals& out) {
  for (std::size_t bin = 0; bin < kBins; ++bin) {
    std::map<std::tuple<long, long, long>, std::vector<Eigen::Vector3d>> voxels;
    for (const auto& p : points) {
      const double r = p.norm();
      if (r < kBinEdges[bin] || r >= kBinEdges[bin + 1]) continue;
      const Eigen::Vector3d v = (p / kVoxel[bin]).array().floor();
      voxels[{static_cast<long>(v.x()), static_cast<long>(v.y()), static_cast<long>(v.z())}].push_back(p);
    }
    for (const auto& [key, patch] : voxels) add_patch(patch, bin, out);
  }
}

Residuals real_scans() {
  Residuals out;
  for (const char* name : {"first.pcd", "second.pcd", "scan_example.pcd"}) {
    const std::string file = bench::shared_data_dir() + "/lidar/sad_16line_ring/" + name;
    if (!std::filesystem::exists(file)) {
      fmt::print(stderr, "skipping {}: not found\n", file);
      continue;
    }
    add_scan(io::read_cloud_file(file).cloud.points, out);
  }
  return out;
}

// `scans` sweeps spread along the office zigzag, with the given LiDAR model (people walking).
Residuals simulated_scans(const sim::LidarModelConfig& model, int scans) {
  const sim::World world = sim::load_world("office");
  const auto caster = sim::make_ray_caster(world);
  const sim::PathSpec path = sim::load_path("zigzag");
  const sim::GroundTruth truth(path.route(), path.motion);
  const sim::SensorSuite suite = sim::default_sensor_suite();
  const sim::People people(world, sim::PeopleConfig{}, 11);
  sim::LidarSimulator lidar(world, *caster, suite.lidar, model, 11, &people);
  Residuals out;
  for (int k = 0; k < scans; ++k) {
    const Time t = truth.duration() * (k + 0.5) / scans;
    const LidarScan scan = lidar.scan(t, [&](Time s) { return truth.at(s).T_world_body * suite.lidar.T_body_sensor; });
    std::vector<Eigen::Vector3d> points;
    for (const LidarPoint& p : scan.points) points.emplace_back(p.x, p.y, p.z);
    add_scan(points, out);
  }
  return out;
}

std::string cell(const Residuals& r, std::size_t bin) {
  if (r.values[bin].size() < 50) return "–";
  return fmt::format("{:.1f} / {:.1f} ({})", 100.0 * median(r.values[bin]), 100.0 * percentile(r.values[bin], 0.9),
                     r.patches[bin]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plane residuals: real 16-line scans against simulated office sweeps"};
  int scans = 20;
  app.add_option("--scans", scans, "simulated sweeps along the zigzag");
  CLI11_PARSE(app, argc, argv);
  const Residuals real = real_scans();
  const Residuals simulated = simulated_scans(sim::LidarModelConfig{}, scans);
  const Residuals ideal = simulated_scans(sim::LidarModelConfig::ideal(), scans);
  fmt::print("|residual| median / 90th percentile in cm (planar patches)\n\n");
  fmt::print("| range (m) | real sad_16line_ring | simulated, default model | simulated, ideal sensor |\n");
  fmt::print("|---|---|---|---|\n");
  for (std::size_t bin = 0; bin < kBins; ++bin) {
    fmt::print("| {:.0f}–{:.0f} | {} | {} | {} |\n", kBinEdges[bin], kBinEdges[bin + 1], cell(real, bin),
               cell(simulated, bin), cell(ideal, bin));
  }
  return 0;
}
