// Table 1 of the paper, reproduced and extended: keypoints and time of Voxel-SIFT, our ISS, PCL's
// ISSKeypoint3D, SIFTKeypoint and HarrisKeypoint3D on real scans and a simulated 16-line office
// corridor, with chance-corrected repeatability and descriptor match precision (features/quality.hpp).
//
// Pairs: every scan against itself turned 30° in yaw (--turn), moved 1 m and given 1 cm noise
// ("synthetic"), plus real second viewpoints where the transform is known (MulRan keyframes 0/1
// with their SLAM poses, decimetre-level; two simulated corridor scans, exact). Match precision
// uses the same descriptor (Voxel-SIFT's) at every detector's keypoints, so it compares the
// keypoints. A control row (voxel-grid centroids, no detector) shows how much of the corrected
// repeatability coverage alone earns.
// Times: wall clock, median over repeats, one thread, without file I/O, with freed heap kept
// mapped for every method alike (core/heap.hpp, as the fednav CLI does).
// Writes docs/features_table.csv and docs/features_table.md and prints the table.
//
//   build/bench/bench_keypoints [--repeats N] [--only WORD[,WORD...]] [--set FIELD=VALUE]... [--turn DEG]
//       [--data DIR]
#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/resolution.hpp>
#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/core/heap.hpp>
#include <fednav/features/iss.hpp>
#include <fednav/features/quality.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/sim/lidar_model.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <pcl/keypoints/harris_3d.h>
#include <pcl/keypoints/iss_3d.h>
#include <pcl/keypoints/sift_keypoint.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace fednav;

namespace {

struct Pair {
  std::string scan;  ///< table label
  std::string kind;  ///< "synthetic" or "real viewpoint"
  cloud::PointCloud a, b;
  SE3 T_b_a;
  Eigen::Vector3d viewpoint_b = Eigen::Vector3d::Zero();  ///< A's sensor origin in B's frame
  double voxel = 0.25;                                    ///< Voxel-SIFT voxel for this scan
};

struct Detector {
  std::string name;
  std::function<std::vector<Eigen::Vector3d>(const cloud::PointCloud&, double resolution)> run;
  int repeats;
};

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const cloud::PointCloud& c) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  out->reserve(c.size());
  for (const auto& p : c.points)
    out->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return out;
}

template <class Cloud>
std::vector<Eigen::Vector3d> positions(const Cloud& c) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : c) out.emplace_back(p.x, p.y, p.z);
  return out;
}

std::vector<Eigen::Vector3d> pcl_iss(const cloud::PointCloud& c, double res) {
  pcl::ISSKeypoint3D<pcl::PointXYZ, pcl::PointXYZ> iss;
  iss.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  iss.setSalientRadius(6 * res);
  iss.setNonMaxRadius(4 * res);
  iss.setThreshold21(0.975);
  iss.setThreshold32(0.975);
  iss.setMinNeighbors(5);
  iss.setNumberOfThreads(1);
  iss.setInputCloud(to_pcl(c));
  pcl::PointCloud<pcl::PointXYZ> out;
  iss.compute(out);
  return positions(out);
}

std::vector<Eigen::Vector3d> pcl_sift(const cloud::PointCloud& c, double /*res*/) {
  // Geometry only, as in PCL's SIFT-on-XYZ tutorial: z serves as the "intensity".
  pcl::PointCloud<pcl::PointXYZI>::Ptr in(new pcl::PointCloud<pcl::PointXYZI>);
  for (const auto& p : c.points) {
    pcl::PointXYZI q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    q.intensity = q.z;
    in->push_back(q);
  }
  pcl::SIFTKeypoint<pcl::PointXYZI, pcl::PointWithScale> sift;
  sift.setSearchMethod(pcl::search::KdTree<pcl::PointXYZI>::Ptr(new pcl::search::KdTree<pcl::PointXYZI>));
  sift.setScales(0.2f, 4, 3);
  sift.setMinimumContrast(0.005f);
  sift.setInputCloud(in);
  pcl::PointCloud<pcl::PointWithScale> out;
  sift.compute(out);
  return positions(out);
}

std::vector<Eigen::Vector3d> pcl_harris(const cloud::PointCloud& c, double res) {
  pcl::HarrisKeypoint3D<pcl::PointXYZ, pcl::PointXYZI> harris;
  harris.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  harris.setRadius(static_cast<float>(6 * res));
  harris.setNonMaxSupression(true);
  harris.setRefine(false);
  harris.setThreshold(1e-6f);
  harris.setNumberOfThreads(1);
  harris.setInputCloud(to_pcl(c));
  pcl::PointCloud<pcl::PointXYZI> out;
  harris.compute(out);
  return positions(out);
}

cloud::PointCloud noisy_moved(const cloud::PointCloud& a, const SE3& T, unsigned seed) {
  cloud::PointCloud b = cloud::transformed(a, T);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.01);
  for (auto& p : b.points) p += Eigen::Vector3d(n(rng), n(rng), n(rng));
  return b;
}

cloud::PointCloud from_scan(const LidarScan& s) {
  cloud::PointCloud c;
  for (const auto& p : s.points) {
    c.points.emplace_back(p.x, p.y, p.z);
    c.intensities.push_back(p.intensity);
    c.rings.push_back(p.ring);
  }
  return c;
}

/// The synthetic pair of one shared scan (`rel` under `data`; thinned to `thin` m voxels when > 0):
/// the scan against itself moved by T with 1 cm noise.
void add_synthetic_pair(const std::string& data, const std::string& label, const std::string& rel, double voxel,
                        double thin, const SE3& T, const std::string& kind, std::vector<Pair>& pairs) {
  const std::string path = data + "/" + rel;
  if (!bench::present_or_skip(path, label)) return;
  Pair p;
  p.scan = label;
  p.kind = kind;
  p.a = io::read_cloud(path);
  if (thin > 0.0) p.a = cloud::voxel_downsample(p.a, thin);
  p.b = noisy_moved(p.a, T, 11);
  p.T_b_a = T;
  p.viewpoint_b = T * Eigen::Vector3d::Zero();
  p.voxel = voxel;
  pairs.push_back(std::move(p));
}

/// Real second viewpoint: MulRan keyframes 0 and 1, T_1_0 = T_w_1⁻¹ T_w_0 from the SLAM poses.
void add_mulran_pair(const std::string& data, std::vector<Pair>& pairs) {
  const std::string mulran = data + "/lidar/mulran_riverside02_keyframes";
  if (!bench::present_or_skip(mulran + "/optimized_poses.txt", "MulRan keyframes")) return;
  std::ifstream in(mulran + "/optimized_poses.txt");
  SE3 pose[2];
  for (auto& T_w : pose) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) in >> M(r, c);
    T_w = SE3(M);
  }
  Pair p;
  p.scan = "mulran_riverside02 keyframes 0→1 (64-line)";
  p.kind = "real viewpoint (SLAM poses)";
  p.a = io::read_cloud(mulran + "/scans/000000.pcd");
  p.b = io::read_cloud(mulran + "/scans/000001.pcd");
  p.T_b_a = pose[1].inverse() * pose[0];
  p.viewpoint_b = p.T_b_a * Eigen::Vector3d::Zero();
  pairs.push_back(std::move(p));
}

/// Simulated 16-line office corridor (the paper's indoor gallery): its synthetic pair (moved by T)
/// and two viewpoints with the exact transform.
void add_corridor_pairs(const SE3& T, const std::string& synthetic_kind, std::vector<Pair>& pairs) {
  try {
    const sim::World world = sim::load_world("office");
    const auto caster = sim::make_ray_caster(world);
    io::LidarInfo info;
    sim::LidarModelConfig model;
    model.motion_distortion = false;
    const SE3 T_w_a(SO3::rot_z(0.0), Eigen::Vector3d(5.0, 11.25, 0.45));
    const SE3 T_w_b(SO3::rot_z(20.0 * std::numbers::pi / 180.0), Eigen::Vector3d(6.0, 11.5, 0.45));
    sim::LidarSimulator lidar_a(world, *caster, info, model, 21);
    sim::LidarSimulator lidar_b(world, *caster, info, model, 22);
    Pair p;
    p.scan = "simulated office corridor (16-line)";
    p.kind = "real viewpoint (simulated, exact)";
    p.a = from_scan(lidar_a.scan(0.0, [&](Time) { return T_w_a; }));
    p.b = from_scan(lidar_b.scan(0.0, [&](Time) { return T_w_b; }));
    p.T_b_a = T_w_b.inverse() * T_w_a;
    p.viewpoint_b = p.T_b_a * Eigen::Vector3d::Zero();
    p.voxel = 0.25;
    Pair s;
    s.scan = p.scan;
    s.kind = synthetic_kind;
    s.a = p.a;
    s.b = noisy_moved(p.a, T, 12);
    s.T_b_a = T;
    s.viewpoint_b = T * Eigen::Vector3d::Zero();
    s.voxel = p.voxel;
    pairs.push_back(std::move(s));
    pairs.push_back(std::move(p));
  } catch (const std::exception& e) {
    std::cerr << "simulated corridor skipped: " << e.what() << "\n";
  }
}

/// A dense 32-line scan of the simulated office (VLP-32-like: 32 beams over −25°…+15°, 0.15° azimuth
/// steps, 1 cm range noise, ~76k points indoors): its synthetic pair (moved by T), at the default
/// voxel, as a user of a dense scanner would run it.
void add_dense_office_pair(const SE3& T, const std::string& kind, std::vector<Pair>& pairs) {
  try {
    const sim::World world = sim::load_world("office");
    const auto caster = sim::make_ray_caster(world);
    io::LidarInfo info;
    info.beams = 32;
    info.elevation_min_deg = -25.0;
    info.elevation_max_deg = 15.0;
    info.azimuth_step_deg = 0.15;
    info.range_noise_sigma = 0.01;
    sim::LidarModelConfig model;
    model.motion_distortion = false;
    sim::LidarSimulator lidar(world, *caster, info, model, 23);
    Pair p;
    p.scan = "simulated office, dense 32-line";
    p.kind = kind;
    p.a = from_scan(lidar.scan(0.0, [](Time) { return SE3(SO3::rot_z(0.3), Eigen::Vector3d(5.0, 11.25, 0.45)); }));
    p.b = noisy_moved(p.a, T, 13);
    p.T_b_a = T;
    p.viewpoint_b = T * Eigen::Vector3d::Zero();
    pairs.push_back(std::move(p));
  } catch (const std::exception& e) {
    std::cerr << "dense simulated office skipped: " << e.what() << "\n";
  }
}

/// The pairs (shared scans under `data`); the synthetic ones turn each scan by `turn_deg` in yaw
/// (the table's 30° by default).
std::vector<Pair> load_pairs(const std::string& data, double turn_deg) {
  std::vector<Pair> pairs;
  const SE3 T(SO3::rot_z(turn_deg * std::numbers::pi / 180.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  const std::string kind = fmt::format("synthetic {:g}°/1 m/1 cm", turn_deg);
  add_synthetic_pair(data, "sad_16line_ring/first (16-line, outdoor)", "lidar/sad_16line_ring/first.pcd", 0.25, 0.0, T,
                     kind, pairs);
  // The room scan holds many duplicated points and is far denser near the scanner than a LiDAR
  // sweep: thinned to 5 cm voxels (for every method alike) so that ISS finishes in seconds.
  add_synthetic_pair(data, "pcl_room_scan_pair/room_scan1 (indoor, 5 cm thinned)",
                     "lidar/pcl_room_scan_pair/room_scan1.pcd", 0.15, 0.05, T, kind, pairs);
  add_synthetic_pair(data, "kitti_raw_udacity_data_1/0000000000 (64-line road)",
                     "lidar/kitti_raw_udacity_data_1/0000000000.pcd", 0.25, 0.0, T, kind, pairs);
  // The same room nearly as the scanner delivers it (only duplicates within 1 cm merged), at the
  // default voxel.
  add_synthetic_pair(data, "pcl_room_scan_pair/room_scan1 (indoor, dense, 1 cm thinned)",
                     "lidar/pcl_room_scan_pair/room_scan1.pcd", 0.25, 0.01, T, kind, pairs);
  add_mulran_pair(data, pairs);
  add_corridor_pairs(T, kind, pairs);
  add_dense_office_pair(T, kind, pairs);
  return pairs;
}

struct Row {
  std::string scan, kind, method;
  std::size_t points = 0, keypoints = 0;
  double seconds = 0.0;      ///< wall clock
  double cpu_seconds = 0.0;  ///< CPU time of the thread (what one core spends, whatever the machine's load)
  features::Repeatability rep;
  features::MatchPrecision match;
  double speedup_vs_pcl_iss = 0.0;
};

struct Options {
  int repeats = 5;
  double turn_deg = 30.0;
  std::string only;              // comma-separated words: detectors whose name holds one
  std::vector<std::string> set;  // FIELD=VALUE of Voxel-SIFT
  std::string data = bench::shared_data_dir();
  /// Whether the table of docs/ is written: only for the table's own settings.
  [[nodiscard]] bool writes_docs() const { return only.empty() && set.empty() && turn_deg == 30.0; }
};

/// Applies the --set overrides to a scan's Voxel-SIFT settings (voxel_scale multiplies its voxel);
/// throws fednav::Error for a malformed one or an unknown field.
void apply_overrides(const std::vector<std::string>& set, features::VoxelSiftConfig& vs) {
  for (const std::string& kv : set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw Error("--set wants FIELD=VALUE, got " + kv);
    const std::string field = kv.substr(0, eq);
    const double value = std::atof(kv.c_str() + eq + 1);
    if (field == "voxel_scale")
      vs.voxel_size *= value;
    else if (field == "base_scale")
      vs.base_scale = value;
    else if (field == "levels")
      vs.levels = static_cast<int>(value);
    else if (field == "mass")
      vs.mass = static_cast<features::VoxelMass>(static_cast<int>(value));  // 0, 1, 2: occupancy, density, points
    else if (field == "kernel_extent")
      vs.kernel_extent = value;
    else if (field == "scale_exponent")
      vs.scale_exponent = value;
    else if (field == "contrast_threshold")
      vs.contrast_threshold = value;
    else if (field == "edge_ratio")
      vs.edge_ratio = value;
    else if (field == "max_offset")
      vs.max_offset = value;
    else if (field == "descriptor_bins")
      vs.descriptor_bins = static_cast<int>(value);
    else if (field == "align_grid")
      vs.align_grid = value != 0.0;
    else
      throw Error("--set: unknown Voxel-SIFT field " + field);
  }
}

/// The detectors compared on one pair (Voxel-SIFT run with the viewpoint of the side `use_b` names).
std::vector<Detector> detectors(const Pair& pair, const features::VoxelSiftConfig& vs,
                                const features::VoxelSiftConfig& vs_b, const bool& use_b, int repeats) {
  return {
      {"Voxel-SIFT (ours, + descriptors)",
       [&](const cloud::PointCloud& c, double) { return features::detect_voxel_sift(c, use_b ? vs_b : vs).points; },
       repeats},
      {"ISS (ours, Zhong density weights)",
       [](const cloud::PointCloud& c, double r) {
         features::IssConfig ic;
         ic.salient_radius = 6 * r;
         ic.non_max_radius = 4 * r;
         return features::detect_iss(c, ic).points;
       },
       std::max(1, repeats / 2)},
      {"PCL ISSKeypoint3D", pcl_iss, std::max(1, repeats / 2)},
      {"PCL SIFTKeypoint", pcl_sift, std::max(1, repeats / 2)},
      {"PCL HarrisKeypoint3D", pcl_harris, std::max(1, repeats / 2)},
      // Control for the chance correction: no detection at all, one point per occupied voxel
      // (centroid). Its repeatability is pure coverage; a detector near it in "rep. corrected"
      // is rewarded for spreading keypoints evenly, not for finding the same structures.
      {"Control: voxel-grid centroids (no detector)",
       [&pair](const cloud::PointCloud& c, double) { return cloud::voxel_downsample(c, pair.voxel).points; }, repeats},
  };
}

/// One detector on one pair: timed on A (median of its repeats), run once on B, then both sides'
/// keypoints described with Voxel-SIFT's descriptor and compared.
Row measure(const Pair& pair, const Detector& d, double res, const features::VoxelSiftConfig& vs,
            const features::VoxelSiftConfig& vs_b, bool& use_b) {
  std::vector<double> times, cpu_times;
  std::vector<Eigen::Vector3d> ka_points;
  for (int r = 0; r < d.repeats; ++r) {
    use_b = false;
    const double cpu_start = thread_cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    ka_points = d.run(pair.a, res);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    cpu_times.push_back(thread_cpu_seconds() - cpu_start);
  }
  use_b = true;
  features::Keypoints ka, kb;
  ka.points = ka_points;
  kb.points = d.run(pair.b, res);
  ka.descriptors = features::describe_voxel_sift(pair.a, ka.points, vs);
  kb.descriptors = features::describe_voxel_sift(pair.b, kb.points, vs_b);
  Row row;
  row.scan = pair.scan;
  row.kind = pair.kind;
  row.method = d.name;
  row.points = pair.a.size();
  row.keypoints = ka.size();
  row.seconds = fednav::median(times);
  row.cpu_seconds = fednav::median(cpu_times);
  row.rep = features::repeatability(ka, kb, pair.T_b_a, pair.a, pair.b);
  row.match = features::match_precision(ka, kb, pair.T_b_a);
  std::cerr << fmt::format("{} | {} | {}: {} keypoints, {:.2f} ms, rep {:.3f}\n", pair.scan, pair.kind, d.name,
                           row.keypoints, row.seconds * 1e3, row.rep.corrected);
  return row;
}

/// The rows of one pair: every selected detector, with its speed relative to PCL's ISS.
std::vector<Row> pair_rows(const Pair& pair, const Options& o) {
  const std::vector<std::string> only = bench::split_list(o.only);
  const auto selected = [&](const std::string& name) {
    return only.empty() || std::any_of(only.begin(), only.end(),
                                       [&](const std::string& w) { return name.find(w) != std::string::npos; });
  };
  const double res = cloud::cloud_resolution(cloud::KdTree(pair.a.points), 4);
  features::VoxelSiftConfig vs;
  vs.voxel_size = pair.voxel;
  vs.describe = true;
  apply_overrides(o.set, vs);
  features::VoxelSiftConfig vs_b = vs;
  vs_b.viewpoint = pair.viewpoint_b;
  bool use_b = false;  // which viewpoint the Voxel-SIFT detector/descriptor is run with
  double pcl_iss_seconds = 0.0;
  std::vector<Row> block;
  for (const Detector& d : detectors(pair, vs, vs_b, use_b, o.repeats)) {
    if (!selected(d.name)) continue;
    block.push_back(measure(pair, d, res, vs, vs_b, use_b));
    if (d.name == "PCL ISSKeypoint3D") pcl_iss_seconds = block.back().seconds;
  }
  for (Row& r : block) r.speedup_vs_pcl_iss = r.seconds > 0.0 ? pcl_iss_seconds / r.seconds : 0.0;
  return block;
}

/// The machine may be shared: its load average goes into the table's header, beside the times.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  return in >> one ? one : std::string("unknown");
}

/// One line per row, for runs that leave docs/ alone.
void print_rows(const std::vector<Row>& rows) {
  for (const Row& r : rows) {
    std::cout << fmt::format(
        "{} | {} | {} | {} kp | {:.1f} ms (CPU {:.1f} ms) | rep {:.3f} (raw {:.3f}, chance {:.3f}) | match {:.3f}\n",
        r.scan, r.kind, r.method, r.keypoints, r.seconds * 1e3, r.cpu_seconds * 1e3, r.rep.corrected, r.rep.raw,
        r.rep.chance, r.match.precision);
  }
}

/// docs/features_table.csv and docs/features_table.md, and the table on stdout.
void write_docs_table(const std::vector<Row>& rows, int repeats, const std::string& load_before) {
  const std::string docs = std::string(FEDNAV_SOURCE_DIR) + "/docs";
  std::filesystem::create_directories(docs);
  std::ofstream csv(docs + "/features_table.csv");
  csv << "scan,pair,method,points,keypoints,total_ms,cpu_ms,ms_per_100_points,points_per_second,repeatability_raw,"
         "repeatability_chance,repeatability_corrected,match_precision,speedup_vs_pcl_iss\n";
  std::string md =
      "| scan | pair | method | points | keypoints | total ms | CPU ms | ms / 100 pts | rep. raw | chance | rep. "
      "corrected | "
      "match precision | x PCL ISS speed |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const double per100 = r.seconds * 1e3 / (static_cast<double>(r.points) / 100.0);
    csv << fmt::format("\"{}\",\"{}\",\"{}\",{},{},{:.3f},{:.3f},{:.5f},{:.0f},{:.4f},{:.4f},{:.4f},{:.4f},{:.2f}\n",
                       r.scan, r.kind, r.method, r.points, r.keypoints, r.seconds * 1e3, r.cpu_seconds * 1e3, per100,
                       r.points / r.seconds, r.rep.raw, r.rep.chance, r.rep.corrected, r.match.precision,
                       r.speedup_vs_pcl_iss);
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {:.1f} | {:.1f} | {:.4f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} |\n", r.scan,
        r.kind, r.method, r.points, r.keypoints, r.seconds * 1e3, r.cpu_seconds * 1e3, per100, r.rep.raw, r.rep.chance,
        r.rep.corrected, r.match.precision, r.speedup_vs_pcl_iss);
  }
  std::ofstream(docs + "/features_table.md")
      << "# Table 1 reproduced: keypoint detectors on real and simulated scans\n\n"
         "Generated by `build/bench/bench_keypoints --repeats "
      << repeats
      << "` (bench/keypoints.cpp). Times: wall clock and CPU "
         "time of the thread, medians of "
      << repeats << " runs (our ISS and PCL: " << std::max(1, repeats / 2)
      << "), one thread, no file I/O, freed heap kept mapped for every method (fednav/core/heap.hpp); Voxel-SIFT "
         "times include its descriptors. Repeatability: ε = 0.2 m, "
         "corrected = (raw − chance)/(1 − chance), chance from as many random points. Match precision: nearest "
         "neighbour in the Voxel-SIFT descriptor space, computed at every detector's keypoints. 1-minute load "
         "average of the machine at the start and end of the run: "
      << load_before << " / " << load_average()
      << " (when it exceeds the number of cores, other jobs shared them and "
         "the wall times are inflated, the CPU times less so; compare times within one run).\n\n"
      << md;
  std::cout << md;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Table 1 of the paper: keypoint detectors on real and simulated scans (writes docs/features_table.*)"};
  app.add_option("--repeats", o.repeats, "timed runs per detector (our ISS and PCL: half)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--only", o.only,
                 "comma-separated words: only the detectors whose name holds one (e.g. \"Voxel,PCL ISS\"); prints the "
                 "rows, leaves docs/ alone");
  app.add_option("--set", o.set,
                 "FIELD=VALUE: a Voxel-SIFT setting for every scan (voxel_scale multiplies each scan's voxel); "
                 "repeatable, leaves docs/ alone");
  app.add_option("--turn", o.turn_deg,
                 "yaw of the synthetic pairs, degrees (the table's 30; else docs/ are left alone)")
      ->capture_default_str();
  app.add_option("--data", o.data, "the shared recordings (lidar/...)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    fednav::keep_freed_heap_mapped();
    const std::string load_before = load_average();
    std::vector<Row> rows;
    for (const Pair& pair : load_pairs(o.data, o.turn_deg)) {
      const std::vector<Row> block = pair_rows(pair, o);
      rows.insert(rows.end(), block.begin(), block.end());
    }
    if (o.writes_docs()) {
      write_docs_table(rows, o.repeats, load_before);
    } else {
      print_rows(rows);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_keypoints: " << e.what() << "\n";
    return 1;
  }
}
