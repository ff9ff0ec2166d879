// Monocular visual odometry: the direct sparse odometry (the paper's VO, docs/paper.md §4) against the
// ORB feature-based baseline, run side by side on the same frames in one process.
// Figures per sequence and method: ATE RMSE after Sim(3) alignment (the scale is unobservable),
// share of frames tracked, CPU ms per frame (median and 95th percentile), keyframes, losses.
//
//   bench_vo [--seconds S] [--methods direct,orb] [--csv-dir DIR] [--gyro] [sequence ...]
//
// --gyro: each frame gets the camera's rotation since the previous frame from the dataset's gyro
// (imu0, integrated without bias correction) as its rotation prior, as `fednav run` does.
// A sequence is a fednav dataset folder (cam0/ + sensors.yaml + groundtruth/) or the TUM RGB-D
// folder tum_fr3_teddy_first200 (frames.txt, groundtruth.txt; colour PNGs read as grey). Default:
// /work/simdata/office_zigzag, /work/simdata/office_circle, shared/data/vision/tum_fr3_teddy_first200.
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

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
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

double percentile(std::vector<double> v, double q) {
  if (v.empty()) {
    return 0;
  }
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void run_sequence(const Sequence& seq, const std::vector<std::string>& methods, const std::string& csv_dir) {
  std::vector<Run> runs;
  for (const std::string& m : methods) {
    Run r;
    r.vo = m == "orb" ? vision::make_orb_odometry(seq.camera) : vision::make_direct_odometry(seq.camera);
    if (!csv_dir.empty()) {
      r.csv.open(csv_dir + "/" + seq.name + "_" + m + ".csv");
      r.csv << "# time tracking_ok keyframe tracked_points residual ms x y z status\n";
    }
    runs.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < seq.times.size(); ++i) {
    const CameraFrame frame = seq.load(i);
    for (Run& r : runs) {
      const std::optional<SO3> prior = seq.rotation_prior && i > 0 ? seq.rotation_prior(i) : std::nullopt;
      const vision::FrameResult res = r.vo->track(frame, prior);
      r.ms.push_back(1e3 * res.seconds);
      if (res.tracking_ok) {
        ++r.tracked;
        r.estimate.push_back({res.time, res.T_world_cam});
      } else if (r.was_ok) {
        ++r.losses;
      }
      r.was_ok = res.tracking_ok;
      r.keyframes += res.keyframe ? 1 : 0;
      if (r.csv.is_open()) {
        r.csv << std::fixed << res.time << ' ' << res.tracking_ok << ' ' << res.keyframe << ' ' << res.tracked_points
              << ' ' << res.residual << ' ' << 1e3 * res.seconds << ' ' << res.T_world_cam.translation().transpose()
              << " \"" << res.status << "\"\n";
      }
    }
  }
  const auto ref = eval::timed_poses(std::span<const StampedPose>(seq.groundtruth));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Run& r = runs[k];
    double ate = -1, scale = 0, length = 0;
    std::size_t pairs = 0;
    if (r.estimate.size() >= 3) {
      try {
        const auto est = eval::timed_poses(std::span<const StampedPose>(r.estimate));
        eval::PosePairs pp = eval::associate_by_time(ref, est, {0.02});
        for (std::size_t j = 1; j < pp.size(); ++j) {
          length += (pp.ref[j].translation() - pp.ref[j - 1].translation()).norm();
        }
        const eval::AlignmentResult a = eval::align(pp, eval::Alignment::sim3);
        ate = eval::compute_ate(pp).translation.rmse;
        scale = a.scale;
        pairs = pp.size();
      } catch (const Error& e) {
        std::fprintf(stderr, "  %s: evaluation failed: %s\n", methods[k].c_str(), e.what());
      }
    }
    std::printf("| %-24s | %-6s | %5zu | %5.1f %% | %8.3f | %6.2f | %6.1f | %6.1f | %4d | %3d |\n", seq.name.c_str(),
                methods[k].c_str(), seq.times.size(), 100.0 * r.tracked / static_cast<double>(seq.times.size()), ate,
                length, percentile(r.ms, 0.5), percentile(r.ms, 0.95), r.keyframes, r.losses);
    std::fflush(stdout);
    (void)scale;
    (void)pairs;
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  std::vector<std::string> methods{"direct", "orb"};
  std::vector<std::string> sequences;
  std::string csv_dir;
  bool gyro = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::stod(argv[++i]);
    } else if (a == "--methods" && i + 1 < argc) {
      methods.clear();
      std::stringstream ss(argv[++i]);
      for (std::string m; std::getline(ss, m, ',');) {
        methods.push_back(m);
      }
    } else if (a == "--csv-dir" && i + 1 < argc) {
      csv_dir = argv[++i];
      std::filesystem::create_directories(csv_dir);
    } else if (a == "--gyro") {
      gyro = true;
    } else {
      sequences.push_back(a);
    }
  }
  if (sequences.empty()) {
    sequences = {"/work/simdata/office_zigzag", "/work/simdata/office_circle",
                 std::string(FEDNAV_SHARED_DATA_DIR) + "/vision/tum_fr3_teddy_first200"};
  }
  std::printf("bench_vo: first %.0f s of each sequence; ATE RMSE after Sim(3) alignment over the tracked frames\n\n",
              seconds);
  std::printf(
      "| sequence                 | method | frames | tracked | ATE m    | path m | ms med | ms p95 | KFs  | lost |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& dir : sequences) {
    try {
      std::shared_ptr<io::Dataset> keep;
      const Sequence seq =
          std::filesystem::exists(dir + "/frames.txt") ? open_tum(dir, seconds) : open_fednav(dir, seconds, gyro, keep);
      run_sequence(seq, methods, csv_dir);
    } catch (const std::exception& e) {
      std::printf("| %s | skipped: %s |\n", dir.c_str(), e.what());
    }
  }
  return 0;
}
