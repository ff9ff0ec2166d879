// bench_lidar_odometry: the scan-to-map LiDAR odometry (lidar::Odometry) on simulated office
// datasets, full length, against ground truth from the known initial pose; beside it, in the same
// process, plain frame-to-frame point-to-plane ICP from the registration module (the baseline) and,
// when it was built as a peer (bench/lidar_odometry.cmake), KISS-ICP's C++ pipeline, single thread.
// Figures per method: ATE (RMSE of the positions after an SE(3) alignment, every scan's pose,
// refused ones included), horizontal position error mean / p95 (m) from the known start,
// relative translation error (% of 10 m segments, KITTI style), final horizontal error, ms per
// scan (median, wall clock) and scans/s (loading included), scans refused.
// KISS-ICP runs three ways: as released (its defaults: 100 m range, 1 m voxels), as released with
// its motion guess reset to the previous pose before each scan (for scans far apart), and with the
// indoor settings of ours (30 m, 0.5 m voxels). It de-skews only scans that have point times.
//
//   build/bench/bench_lidar_odometry [--dataset DIR]... [--scans N] [--seed S] [--cache DIR]
// Without --dataset: the built-in office simulated on the zigzag and circle paths, full length
// (seed --seed), kept under --cache.
#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/trajectory.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/registration/icp.hpp>

#ifdef FEDNAV_HAVE_KISS_ICP
#include <kiss_icp/pipeline/KissICP.hpp>
#endif

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

namespace {

using namespace fednav;

struct Run {
  std::string method;
  std::vector<double> times;   // the instant each pose refers to
  std::vector<SE3> poses;      // T_world_body
  std::vector<double> ms;      // per scan, processing only
  double total_seconds = 0.0;  // loading and processing, every scan
  int failures = 0;
  int degenerate = 0;
};

struct Metrics {
  double ate = 0, mean = 0, p95 = 0, final = 0, rte = 0, ms = 0, scans_per_second = 0;
};

// RMSE of the positions after the SE(3) alignment (evo_ape --align), poses paired by time.
double aligned_ate(const Run& run, const Trajectory& gt) {
  Trajectory estimate;
  for (std::size_t i = 0; i < run.poses.size(); ++i) estimate.push_back(run.times[i], run.poses[i]);
  eval::EvaluationConfig config;
  config.alignment = eval::Alignment::se3;
  return eval::evaluate(gt, estimate, config).ate.translation.rmse;
}

Metrics evaluate(const Run& run, const Trajectory& gt) {
  Metrics m;
  std::vector<double> err;
  std::vector<SE3> ref;
  for (std::size_t i = 0; i < run.poses.size(); ++i) {
    const auto T = gt.interpolate(std::min(run.times[i], gt.times().back()));
    ref.push_back(T ? *T : gt.poses().back());
    err.push_back((run.poses[i].translation() - ref.back().translation()).head<2>().norm());
  }
  m.mean = err.empty() ? 0 : std::accumulate(err.begin(), err.end(), 0.0) / static_cast<double>(err.size());
  m.p95 = err.empty() ? 0.0 : fednav::percentile(err, 0.95);
  m.final = err.empty() ? 0 : err.back();
  // Relative translation error over 10 m of ground-truth path, from every scan.
  std::vector<double> dist(ref.size(), 0.0);
  for (std::size_t i = 1; i < ref.size(); ++i)
    dist[i] = dist[i - 1] + (ref[i].translation() - ref[i - 1].translation()).norm();
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0, j = 0; i < ref.size(); ++i) {
    while (j < ref.size() && dist[j] - dist[i] < 10.0) ++j;
    if (j >= ref.size()) break;
    const SE3 d_gt = ref[i].inverse() * ref[j];
    const SE3 d_est = run.poses[i].inverse() * run.poses[j];
    sum += (d_gt.inverse() * d_est).translation().norm() / (dist[j] - dist[i]);
    ++n;
  }
  m.rte = n > 0 ? 100.0 * sum / n : 0.0;
  m.ms = fednav::upper_median(run.ms, 0.0);
  m.scans_per_second = run.total_seconds > 0 ? static_cast<double>(run.poses.size()) / run.total_seconds : 0.0;
  m.ate = aligned_ate(run, gt);
  return m;
}

template <class F>
double wall_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Runs `method` on each of the first `scans` scans as it is loaded, timing the whole of it.
template <class F>
void for_each_scan(const io::Dataset& data, std::size_t scans, Run& run, F&& method) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < scans; ++i) method(data.load_lidar_scan(i));
  run.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Run run_fednav(const io::Dataset& data, std::size_t scans, const SE3& T_bl, const SE3& T0) {
  Run run;
  run.method = "fednav scan-to-map";
  lidar::Odometry odometry({}, T_bl, T0);
  for_each_scan(data, scans, run, [&](const LidarScan& scan) {
    lidar::OdometryResult r;
    run.ms.push_back(wall_ms([&] { r = odometry.process(scan); }));
    run.times.push_back(r.time);
    run.poses.push_back(r.T_world_body);
    run.failures += r.valid ? 0 : 1;
    run.degenerate += r.degenerate ? 1 : 0;
  });
  return run;
}

// The baseline: each scan (0.25 m voxels, not de-skewed) registered to the previous one with
// point-to-plane ICP from the constant-velocity guess.
Run run_frame_to_frame(const io::Dataset& data, std::size_t scans, const SE3& T_bl, const SE3& T0) {
  Run run;
  run.method = "frame-to-frame ICP";
  registration::IcpConfig config;
  config.max_correspondence_distance = 1.0;
  config.final_correspondence_distance = 0.3;
  config.fail_on_degenerate = false;
  std::optional<registration::IcpTarget> target;
  SE3 pose = T0, delta;  // delta: T_prev_curr of the LiDAR
  for_each_scan(data, scans, run, [&](const LidarScan& scan) {
    run.ms.push_back(wall_ms([&] {
      cloud::PointCloud cloud;
      for (const LidarPoint& p : scan.points) {
        const Eigen::Vector3d q(p.x, p.y, p.z);
        if (q.allFinite() && q.norm() > 0.5 && q.norm() < 30.0) cloud.points.push_back(q);
      }
      cloud = cloud::voxel_downsample(cloud, 0.25);
      if (target) {
        const registration::RegistrationResult r = registration::icp(cloud.points, *target, delta, config);
        if (r.converged) {
          delta = r.T_target_source;
        } else {
          ++run.failures;
        }
        pose = pose * T_bl * delta * T_bl.inverse();
      }
      target.emplace(cloud, 10);
    }));
    run.times.push_back(scan.time);
    run.poses.push_back(pose);
  });
  return run;
}

#ifdef FEDNAV_HAVE_KISS_ICP
enum class KissGuess { kConstantVelocity, kPreviousPose };

// KISS-ICP's pipeline, one thread; its pose refers to the sweep's end (it de-skews there).
Run run_kiss(const io::Dataset& data, std::size_t scans, const SE3& T_bl, const SE3& T0,
             kiss_icp::pipeline::KISSConfig config, KissGuess guess, const std::string& name) {
  Run run;
  run.method = name;
  config.max_num_threads = 1;
  // Without point times its de-skew would divide by a zero time span.
  const LidarScan first = data.load_lidar_scan(0);
  config.deskew =
      std::any_of(first.points.begin(), first.points.end(), [](const LidarPoint& p) { return p.time_offset != 0; });
  kiss_icp::pipeline::KissICP kiss(config);
  for_each_scan(data, scans, run, [&](const LidarScan& scan) {
    double t_end = 0.0;
    run.ms.push_back(wall_ms([&] {
      std::vector<Eigen::Vector3d> frame;
      std::vector<double> stamps;
      frame.reserve(scan.points.size());
      for (const LidarPoint& p : scan.points) {
        frame.emplace_back(p.x, p.y, p.z);
        stamps.push_back(p.time_offset);
        t_end = std::max(t_end, static_cast<double>(p.time_offset));
      }
      if (guess == KissGuess::kPreviousPose) kiss.delta() = Sophus::SE3d();
      kiss.RegisterFrame(frame, stamps);
    }));
    const Eigen::Matrix4d M = kiss.pose().matrix();
    run.times.push_back(scan.time + t_end);
    run.poses.push_back(T0 * T_bl * SE3(M) * T_bl.inverse());
  });
  return run;
}

void add_kiss_runs(const io::Dataset& data, std::size_t scans, const SE3& T_bl, const SE3& T0, std::vector<Run>& runs) {
  const kiss_icp::pipeline::KISSConfig released;
  runs.push_back(
      run_kiss(data, scans, T_bl, T0, released, KissGuess::kConstantVelocity, "KISS-ICP (peer) as released"));
  runs.push_back(
      run_kiss(data, scans, T_bl, T0, released, KissGuess::kPreviousPose, "KISS-ICP (peer) previous-pose guess"));
  kiss_icp::pipeline::KISSConfig indoor;  // the range and voxel of ours
  indoor.voxel_size = 0.5;
  indoor.max_range = 30.0;
  indoor.min_range = 0.5;
  runs.push_back(run_kiss(data, scans, T_bl, T0, indoor, KissGuess::kConstantVelocity, "KISS-ICP (peer) 30 m, 0.5 m"));
}
#endif

struct Options {
  std::vector<std::string> datasets;
  std::size_t scans = 0;  // 0: all
  int seed = 1;
  std::string cache = bench::default_cache_dir();
};

// The table's rows for one dataset: every method over its first `max_scans` scans (0: all).
void bench_dataset(const std::string& dir, std::size_t max_scans) {
  const io::Dataset data = io::Dataset::open(dir);
  if (!data.sensors().lidar || data.groundtruth().empty()) {
    std::fprintf(stderr, "%s: no lidar0 or no ground truth, skipped\n", dir.c_str());
    return;
  }
  Trajectory gt;
  for (const NavState& s : data.groundtruth()) gt.push_back(s.time, s.T_world_body);
  const SE3 T_bl = data.sensors().lidar->T_body_sensor;
  std::size_t scans = data.lidar_index().size();
  if (max_scans > 0) scans = std::min(scans, max_scans);
  const double t0 = data.lidar_index().front().time;
  const SE3 T0 = gt.interpolate(t0).value_or(gt.poses().front());
  std::vector<Run> runs;
  runs.push_back(run_fednav(data, scans, T_bl, T0));
  runs.push_back(run_frame_to_frame(data, scans, T_bl, T0));
#ifdef FEDNAV_HAVE_KISS_ICP
  add_kiss_runs(data, scans, T_bl, T0, runs);
#endif
  const std::string name = std::filesystem::path(dir).filename().string();
  for (const Run& run : runs) {
    const Metrics m = evaluate(run, gt);
    std::printf("| %s | %s | %zu | %.3f | %.3f | %.3f | %.3f | %.2f | %.1f | %.1f | %d | %d |\n", name.c_str(),
                run.method.c_str(), run.poses.size(), m.ate, m.mean, m.p95, m.final, m.rte, m.ms, m.scans_per_second,
                run.failures, run.degenerate);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Scan-to-map LiDAR odometry against frame-to-frame ICP (and KISS-ICP when built) on datasets"};
  app.add_option("--dataset", o.datasets,
                 "dataset folder (repeatable; default: the office simulated on zigzag and circle)");
  app.add_option("--scans", o.scans, "scans per dataset (0: all)")->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the default simulated datasets")->capture_default_str();
  app.add_option("--cache", o.cache, "folder of the simulated datasets")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.datasets.empty()) {
      for (const char* path : {"zigzag", "circle"})
        o.datasets.push_back(bench::simulated_dataset(o.cache, path, 0.0, o.seed));
    }
    std::printf(
        "| dataset | method | scans | ATE (m) | horiz. err mean (m) | p95 (m) | final (m) | RTE %% / 10 m | ms/scan "
        "median | scans/s | refused | degenerate |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& dir : o.datasets) bench_dataset(dir, o.scans);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_lidar_odometry: %s\n", e.what());
    return 1;
  }
}
