// Monocular visual odometry: the direct sparse odometry (the paper's VO, docs/paper.md §4) against the
// ORB feature-based baseline, run side by side on the same frames in one process.
// Figures per sequence and method: ATE RMSE after Sim(3) alignment (the scale is unobservable),
// share of frames tracked, CPU ms per frame (median, 95th percentile and mean), keyframes, losses.
// Methods: direct (with its window optimisation), direct-nowin (each keyframe keeps its tracked
// pose: DirectWindowConfig::enabled = false), orb.
//
//   build/bench/bench_vo [--seconds S] [--methods direct,orb] [--csv-dir DIR] [--gyro] [--dataset DIR]...
//       [--seed S] [--cache DIR] [--data DIR]
//
// --gyro: each frame gets the camera's rotation since the previous frame from the dataset's gyro
// (imu0, integrated without bias correction) as its rotation prior, as `fednav run` does.
// A sequence is a fednav dataset folder (cam0/ + sensors.yaml + groundtruth/) or the TUM RGB-D
// folder tum_fr3_teddy_first200 (frames.txt, groundtruth.txt; colour PNGs read as grey). Default:
// the built-in office simulated on the zigzag and circle paths (full length, kept under --cache)
// and DATA/vision/tum_fr3_teddy_first200 of the shared recordings (skipped when absent).
#include <fednav/core/error.hpp>
#include <fednav/eval/alignment.hpp>
#include <fednav/eval/association.hpp>
#include <fednav/eval/ate.hpp>
#include <fednav/ins/gyro_integration.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/trajectory_io.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace fednav;

// A sequence: camera, frame loader and the camera's ground-truth poses.
struct Sequence {
  std::string name;
  vision::PinholeCamera camera;
  std::vector<Time> times;
  std::function<CameraFrame(std::size_t)> load;
  std::vector<StampedPose> groundtruth;  // T_world_cam
  /// R_prev_cur of the camera from the gyro, for frame i > 0 (empty: no IMU or --gyro not given)
  std::function<std::optional<SO3>(std::size_t)> rotation_prior;
};

Sequence open_fednav(const std::string& dir, double seconds, bool gyro, std::shared_ptr<io::Dataset>& keep) {
  keep = std::make_shared<io::Dataset>(io::Dataset::open(dir));
  const io::Dataset& ds = *keep;
  if (!ds.sensors().camera) {
    throw Error(dir + ": no cam0 in sensors.yaml");
  }
  const io::CameraInfo& c = *ds.sensors().camera;
  Sequence s;
  s.name = std::filesystem::path(dir).filename().string();
  s.camera = {c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.distortion};
  const auto& index = ds.camera_index();
  for (const auto& e : index) {
    if (e.time - index.front().time > seconds) {
      break;
    }
    s.times.push_back(e.time);
  }
  const io::Dataset* p = keep.get();
  s.load = [p](std::size_t i) { return p->load_camera_frame(i); };
  for (const NavState& g : ds.groundtruth()) {
    s.groundtruth.push_back({g.time, g.T_world_body * c.T_body_sensor});
  }
  if (gyro && !ds.imu().empty()) {
    const SO3 R_bc = c.T_body_sensor.rotation();
    s.rotation_prior = [p, R_bc, times = s.times](std::size_t i) -> std::optional<SO3> {
      const std::optional<SO3> R_b = ins::integrate_gyro(p->imu(), times[i - 1], times[i]);
      if (!R_b) return std::nullopt;
      return R_bc.inverse() * *R_b * R_bc;
    };
  }
  return s;
}

Sequence open_tum(const std::string& dir, double seconds) {
  Sequence s;
  s.name = std::filesystem::path(dir).filename().string();
  s.camera = {640, 480, 535.4, 539.2, 320.1, 247.6, {0, 0, 0, 0}};
  std::ifstream in(dir + "/frames.txt");
  std::string line;
  std::vector<std::string> files;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream ls(line);
    double t = 0;
    std::string f;
    ls >> t >> f;
    if (!s.times.empty() && t - s.times.front() > seconds) {
      break;
    }
    s.times.push_back(t);
    files.push_back(dir + "/" + f);
  }
  s.load = [files, times = s.times](std::size_t i) {
    const io::Image8 img = io::read_png_grey(files[i]);
    return CameraFrame{times[i], img.width, img.height, img.pixels};
  };
  s.groundtruth = io::read_tum_poses(dir + "/groundtruth.txt", io::TimeOrder::non_decreasing);
  return s;
}

struct Run {
  std::unique_ptr<vision::VisualOdometry> vo;
  std::vector<StampedPose> estimate;
  std::vector<double> ms;
  int tracked = 0, keyframes = 0, losses = 0;
  bool was_ok = false;
  std::ofstream csv;
};

// The CPU time per frame at quantile q (numpy.percentile), 0 without frames.
double ms_quantile(const std::vector<double>& ms, double q) { return ms.empty() ? 0.0 : fednav::percentile(ms, q); }

std::vector<Run> make_runs(const Sequence& seq, const std::vector<std::string>& methods, const std::string& csv_dir) {
  std::vector<Run> runs;
  for (const std::string& m : methods) {
    Run r;
    vision::DirectConfig direct;
    direct.window.enabled = m != "direct-nowin";
    r.vo = m == "orb" ? vision::make_orb_odometry(seq.camera) : vision::make_direct_odometry(seq.camera, direct);
    if (!csv_dir.empty()) {
      r.csv.open(csv_dir + "/" + seq.name + "_" + m + ".csv");
      r.csv << "# time tracking_ok keyframe tracked_points residual ms x y z status\n";
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

// Every frame of the sequence through every method.
void track_all(const Sequence& seq, std::vector<Run>& runs) {
  for (std::size_t i = 0; i < seq.times.size(); ++i) {
    const CameraFrame frame = seq.load(i);
    for (Run& r : runs) {
      const std::optional<SO3> prior = seq.rotation_prior && i > 0 ? seq.rotation_prior(i) : std::nullopt;
      const vision::FrameResult res = r.vo->track(frame, prior);
      r.ms.push_back(1e3 * res.seconds);
      if (res.tracking_ok()) {
        ++r.tracked;
        r.estimate.push_back({res.time, res.T_world_cam});
      } else if (r.was_ok) {
        ++r.losses;
      }
      r.was_ok = res.tracking_ok();
      r.keyframes += res.keyframe ? 1 : 0;
      if (r.csv.is_open()) {
        r.csv << std::fixed << res.time << ' ' << res.tracking_ok() << ' ' << res.keyframe << ' ' << res.tracked_points
              << ' ' << res.residual << ' ' << 1e3 * res.seconds << ' ' << res.T_world_cam.translation().transpose()
              << " \"" << res.status() << "\"\n";
      }
    }
  }
}

// One row: ATE RMSE after Sim(3) alignment over the tracked frames (−1: too few), path length.
void print_row(const Sequence& seq, const std::string& method, const Run& r) {
  const auto ref = eval::timed_poses(std::span<const StampedPose>(seq.groundtruth));
  double ate = -1, length = 0;
  if (r.estimate.size() >= 3) {
    try {
      const auto est = eval::timed_poses(std::span<const StampedPose>(r.estimate));
      eval::PosePairs pp = eval::associate_by_time(ref, est, {0.02});
      for (std::size_t j = 1; j < pp.size(); ++j) {
        length += (pp.ref[j].translation() - pp.ref[j - 1].translation()).norm();
      }
      (void)eval::align(pp, eval::Alignment::sim3);
      ate = eval::compute_ate(pp).translation.rmse;
    } catch (const Error& e) {
      std::fprintf(stderr, "  %s: evaluation failed: %s\n", method.c_str(), e.what());
    }
  }
  const double ms_mean =
      r.ms.empty() ? 0.0 : std::accumulate(r.ms.begin(), r.ms.end(), 0.0) / static_cast<double>(r.ms.size());
  std::printf("| %-24s | %-12s | %5zu | %5.1f %% | %8.3f | %6.2f | %6.1f | %6.1f | %6.1f | %4d | %3d |\n",
              seq.name.c_str(), method.c_str(), seq.times.size(),
              100.0 * r.tracked / static_cast<double>(seq.times.size()), ate, length, ms_quantile(r.ms, 0.5),
              ms_quantile(r.ms, 0.95), ms_mean, r.keyframes, r.losses);
  std::fflush(stdout);
}

void run_sequence(const Sequence& seq, const std::vector<std::string>& methods, const std::string& csv_dir) {
  std::vector<Run> runs = make_runs(seq, methods, csv_dir);
  track_all(seq, runs);
  for (std::size_t k = 0; k < runs.size(); ++k) print_row(seq, methods[k], runs[k]);
}

struct Options {
  double seconds = 60.0;
  std::string methods = "direct,orb";
  std::string csv_dir;
  bool gyro = false;
  std::vector<std::string> datasets;
  int seed = 1;
  std::string cache = bench::default_cache_dir();
  std::string data = bench::shared_data_dir();
};

// The sequences: those given, else the simulated office on both paths and the TUM sequence.
std::vector<std::string> sequences(const Options& o) {
  if (!o.datasets.empty()) return o.datasets;
  std::vector<std::string> out;
  for (const char* path : {"zigzag", "circle"}) out.push_back(bench::simulated_dataset(o.cache, path, 0.0, o.seed));
  const std::string tum = o.data + "/vision/tum_fr3_teddy_first200";
  if (bench::present_or_skip(tum, "TUM fr3/teddy")) out.push_back(tum);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Direct sparse monocular VO against the ORB baseline on the same frames"};
  app.add_option("--seconds", o.seconds, "first seconds of each sequence")->capture_default_str();
  app.add_option("--methods", o.methods, "comma-separated: direct, direct-nowin, orb")->capture_default_str();
  app.add_option("--csv-dir", o.csv_dir, "write one CSV of frame results per sequence and method here");
  app.add_flag("--gyro", o.gyro, "rotation prior from the dataset's gyro (imu0), as fednav run does");
  app.add_option("--dataset", o.datasets,
                 "sequence folder, fednav layout or TUM RGB-D (repeatable; default: the simulated office on zigzag and "
                 "circle, and the shared TUM fr3/teddy)");
  app.add_option("--seed", o.seed, "seed of the default simulated datasets")->capture_default_str();
  app.add_option("--cache", o.cache, "folder of the simulated datasets")->capture_default_str();
  app.add_option("--data", o.data, "the shared recordings (vision/...)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::vector<std::string> methods = bench::split_list(o.methods);
  if (!o.csv_dir.empty()) std::filesystem::create_directories(o.csv_dir);
  std::printf("bench_vo: first %.0f s of each sequence; ATE RMSE after Sim(3) alignment over the tracked frames\n\n",
              o.seconds);
  std::printf(
      "| sequence                 | method       | frames | tracked | ATE m    | path m | ms med | ms p95 | ms mean | "
      "KFs  | "
      "lost |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& dir : sequences(o)) {
    try {
      std::shared_ptr<io::Dataset> keep;
      const Sequence seq = std::filesystem::exists(dir + "/frames.txt") ? open_tum(dir, o.seconds)
                                                                        : open_fednav(dir, o.seconds, o.gyro, keep);
      run_sequence(seq, methods, o.csv_dir);
    } catch (const std::exception& e) {
      std::printf("| %s | skipped: %s |\n", dir.c_str(), e.what());
    }
  }
  return 0;
}
