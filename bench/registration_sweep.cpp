// The paper's registration experiment (docs/paper.md §3, Figs. 7-9), with the tools a user would pick
// instead run in the same process. For each real scan: the target is the scan moved 1 m in x and
// 1 m in y and turned in yaw from 0° to 180° in 5° steps, with 1 cm Gaussian noise added to the
// copy; every method registers the scan to it. Then real keyframe pairs with an approximate
// reference (MulRan Riverside02, SLAM poses). Writes registration_sweep.csv and prints a summary.
//
// Every method gets the same clouds, voxel-downsampled once to 0.1 m outside the timing, and runs
// from the identity. Stopping rules (identical caps where the methods have the same knob):
//   ours          Voxel-SIFT + matching + RANSAC (≤ 20000 samples, adaptive, p = 0.999; 4–5 inliers
//                 only if the fine ICP verifies them) + keypoint ICP (≤ 20 it) + point-to-plane ICP
//                 (≤ 50 it, 1 m → 0.3 m, ε 1e-4 m / 1e-4 rad or a step within the noise δᵀHδ < σ²,
//                 every 4th point until converged, then all)
//   ours-icp      point-to-point ICP, ≤ 50 it, 1 m → 0.3 m, the same stopping rules
//   ours-icp-plane point-to-plane ICP, same caps
//   pcl-icp       pcl::IterativeClosestPoint, ≤ 50 it, 1 m, transformation ε 1e-8 (PCL: squared)
//   pcl-gicp      pcl::GeneralizedIterativeClosestPoint, ≤ 50 it, 1 m, transformation ε 1e-8
//   pcl-ndt       pcl::NormalDistributionsTransform, ≤ 50 it, resolution 1 m, step 0.1, ε 1e-4
//   pcl-fpfh      ISS keypoints of a 0.3 m copy + FPFH (normals r 0.6 m, features r 1.0 m) + Sample-
//                 ConsensusPrerejective (≤ 50000 it, 3 random of 5 nearest, similarity 0.9, inliers 0.45 m)
//                 + pcl::IterativeClosestPoint on the 0.1 m clouds (≤ 50 it, 0.3 m)
//   o3d-fpfh      Open3D: the same FPFH copy, RANSAC on feature matching (≤ 100000 it, p 0.999,
//                 edge-length 0.9 and distance 0.45 m checkers) + point-to-plane ICP (≤ 50 it, 0.3 m)
//   o3d-icp-plane Open3D point-to-plane ICP from identity, ≤ 50 it, 1 m
// Success: rotation error < 0.5° and translation error < 5 cm.
//
//   build/bench/bench_registration_sweep [--quick] [--out DIR] [--data DIR] [--sim-scan FILE]
//                                        [--methods a,b,...] [--step DEG] [--only sweep|pairs|icp-timing]
//                                        [--scans sad_16line_first,pcl_room_scan1,kitti_hdl64_0000,sim_office]
//
// icp-timing: full-cloud point-to-plane ICP of the two 16-line scans sad_16line_ring/first.pcd and
// second.pcd (24k points each, no downsampling) from a close guess (the pipeline's result moved by
// 5 cm and 0.5°), ICP alone timed (the target's k-d tree and normals apart), median of 7 runs.
#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/registration/fit.hpp>
#include <fednav/registration/pipeline.hpp>

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/keypoints/iss_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

#ifdef FEDNAV_HAVE_OPEN3D
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using fednav::SE3;
using fednav::SO3;
using fednav::cloud::PointCloud;
namespace reg = fednav::registration;
using Clock = std::chrono::steady_clock;

constexpr double kVoxel = 0.1;
constexpr double kFeatureVoxel = 0.3;
constexpr double kSuccessRotDeg = 0.5;
constexpr double kSuccessTrans = 0.05;

struct Estimate {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double seconds = 0.0;
  bool reported_converged = false;
};

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the process, all threads (s): on a shared machine the wall clock also counts the
// time other processes held the cores.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// ---------------------------------------------------------------- ours
Estimate run_ours(const PointCloud& s, const PointCloud& t, reg::Method method) {
  reg::PipelineConfig config;
  config.method = method;
  config.voxel_size = 0.0;  // clouds come downsampled
  const auto t0 = Clock::now();
  const reg::RegistrationResult r = reg::register_clouds(s, t, config);
  Estimate e;
  e.seconds = since(t0);
  e.T = r.T_target_source.matrix();
  e.reported_converged = r.converged;
  return e;
}

// ---------------------------------------------------------------- PCL
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr to_pcl(const PointCloud& c) {
  PclCloud::Ptr out(new PclCloud);
  out->reserve(c.size());
  for (const auto& p : c.points) {
    out->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  return out;
}

Eigen::Matrix4d to_double(const Eigen::Matrix4f& T) { return T.cast<double>(); }

Estimate run_pcl_icp(const PclCloud::Ptr& s, const PclCloud::Ptr& t) {
  const auto t0 = Clock::now();
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(s);
  icp.setInputTarget(t);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-8);
  PclCloud aligned;
  icp.align(aligned);
  return {to_double(icp.getFinalTransformation()), since(t0), icp.hasConverged()};
}

Estimate run_pcl_gicp(const PclCloud::Ptr& s, const PclCloud::Ptr& t) {
  const auto t0 = Clock::now();
  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
  gicp.setInputSource(s);
  gicp.setInputTarget(t);
  gicp.setMaxCorrespondenceDistance(1.0);
  gicp.setMaximumIterations(50);
  gicp.setTransformationEpsilon(1e-8);
  PclCloud aligned;
  gicp.align(aligned);
  return {to_double(gicp.getFinalTransformation()), since(t0), gicp.hasConverged()};
}

Estimate run_pcl_ndt(const PclCloud::Ptr& s, const PclCloud::Ptr& t) {
  const auto t0 = Clock::now();
  pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
  ndt.setResolution(1.0);
  ndt.setStepSize(0.1);
  ndt.setTransformationEpsilon(1e-4);
  ndt.setMaximumIterations(50);
  ndt.setInputSource(s);
  ndt.setInputTarget(t);
  PclCloud aligned;
  ndt.align(aligned);
  return {to_double(ndt.getFinalTransformation()), since(t0), ndt.hasConverged()};
}

struct PclFeatures {
  PclCloud::Ptr points;  // ISS keypoints
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr fpfh;
};

// ISS keypoints of the 0.3 m copy (salient radius 6 x, non-maximum radius 4 x its resolution),
// FPFH at the keypoints over the whole copy.
PclFeatures pcl_fpfh(const PclCloud::Ptr& cloud) {
  PclCloud::Ptr coarse(new PclCloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(static_cast<float>(kFeatureVoxel), static_cast<float>(kFeatureVoxel),
                   static_cast<float>(kFeatureVoxel));
  grid.setInputCloud(cloud);
  grid.filter(*coarse);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  PclFeatures f;
  f.points.reset(new PclCloud);
  pcl::ISSKeypoint3D<pcl::PointXYZ, pcl::PointXYZ> iss;
  iss.setSearchMethod(tree);
  iss.setSalientRadius(6.0 * kFeatureVoxel);
  iss.setNonMaxRadius(4.0 * kFeatureVoxel);
  iss.setThreshold21(0.975);
  iss.setThreshold32(0.975);
  iss.setMinNeighbors(5);
  iss.setInputCloud(coarse);
  iss.compute(*f.points);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(coarse);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(2.0 * kFeatureVoxel);
  ne.compute(*normals);
  f.fpfh.reset(new pcl::PointCloud<pcl::FPFHSignature33>);
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fe;
  fe.setInputCloud(f.points);
  fe.setSearchSurface(coarse);
  fe.setInputNormals(normals);
  fe.setSearchMethod(tree);
  fe.setRadiusSearch(10.0 / 3.0 * kFeatureVoxel);
  fe.compute(*f.fpfh);
  return f;
}

Estimate run_pcl_fpfh(const PclCloud::Ptr& s, const PclCloud::Ptr& t) {
  const auto t0 = Clock::now();
  const PclFeatures fs = pcl_fpfh(s), ft = pcl_fpfh(t);
  pcl::SampleConsensusPrerejective<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> sac;
  sac.setInputSource(fs.points);
  sac.setSourceFeatures(fs.fpfh);
  sac.setInputTarget(ft.points);
  sac.setTargetFeatures(ft.fpfh);
  sac.setMaximumIterations(50000);
  sac.setNumberOfSamples(3);
  sac.setCorrespondenceRandomness(5);
  sac.setSimilarityThreshold(0.9f);
  sac.setMaxCorrespondenceDistance(1.5 * kFeatureVoxel);
  sac.setInlierFraction(0.25f);
  PclCloud aligned;
  sac.align(aligned);
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(s);
  icp.setInputTarget(t);
  icp.setMaxCorrespondenceDistance(0.3);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-8);
  icp.align(aligned, sac.getFinalTransformation());
  return {to_double(icp.getFinalTransformation()), since(t0), sac.hasConverged() && icp.hasConverged()};
}

// ---------------------------------------------------------------- Open3D
#ifdef FEDNAV_HAVE_OPEN3D
namespace o3g = open3d::geometry;
namespace o3r = open3d::pipelines::registration;

std::shared_ptr<o3g::PointCloud> to_o3d(const PointCloud& c) {
  auto out = std::make_shared<o3g::PointCloud>();
  out->points_ = c.points;
  return out;
}

Estimate run_o3d_fpfh(const std::shared_ptr<o3g::PointCloud>& s, const std::shared_ptr<o3g::PointCloud>& t) {
  const auto t0 = Clock::now();
  auto prepare = [](const o3g::PointCloud& c) {
    auto down = c.VoxelDownSample(kFeatureVoxel);
    down->EstimateNormals(o3g::KDTreeSearchParamHybrid(2.0 * kFeatureVoxel, 30));
    auto fpfh = o3r::ComputeFPFHFeature(*down, o3g::KDTreeSearchParamHybrid(10.0 / 3.0 * kFeatureVoxel, 100));
    return std::make_pair(down, fpfh);
  };
  const auto [sd, sf] = prepare(*s);
  const auto [td, tf] = prepare(*t);
  const o3r::CorrespondenceCheckerBasedOnEdgeLength edge(0.9);
  const o3r::CorrespondenceCheckerBasedOnDistance distance(1.5 * kFeatureVoxel);
  const auto global = o3r::RegistrationRANSACBasedOnFeatureMatching(
      *sd, *td, *sf, *tf, true, 1.5 * kFeatureVoxel, o3r::TransformationEstimationPointToPoint(false), 3,
      {std::cref<o3r::CorrespondenceChecker>(edge), std::cref<o3r::CorrespondenceChecker>(distance)},
      o3r::RANSACConvergenceCriteria(100000, 0.999));
  if (!t->HasNormals()) t->EstimateNormals(o3g::KDTreeSearchParamHybrid(0.3, 30));
  const auto fine =
      o3r::RegistrationICP(*s, *t, 0.3, global.transformation_, o3r::TransformationEstimationPointToPlane(),
                           o3r::ICPConvergenceCriteria(1e-6, 1e-6, 50));
  return {fine.transformation_, since(t0), fine.fitness_ > 0.0};
}

Estimate run_o3d_icp_plane(const std::shared_ptr<o3g::PointCloud>& s, const std::shared_ptr<o3g::PointCloud>& t) {
  const auto t0 = Clock::now();
  if (!t->HasNormals()) t->EstimateNormals(o3g::KDTreeSearchParamHybrid(0.3, 30));
  const auto r =
      o3r::RegistrationICP(*s, *t, 1.0, Eigen::Matrix4d::Identity(), o3r::TransformationEstimationPointToPlane(),
                           o3r::ICPConvergenceCriteria(1e-6, 1e-6, 50));
  return {r.transformation_, since(t0), r.fitness_ > 0.0};
}
#endif

// ---------------------------------------------------------------- harness
struct Method {
  std::string name;
  // Runs on (source, target) downsampled clouds; fresh peer copies per call (normals are cached in
  // Open3D clouds, so each call gets its own target).
  std::function<Estimate(const PointCloud&, const PointCloud&)> run;
};

std::vector<Method> all_methods() {
  std::vector<Method> m;
  m.push_back(
      {"ours", [](const PointCloud& s, const PointCloud& t) { return run_ours(s, t, reg::Method::voxel_sift); }});
  m.push_back({"ours-icp", [](const PointCloud& s, const PointCloud& t) { return run_ours(s, t, reg::Method::icp); }});
  m.push_back({"ours-icp-plane",
               [](const PointCloud& s, const PointCloud& t) { return run_ours(s, t, reg::Method::icp_plane); }});
  m.push_back({"pcl-icp", [](const PointCloud& s, const PointCloud& t) { return run_pcl_icp(to_pcl(s), to_pcl(t)); }});
  m.push_back(
      {"pcl-gicp", [](const PointCloud& s, const PointCloud& t) { return run_pcl_gicp(to_pcl(s), to_pcl(t)); }});
  m.push_back({"pcl-ndt", [](const PointCloud& s, const PointCloud& t) { return run_pcl_ndt(to_pcl(s), to_pcl(t)); }});
  m.push_back(
      {"pcl-fpfh", [](const PointCloud& s, const PointCloud& t) { return run_pcl_fpfh(to_pcl(s), to_pcl(t)); }});
#ifdef FEDNAV_HAVE_OPEN3D
  m.push_back(
      {"o3d-fpfh", [](const PointCloud& s, const PointCloud& t) { return run_o3d_fpfh(to_o3d(s), to_o3d(t)); }});
  m.push_back({"o3d-icp-plane",
               [](const PointCloud& s, const PointCloud& t) { return run_o3d_icp_plane(to_o3d(s), to_o3d(t)); }});
#endif
  return m;
}

struct Row {
  std::string dataset, kind;
  double angle_deg = 0.0;  // sweep: yaw; pair: index of the target keyframe
  std::string method;
  double trans_err = 0.0, rot_err_deg = 0.0, seconds = 0.0, cpu_seconds = 0.0;
  bool success = false, reported_converged = false;
  std::size_t source_points = 0, target_points = 0;
  /// The same fit measure for every method: RMS distance of the source points at the estimate to
  /// their nearest target point, over the pairs within kRmseDistance, and their fraction (fitness).
  double rmse = NAN, fitness = NAN;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();  ///< the estimate
};

constexpr double kRmseDistance = 0.3;

// RMSE and fitness of the estimate T on the clouds the methods were given (all points), pairs
// within kRmseDistance: one yardstick for every method, whatever its own correspondence rules.
void common_fit(const Eigen::Matrix4d& T, const PointCloud& s, const fednav::cloud::KdTree& target, Row& row) {
  if (!T.allFinite()) return;
  const reg::CloudFit fit = reg::cloud_fit(SE3(T), s.points, target, kRmseDistance);
  row.rmse = fit.fitness > 0.0 ? fit.rmse : NAN;
  row.fitness = fit.fitness;
}

void errors(const Eigen::Matrix4d& T_est, const SE3& T_true, double& trans_err, double& rot_err_deg) {
  const SE3 est(T_est);
  trans_err = (est.translation() - T_true.translation()).norm();
  rot_err_deg = (T_true.rotation().inverse() * est.rotation()).angle() * 180.0 / M_PI;
  if (!std::isfinite(trans_err) || !std::isfinite(rot_err_deg)) {
    trans_err = INFINITY;
    rot_err_deg = INFINITY;
  }
}

Row evaluate(const Method& m, const PointCloud& s, const PointCloud& t, const SE3& T_true) {
  Row row;
  row.method = m.name;
  Estimate e;
  const double cpu0 = process_cpu_seconds();
  try {
    e = m.run(s, t);
  } catch (const std::exception& ex) {
    std::cerr << "  " << m.name << " threw: " << ex.what() << "\n";
    e.T.setConstant(NAN);
  }
  row.cpu_seconds = process_cpu_seconds() - cpu0;
  row.seconds = e.seconds;
  row.reported_converged = e.reported_converged;
  errors(e.T, T_true, row.trans_err, row.rot_err_deg);
  row.T = e.T;
  row.success = row.rot_err_deg < kSuccessRotDeg && row.trans_err < kSuccessTrans;
  row.source_points = s.size();
  row.target_points = t.size();
  return row;
}

double median(const std::vector<double>& v) { return fednav::bench::median_or_nan(v); }

std::vector<SE3> read_kitti_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw fednav::FileError(path, "cannot open");
  std::vector<SE3> poses;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 12; ++i) {
      if (!(ls >> T(i / 4, i % 4))) throw fednav::FileError(path, "a line without 12 numbers");
    }
    poses.push_back(SE3(T));
  }
  return poses;
}

struct Options {
  bool quick = false;
  std::string out = ".";
  std::string data = fednav::bench::shared_data_dir();
  std::string sim_scan;
  std::set<std::string> methods, scans;
  double step = 5.0;
  bool sweep = true, pairs = true, icp_timing = true;
};

// The command line into Options; 0 to go on, −1 after --help, else the exit code of a bad option.
int parse(int argc, char** argv, Options& o) {
  CLI::App app{"The paper's registration experiment (Figs. 7-9) against PCL's and Open3D's methods"};
  std::string only, methods, scans;
  app.add_flag("--quick", o.quick, "one scan, 30° steps (unless --step), 3 MulRan pairs");
  app.add_option("--out", o.out, "folder of registration_sweep.csv")->capture_default_str();
  app.add_option("--data", o.data, "the shared recordings (lidar/...)")->capture_default_str();
  app.add_option("--sim-scan", o.sim_scan, "a simulated office scan for the sweep (else skipped)");
  CLI::Option* step = app.add_option("--step", o.step, "yaw step of the sweep, degrees")->capture_default_str();
  app.add_option("--only", only, "one part only")->check(CLI::IsMember({"sweep", "pairs", "icp-timing"}));
  app.add_option("--scans", scans, "comma-separated: sad_16line_first, pcl_room_scan1, kitti_hdl64_0000, sim_office");
  app.add_option("--methods", methods, "comma-separated method names (default: all)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? -1 : code;
  }
  if (!only.empty()) {
    o.sweep = only == "sweep";
    o.pairs = only == "pairs";
    o.icp_timing = only == "icp-timing";
  }
  for (const std::string& m : fednav::bench::split_list(methods)) o.methods.insert(m);
  for (const std::string& m : fednav::bench::split_list(scans)) o.scans.insert(m);
  if (o.quick && step->count() == 0) o.step = 30.0;
  return 0;
}

struct Scan {
  std::string name, path;
};

// The sweep's scans: the shared ones and the simulated one when given, as --quick and --scans keep.
std::vector<Scan> sweep_scans(const Options& o) {
  const std::string lidar = o.data + "/lidar/";
  std::vector<Scan> scans = {{"sad_16line_first", lidar + "sad_16line_ring/first.pcd"},
                             {"pcl_room_scan1", lidar + "pcl_room_scan_pair/room_scan1.pcd"},
                             {"kitti_hdl64_0000", lidar + "kitti_raw_udacity_data_1/0000000000.pcd"}};
  if (!o.sim_scan.empty()) {
    scans.push_back({"sim_office", o.sim_scan});
  } else {
    std::cerr << "note: no --sim-scan given: the simulated office scan is skipped\n";
  }
  if (o.quick) scans.resize(1);
  if (!o.scans.empty()) {
    std::erase_if(scans, [&](const Scan& s) { return o.scans.count(s.name) == 0; });
  }
  return scans;
}

// The rows, each also written to the CSV as it comes.
class Recorder {
 public:
  explicit Recorder(const std::string& path) : csv_(path) {
    csv_ << "dataset,kind,angle_deg,method,trans_err_m,rot_err_deg,success,reported_converged,seconds,cpu_seconds,"
            "source_points,target_points,rmse_m,fitness\n";
  }
  void add(Row r) {
    csv_ << fmt::format("{},{},{},{},{:.6g},{:.6g},{},{},{:.6g},{:.6g},{},{},{:.6g},{:.4g}\n", r.dataset, r.kind,
                        r.angle_deg, r.method, r.trans_err, r.rot_err_deg, r.success ? 1 : 0,
                        r.reported_converged ? 1 : 0, r.seconds, r.cpu_seconds, r.source_points, r.target_points,
                        r.rmse, r.fitness);
    csv_.flush();
    rows_.push_back(std::move(r));
  }
  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }

 private:
  std::ofstream csv_;
  std::vector<Row> rows_;
};

// The yaw sweep of one scan: the scan against its copy moved 1 m, 1 m and turned, with 1 cm noise.
void sweep_scan(const Scan& scan, const std::vector<Method>& methods, double step, Recorder& rec) {
  if (!std::filesystem::exists(scan.path)) {
    std::cerr << "skip " << scan.name << ": missing " << scan.path << "\n";
    return;
  }
  const PointCloud raw = fednav::io::read_cloud(scan.path);
  const PointCloud source = fednav::cloud::voxel_downsample(raw, kVoxel);
  std::cerr << fmt::format("== {}: {} points, {} after the {} m voxel filter\n", scan.name, raw.size(), source.size(),
                           kVoxel);
  for (double yaw = 0.0; yaw <= 180.0 + 1e-9; yaw += step) {
    const SE3 T_true(SO3::rot_z(yaw * M_PI / 180.0), {1.0, 1.0, 0.0});
    // The moved copy with 1 cm sensor noise, downsampled like the source.
    PointCloud moved = fednav::cloud::transformed(raw, T_true);
    std::mt19937 rng(static_cast<unsigned>(yaw * 10.0) + 1);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (auto& p : moved.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PointCloud target = fednav::cloud::voxel_downsample(moved, kVoxel);
    std::string line = fmt::format("  yaw {:5.1f}:", yaw);
    for (const Method& m : methods) {
      Row r = evaluate(m, source, target, T_true);
      r.dataset = scan.name;
      r.kind = "sweep";
      r.angle_deg = yaw;
      line += fmt::format(" {} {}{:.0f}/{:.0f}ms", m.name, r.success ? "ok " : "FAIL ", r.seconds * 1e3,
                          r.cpu_seconds * 1e3);
      rec.add(std::move(r));
    }
    std::cerr << line << "\n";
  }
}

// Real keyframe pairs with an approximate (SLAM) reference: MulRan Riverside02 keyframes 9k+1 → 9k.
void mulran_pairs(const std::string& lidar, int pairs, const std::vector<Method>& methods, Recorder& rec) {
  const std::string mulran = lidar + "mulran_riverside02_keyframes/";
  if (!std::filesystem::exists(mulran + "optimized_poses.txt")) {
    std::cerr << "skip mulran pairs: missing " << mulran << "optimized_poses.txt\n";
    return;
  }
  const std::vector<SE3> poses = read_kitti_poses(mulran + "optimized_poses.txt");
  for (int k = 0; k < pairs; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) * 9, j = i + 1;  // target i, source j
    if (j >= poses.size()) break;
    const SE3 T_true = poses[i].inverse() * poses[j];
    const PointCloud target =
        fednav::cloud::voxel_downsample(fednav::io::read_cloud(mulran + fmt::format("scans/{:06d}.pcd", i)), kVoxel);
    const PointCloud source =
        fednav::cloud::voxel_downsample(fednav::io::read_cloud(mulran + fmt::format("scans/{:06d}.pcd", j)), kVoxel);
    std::string line = fmt::format("  mulran {:02d}->{:02d} ({:.1f} m, {:.1f}°):", j, i, T_true.translation().norm(),
                                   T_true.rotation().angle() * 180.0 / M_PI);
    const fednav::cloud::KdTree tree(target.points);
    for (const Method& m : methods) {
      Row r = evaluate(m, source, target, T_true);
      common_fit(r.T, source, tree, r);
      r.dataset = "mulran_riverside02";
      r.kind = "pair";
      r.angle_deg = static_cast<double>(j);
      line += fmt::format(" {} {:.2f}°/{:.2f}m/{:.4f}", m.name, r.rot_err_deg, r.trans_err, r.rmse);
      rec.add(std::move(r));
    }
    std::cerr << line << "\n";
  }
}

// The reference of a real pair without one: point-to-plane ICP on every point of the 0.1 m clouds
// (no thinning, no coarse phase, no noise-floor stop, ε 1e-9) at the fixed final distance, from the
// start of an independent method (Open3D's FPFH pipeline when built with it, else PCL's).
SE3 polished_reference(const PointCloud& source, const PointCloud& target, const SE3& start) {
  reg::IcpConfig c = reg::default_fine_icp_config();
  c.max_correspondence_distance = c.final_correspondence_distance;
  c.noise_floor_step = 0.0;
  c.coarse_stride = 1;
  c.local_search = false;
  c.translation_epsilon = 1e-9;
  c.rotation_epsilon = 1e-9;
  c.max_iterations = 200;
  c.fail_on_degenerate = false;
  const reg::IcpTarget prepared(target, 10);
  return reg::icp(source.points, prepared, start, c).T_target_source;
}

// Real pairs of the shared data without a reference transform: sad second → first (16-line),
// KITTI frames 1 → 0 and 11 → 10 (64-line, 10 Hz), the room scans 2 → 1 (dense indoor scanner).
// Every method from the identity; errors against polished_reference.
void unreferenced_pairs(const std::string& lidar, const std::vector<Method>& methods, Recorder& rec) {
  struct Pair {
    std::string name, source, target;
  };
  const std::vector<Pair> pairs = {
      {"sad_16line_second_first", "sad_16line_ring/second.pcd", "sad_16line_ring/first.pcd"},
      {"kitti_hdl64_0001_0000", "kitti_raw_udacity_data_1/0000000001.pcd", "kitti_raw_udacity_data_1/0000000000.pcd"},
      {"kitti_hdl64_0011_0010", "kitti_raw_udacity_data_1/0000000011.pcd", "kitti_raw_udacity_data_1/0000000010.pcd"},
      {"pcl_room_scan2_scan1", "pcl_room_scan_pair/room_scan2.pcd", "pcl_room_scan_pair/room_scan1.pcd"},
  };
  const auto reference_method = std::find_if(
      methods.begin(), methods.end(), [](const Method& m) { return m.name == "o3d-fpfh" || m.name == "pcl-fpfh"; });
  for (const Pair& p : pairs) {
    if (!std::filesystem::exists(lidar + p.source) || !std::filesystem::exists(lidar + p.target)) {
      std::cerr << "skip " << p.name << ": missing " << lidar + p.source << " or " << lidar + p.target << "\n";
      continue;
    }
    const PointCloud source = fednav::cloud::voxel_downsample(fednav::io::read_cloud(lidar + p.source), kVoxel);
    const PointCloud target = fednav::cloud::voxel_downsample(fednav::io::read_cloud(lidar + p.target), kVoxel);
    const fednav::cloud::KdTree tree(target.points);
    std::vector<Row> rows;
    for (const Method& m : methods) rows.push_back(evaluate(m, source, target, SE3()));
    // The reference polishes an independent method's result (a peer's, else ours).
    const Row& start = reference_method != methods.end()
                           ? rows[static_cast<std::size_t>(reference_method - methods.begin())]
                           : rows.front();
    const SE3 T_ref = polished_reference(source, target, SE3(start.T));
    std::string line = fmt::format("  {} (reference from {}: {:.1f} m, {:.1f}°):", p.name, start.method,
                                   T_ref.translation().norm(), T_ref.rotation().angle() * 180.0 / M_PI);
    for (Row& r : rows) {
      errors(r.T, T_ref, r.trans_err, r.rot_err_deg);
      r.success = r.rot_err_deg < kSuccessRotDeg && r.trans_err < kSuccessTrans;
      common_fit(r.T, source, tree, r);
      r.dataset = p.name;
      r.kind = "pair";
      line += fmt::format(" {} {:.2f}°/{:.2f}m/{:.4f}", r.method, r.rot_err_deg, r.trans_err, r.rmse);
      rec.add(std::move(r));
    }
    std::cerr << line << "\n";
  }
}

// Full-cloud point-to-plane ICP of the two 16-line scans from a close guess, median of 7 runs.
void icp_timing(const std::string& lidar) {
  const std::string a = lidar + "sad_16line_ring/first.pcd", b = lidar + "sad_16line_ring/second.pcd";
  if (!std::filesystem::exists(a) || !std::filesystem::exists(b)) return;
  const PointCloud target = fednav::io::read_cloud(a), source = fednav::io::read_cloud(b);
  const reg::RegistrationResult global = reg::register_clouds(source, target);
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0.03, -0.03, 0.02, 0.0, 0.0, 0.5 * M_PI / 180.0;
  const SE3 guess = SE3::exp(xi) * global.T_target_source;
  auto t0 = Clock::now();
  double c0 = process_cpu_seconds();
  const reg::IcpTarget prepared(target, 10);
  const double prepare_wall = since(t0), prepare_cpu = process_cpu_seconds() - c0;
  std::vector<double> wall, cpu;
  reg::RegistrationResult r;
  for (int k = 0; k < 7; ++k) {
    t0 = Clock::now();
    c0 = process_cpu_seconds();
    r = reg::icp(source.points, prepared, guess, reg::default_fine_icp_config());
    wall.push_back(since(t0));
    cpu.push_back(process_cpu_seconds() - c0);
  }
  std::cout << fmt::format(
      "icp-timing: {} -> {} points, point-to-plane ICP from a 5 cm / 0.5° guess: {} iterations, {}, fitness "
      "{:.3f}, rmse {:.4f} m, median {:.1f} ms wall / {:.1f} ms CPU (k-d tree + normals of the target: {:.1f} ms "
      "wall / {:.1f} ms CPU); change from the pipeline's result {:.3f}° / {:.4f} m\n",
      source.size(), target.size(), r.iterations, r.converged ? "converged" : r.failure_reason, r.fitness, r.rmse,
      median(wall) * 1e3, median(cpu) * 1e3, prepare_wall * 1e3, prepare_cpu * 1e3,
      (global.T_target_source.rotation().inverse() * r.T_target_source.rotation()).angle() * 180.0 / M_PI,
      (global.T_target_source.translation() - r.T_target_source.translation()).norm());
}

// One method's rows of one data set: successes, the largest yaw reached without a failure from 0°
// (sweeps), and the medians of the times and errors.
struct MethodSummary {
  std::vector<double> times, cpu, rot, trans, rmse;
  int ok = 0, total = 0;
  double reached = -1.0;
};

MethodSummary summarise(const std::vector<Row>& rows, const std::string& dataset, const std::string& method) {
  MethodSummary s;
  bool broken = false;
  for (const Row& r : rows) {
    if (r.dataset != dataset || r.method != method) continue;
    ++s.total;
    s.ok += r.success ? 1 : 0;
    s.times.push_back(r.seconds);
    s.cpu.push_back(r.cpu_seconds);
    s.rot.push_back(r.rot_err_deg);
    s.trans.push_back(r.trans_err);
    if (std::isfinite(r.rmse)) s.rmse.push_back(r.rmse);
    if (r.kind == "sweep") {
      if (r.success && !broken) s.reached = r.angle_deg;
      if (!r.success) broken = true;
    }
  }
  return s;
}

// Summary: per data set and method, successes, largest yaw reached without a failure from 0°,
// median time, and the time ratio against ours.
void print_summary(const std::vector<Row>& rows, const std::vector<Method>& methods) {
  std::map<std::string, double> ours_median;
  std::cout << fmt::format("{:<24} {:<15} {:>9} {:>8} {:>10} {:>10} {:>10} {:>11} {:>9} {:>7} {:>7}\n", "dataset",
                           "method", "success", "max yaw", "wall ms", "cpu ms", "med rot°", "med trans m", "med rmse",
                           "wall/us", "cpu/us");
  std::vector<std::string> datasets;
  for (const Row& r : rows) {
    if (std::find(datasets.begin(), datasets.end(), r.dataset) == datasets.end()) datasets.push_back(r.dataset);
  }
  for (const std::string& d : datasets) {
    for (const Method& m : methods) {
      const MethodSummary s = summarise(rows, d, m.name);
      if (s.total == 0) continue;
      const double med = median(s.times), med_cpu = median(s.cpu);
      if (m.name == "ours") {
        ours_median[d] = med;
        ours_median[d + "/cpu"] = med_cpu;
      }
      const double ratio = ours_median.count(d) != 0 ? med / ours_median[d] : NAN;
      const double ratio_cpu = ours_median.count(d + "/cpu") != 0 ? med_cpu / ours_median[d + "/cpu"] : NAN;
      std::cout << fmt::format(
          "{:<24} {:<15} {:>4}/{:<4} {:>8} {:>10.1f} {:>10.1f} {:>10.3f} {:>11.4f} {:>9.4f} {:>7.1f} {:>7.1f}\n", d,
          m.name, s.ok, s.total, s.reached < 0 ? std::string("-") : fmt::format("{:.0f}", s.reached), med * 1e3,
          med_cpu * 1e3, median(s.rot), median(s.trans), median(s.rmse), ratio, ratio_cpu);
    }
  }
}

}  // namespace

int main(int argc, char** argv) try {
  Options o;
  if (const int code = parse(argc, argv, o); code != 0) return code < 0 ? 0 : code;
  std::vector<Method> methods;
  for (Method& m : all_methods()) {
    if (o.methods.empty() || o.methods.count(m.name) != 0) methods.push_back(std::move(m));
  }
#ifndef FEDNAV_HAVE_OPEN3D
  std::cerr << "note: built without Open3D: the o3d-* rows are skipped\n";
#endif
  std::filesystem::create_directories(o.out);
  const std::string csv_path = o.out + "/registration_sweep.csv";
  Recorder rec(csv_path);
  if (o.sweep) {
    for (const Scan& scan : sweep_scans(o)) sweep_scan(scan, methods, o.step, rec);
  }
  if (o.pairs) {
    mulran_pairs(o.data + "/lidar/", o.quick ? 3 : 10, methods, rec);
    unreferenced_pairs(o.data + "/lidar/", methods, rec);
  } else {
    std::cerr << "mulran pairs not run (--only sweep)\n";
  }
  if (o.icp_timing) icp_timing(o.data + "/lidar/");
  print_summary(rec.rows(), methods);
  std::cout << "CSV: " << csv_path << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_registration_sweep: " << e.what() << "\n";
  return 1;
}
