// Full-cloud ICP speed (target: full-cloud ICP of two 24k-point 16-line scans from a close guess
// in under 20 ms), with PCL's IterativeClosestPoint and Open3D's point-to-plane registration_icp run
// in the same process on the same clouds from the same guess.
//
// Clouds: sad_16line_ring/second.pcd (source) → first.pcd (target), all points (no downsampling
// unless a variant says so). Guess: the pipeline's result moved by (3, −3, 2) cm and 0.5° of yaw.
// Reference: our point-to-plane ICP from the guess run to ε 1e-8 without the noise-floor stop
// (≤ 200 iterations); every method's
// deviation from it is printed.
//
// Stopping rules:
//   ours           default_fine_icp_config(): point-to-plane, ≤ 50 it, 1 m → 0.3 m (self-consistent
//                  3·rmse), ε 1e-4 m / 1e-4 rad or a step within the noise (δᵀHδ < σ²), every 4th
//                  source point until that converges then all points, one thread, local (k-NN graph)
//                  correspondence search after small steps, convergence confirmed with exact (k-d
//                  tree) neighbours
//   ours-exact     the same with a k-d tree search at every iteration
//   ours-src-voxelV the source voxel-filtered to V m first, start distance 0.5 m (a close guess)
//   pcl-icp        pcl::IterativeClosestPoint (point-to-point), ≤ 50 it, 1 m, transformation ε 1e-8
//                  (PCL: squared, i.e. 1e-4 m), its k-d tree of the target built inside align()
//   o3d-icp-plane  open3d RegistrationICP point-to-plane, ≤ 50 it, 1 m, relative fitness / rmse
//                  1e-6; target normals (10 nearest) estimated beforehand and timed apart; its k-d
//                  tree of the target is built inside the call; OpenMP threads (CPU time counts all)
//
// Each figure is the median of --runs runs (default 11) after one untimed warm-up run. Stage
// counters of ours: target k-d tree, target normals, source voxel filter, correspondence search,
// normal equations + solve.
//
//   build/bench/bench_icp_speed [--runs N] [--data DIR] [--only NAME,NAME...]  (--only: those rows;
// the first named is the "x ours" base)
#include "bench_common.hpp"

#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/registration/pipeline.hpp>

#include <CLI/CLI.hpp>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#ifdef FEDNAV_HAVE_OPEN3D
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using fednav::SE3;
using fednav::cloud::PointCloud;
namespace reg = fednav::registration;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(const std::vector<double>& v) { return fednav::bench::median_or_nan(v); }

struct Run {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  int iterations = 0;
  bool converged = false;
  // Named stage times of this run (s).
  std::vector<std::pair<std::string, double>> stages;
};

struct Variant {
  std::string name, note;
  std::function<Run()> run;
};

struct Summary {
  double wall = 0.0, cpu = 0.0;
  Run last;
  std::vector<std::pair<std::string, double>> stage_medians;
};

Summary measure(const Variant& v, int runs) {
  std::vector<double> wall, cpu;
  std::vector<std::vector<double>> stages;
  Summary s;
  (void)v.run();  // warm-up, untimed: first-touch page faults and caches
  for (int k = 0; k < runs; ++k) {
    const double c0 = cpu_now();
    const auto t0 = Clock::now();
    s.last = v.run();
    wall.push_back(since(t0));
    cpu.push_back(cpu_now() - c0);
    stages.resize(s.last.stages.size());
    for (std::size_t i = 0; i < s.last.stages.size(); ++i) stages[i].push_back(s.last.stages[i].second);
  }
  s.wall = median(wall);
  s.cpu = median(cpu);
  for (std::size_t i = 0; i < s.last.stages.size(); ++i)
    s.stage_medians.emplace_back(s.last.stages[i].first, median(stages[i]));
  return s;
}

reg::IcpConfig ours_config() {
  reg::IcpConfig c = reg::default_fine_icp_config();
  c.num_threads = 1;
  return c;
}

Run from_result(const reg::RegistrationResult& r, double kdtree, double normals, double downsample) {
  Run run;
  run.T = r.T_target_source.matrix();
  run.iterations = r.iterations;
  run.converged = r.converged;
  if (kdtree > 0.0) run.stages.emplace_back("kdtree", kdtree);
  if (normals > 0.0) run.stages.emplace_back("normals", normals);
  if (downsample > 0.0) run.stages.emplace_back("downsample", downsample);
  run.stages.emplace_back("search", r.timings.correspondences);
  run.stages.emplace_back("solve", r.timings.solve);
  return run;
}

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
PclCloud::Ptr to_pcl(const PointCloud& c) {
  PclCloud::Ptr out(new PclCloud);
  for (const auto& p : c.points) {
    out->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  return out;
}

// The start of every method: the pipeline's result moved by (3, −3, 2) cm and 0.5° of yaw.
SE3 close_guess(const PointCloud& source, const PointCloud& target) {
  const reg::RegistrationResult global = reg::register_clouds(source, target);
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0.03, -0.03, 0.02, 0.0, 0.0, 0.5 * M_PI / 180.0;
  return SE3::exp(xi) * global.T_target_source;
}

// The reference: ours from the guess to ε 1e-8, epsilons only (no noise-floor stop), on the full
// cloud from the first iteration, ≤ 200 iterations.
reg::RegistrationResult reference_run(const PointCloud& source, const reg::IcpTarget& prepared, const SE3& guess) {
  reg::IcpConfig tight = ours_config();
  tight.translation_epsilon = tight.rotation_epsilon = 1e-8;
  tight.noise_floor_step = 0.0;
  tight.coarse_stride = 1;
  tight.max_iterations = 200;
  return reg::icp(source.points, prepared, guess, tight);
}

// Our variants (the clouds and the prepared target must outlive them).
std::vector<Variant> our_variants(const PointCloud& source, const PointCloud& target, const reg::IcpTarget& prepared,
                                  const SE3& guess) {
  std::vector<Variant> variants;
  variants.push_back({"ours", "ICP alone, target prepared once (IcpTarget reuse)", [&] {
                        const reg::RegistrationResult r = reg::icp(source.points, prepared, guess, ours_config());
                        return from_result(r, 0.0, 0.0, 0.0);
                      }});
  variants.push_back({"ours+target", "target k-d tree + normals + ICP", [&] {
                        const reg::IcpTarget t(target, 10);
                        const reg::RegistrationResult r = reg::icp(source.points, t, guess, ours_config());
                        return from_result(r, t.tree_seconds(), t.normals_seconds(), 0.0);
                      }});
  variants.push_back({"ours-exact", "ICP alone, tree search every iteration (local_search off)", [&] {
                        reg::IcpConfig c = ours_config();
                        c.local_search = false;
                        const reg::RegistrationResult r = reg::icp(source.points, prepared, guess, c);
                        return from_result(r, 0.0, 0.0, 0.0);
                      }});
  for (const double voxel : {0.2, 0.3}) {
    variants.push_back(
        {fmt::format("ours-src-voxel{}", voxel),
         fmt::format("source voxel filter {} m + ICP from 0.5 m (close-guess start), target prepared once", voxel),
         [&, voxel] {
           const auto t0 = Clock::now();
           const PointCloud ds = fednav::cloud::voxel_downsample(source, voxel);
           const double down = since(t0);
           reg::IcpConfig c = ours_config();
           c.max_correspondence_distance = 0.5;
           const reg::RegistrationResult r = reg::icp(ds.points, prepared, guess, c);
           return from_result(r, 0.0, 0.0, down);
         }});
  }
  return variants;
}

// The peers' copies of the clouds (kept for their variants).
struct PeerClouds {
  PclCloud::Ptr pcl_source, pcl_target;
#ifdef FEDNAV_HAVE_OPEN3D
  open3d::geometry::PointCloud o3d_source, o3d_target;
#endif
};

// The peers' variants: PCL's ICP and, when built, Open3D's point-to-plane ICP (its target normals
// estimated here, timed apart).
void add_peer_variants(const PointCloud& source, const PointCloud& target, const SE3& guess, PeerClouds& peers,
                       std::vector<Variant>& variants) {
  peers.pcl_source = to_pcl(source);
  peers.pcl_target = to_pcl(target);
  variants.push_back({"pcl-icp", "pcl::IterativeClosestPoint, k-d tree of the target included", [&peers, guess] {
                        pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
                        icp.setInputSource(peers.pcl_source);
                        icp.setInputTarget(peers.pcl_target);
                        icp.setMaxCorrespondenceDistance(1.0);
                        icp.setMaximumIterations(50);
                        icp.setTransformationEpsilon(1e-8);
                        PclCloud aligned;
                        icp.align(aligned, guess.matrix().cast<float>());
                        Run run;
                        run.T = icp.getFinalTransformation().cast<double>();
                        run.converged = icp.hasConverged();
                        run.iterations = -1;
                        return run;
                      }});
#ifdef FEDNAV_HAVE_OPEN3D
  namespace o3g = open3d::geometry;
  namespace o3r = open3d::pipelines::registration;
  peers.o3d_source.points_ = source.points;
  peers.o3d_target.points_ = target.points;
  const auto t0 = Clock::now();
  peers.o3d_target.EstimateNormals(o3g::KDTreeSearchParamKNN(10));
  std::cout << fmt::format("open3d target normals (10 nearest): {:.1f} ms (once, not in its ICP time)\n",
                           since(t0) * 1e3);
  variants.push_back(
      {"o3d-icp-plane", "open3d RegistrationICP point-to-plane, normals given, k-d tree included", [&peers, guess] {
         const auto r = o3r::RegistrationICP(peers.o3d_source, peers.o3d_target, 1.0, guess.matrix(),
                                             o3r::TransformationEstimationPointToPlane(),
                                             o3r::ICPConvergenceCriteria(1e-6, 1e-6, 50));
         Run run;
         run.T = r.transformation_;
         run.converged = r.fitness_ > 0.0;
         run.iterations = -1;
         return run;
       }});
#else
  std::cout << "open3d: not built (libopen3d-dev not found), its row is skipped\n";
#endif
}

// The table: times, the ratio to the first row, iterations and the deviation from the reference.
void print_table(const std::vector<Variant>& variants, const std::vector<Summary>& summaries,
                 const reg::RegistrationResult& reference) {
  const double ours_cpu = summaries.front().cpu;
  std::cout << fmt::format("{:<18} {:>9} {:>9} {:>6} {:>6} {:>10} {:>10}  {}\n", "method", "wall ms", "cpu ms",
                           "x ours", "iter", "d rot deg", "d trans m", "stages (median ms) / what");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const Summary& s = summaries[i];
    const SE3 est(s.last.T);
    const double drot = (reference.T_target_source.rotation().inverse() * est.rotation()).angle() * 180.0 / M_PI;
    const double dtrans = (reference.T_target_source.translation() - est.translation()).norm();
    std::string stages;
    for (const auto& [name, t] : s.stage_medians) stages += fmt::format("{} {:.1f}, ", name, t * 1e3);
    std::cout << fmt::format("{:<18} {:>9.1f} {:>9.1f} {:>6.1f} {:>6} {:>10.4f} {:>10.4f}  {}{}{}\n", variants[i].name,
                             s.wall * 1e3, s.cpu * 1e3, s.cpu / ours_cpu,
                             s.last.iterations < 0 ? std::string("-") : std::to_string(s.last.iterations), drot, dtrans,
                             stages, variants[i].note, s.last.converged ? "" : " [not converged]");
  }
}

}  // namespace

int main(int argc, char** argv) try {
  int runs = 11;
  std::string data = fednav::bench::shared_data_dir();
  std::string only;
  CLI::App app{"Full-cloud ICP speed against PCL's and Open3D's ICP on two 24k-point 16-line scans"};
  app.add_option("--runs", runs, "timed runs per method (medians)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--data", data, "the shared recordings (lidar/sad_16line_ring/...)")->capture_default_str();
  app.add_option("--only", only, "comma-separated rows (the first named is the \"x ours\" base)");
  CLI11_PARSE(app, argc, argv);
  const std::string dir = data + "/lidar/sad_16line_ring/";
  if (!fednav::bench::present_or_skip(dir + "first.pcd", "bench_icp_speed") ||
      !fednav::bench::present_or_skip(dir + "second.pcd", "bench_icp_speed")) {
    return 0;
  }
  const PointCloud target = fednav::io::read_cloud(dir + "first.pcd");
  const PointCloud source = fednav::io::read_cloud(dir + "second.pcd");
  const SE3 guess = close_guess(source, target);
  const reg::IcpTarget prepared(target, 10);
  const reg::RegistrationResult reference = reference_run(source, prepared, guess);
  std::cout << fmt::format(
      "icp_speed: {} source -> {} target points (sad_16line_ring second -> first), guess 5 cm / 0.5° off the "
      "pipeline's result; reference: ours to eps 1e-8 ({} iterations, {}, fitness {:.3f}, rmse {:.4f} m); {} runs "
      "each, medians\n",
      source.size(), target.size(), reference.iterations, reference.converged ? "converged" : reference.failure_reason,
      reference.fitness, reference.rmse, runs);
  std::vector<Variant> variants = our_variants(source, target, prepared, guess);
  PeerClouds peers;
  add_peer_variants(source, target, guess, peers, variants);
  if (!only.empty()) {
    const std::string names = "," + only + ",";
    std::erase_if(variants, [&](const Variant& v) { return names.find("," + v.name + ",") == std::string::npos; });
    if (variants.empty()) throw std::runtime_error("--only names no row");
  }
  std::vector<Summary> summaries;
  for (const Variant& v : variants) summaries.push_back(measure(v, runs));
  print_table(variants, summaries, reference);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_icp_speed: " << e.what() << "\n";
  return 1;
}
