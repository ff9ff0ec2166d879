// A KITTI odometry sequence folder (devkit readme of the odometry benchmark): velodyne/NNNNNN.bin,
// image_0/NNNNNN.png, times.txt (s since the sequence start, one line per frame), calib.txt (P0..P3
// rectified projections, Tr = T_cam0_velo) and optionally poses.txt (T_cam0(0)_cam0(i) per frame).
//
// Body frame: cam0 (the rectified left grey camera), so that poses.txt is the body's ground truth
// unchanged and the estimate compares with the benchmark's poses directly. T_body_lidar = Tr. A
// folder with scans and no calib.txt cannot relate the scans to cam0: its body is the velodyne,
// and poses.txt is then left out (with a note).
#include <fednav/core/error.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "io/dataset_readers.hpp"
#include "io/kitti_calib.hpp"

#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace fednav::io::detail {
namespace {

/// The figures of the Velodyne HDL-64E of the KITTI car (its data sheet).
LidarInfo hdl64e(double rate_hz, const SE3& T_body_lidar) {
  LidarInfo l;
  l.rate_hz = rate_hz;
  l.T_body_sensor = T_body_lidar;
  l.beams = 64;
  l.elevation_min_deg = -24.9;
  l.elevation_max_deg = 2.0;
  l.azimuth_step_deg = 0.09;
  l.min_range = 0.9;
  l.max_range = 120.0;
  l.range_noise_sigma = 0.02;
  return l;
}

std::vector<NumberedFile> frames_in(const fs::path& dir, const char* extension, std::vector<std::string>& notes) {
  if (!fs::is_directory(dir)) return {};
  std::size_t ignored = 0;
  std::vector<NumberedFile> files = list_numbered_files(dir.string(), extension, ignored);
  if (ignored > 0) {
    notes.push_back(dir.string() + ": " + std::to_string(ignored) + " files not named NNNNNN" + extension +
                    " are ignored");
  }
  return files;
}

void add_scans(const fs::path& root, const std::vector<Time>& times, const std::optional<KittiCalib>& calib,
               DatasetContents& c) {
  const std::vector<NumberedFile> files = frames_in(root / "velodyne", ".bin", c.notes);
  if (files.empty()) {
    c.notes.push_back(root.string() + ": no velodyne/NNNNNN.bin: no LiDAR");
    return;
  }
  c.lidar =
      pair_files_with_times(files, times, (root / "times.txt").string(), (root / "velodyne").string(), true, c.notes);
  c.lidar_format = ScanFormat::kitti_bin;
  SE3 T_body_lidar;  // identity: without calib.txt the body is the velodyne
  if (calib) {
    T_body_lidar = calib->transform_3x4("Tr");
  } else {
    c.notes.push_back(root.string() + ": no calib.txt: the body frame is the velodyne");
  }
  c.sensors.lidar = hdl64e(median_rate_hz(c.lidar, 10.0), T_body_lidar);
  c.notes.push_back(root.string() +
                    ": KITTI scans carry no ring or per-point time (stored as 0); the scan time is "
                    "times.txt's, when the laser faces forward, not the sweep's start");
}

void add_images(const fs::path& root, const std::vector<Time>& times, const std::optional<KittiCalib>& calib,
                DatasetContents& c) {
  const std::vector<NumberedFile> files = frames_in(root / "image_0", ".png", c.notes);
  if (files.empty()) {
    c.notes.push_back(root.string() + ": no image_0/NNNNNN.png: no camera");
    return;
  }
  if (!calib) throw FileError((root / "calib.txt").string(), "missing: image_0/ needs its intrinsics P0");
  c.camera =
      pair_files_with_times(files, times, (root / "times.txt").string(), (root / "image_0").string(), true, c.notes);
  const std::vector<double> P0 = calib->numbers("P0", 12);
  if (P0[3] != 0.0 || P0[7] != 0.0 || P0[11] != 0.0) {
    throw FileError(calib->path(), "P0 has a non-zero 4th column: image_0 is not the reference camera");
  }
  CameraInfo cam;
  cam.fx = P0[0];
  cam.fy = P0[5];
  cam.cx = P0[2];
  cam.cy = P0[6];
  png_size(c.camera.front().filename, cam.width, cam.height);
  cam.rate_hz = median_rate_hz(c.camera, 10.0);
  c.sensors.camera = cam;  // rectified images: no distortion; T_body_sensor = identity (body = cam0)
}

void add_poses(const fs::path& root, const std::vector<Time>& times, bool body_is_cam0, DatasetContents& c) {
  const fs::path path = root / "poses.txt";
  if (!fs::exists(path)) {
    c.notes.push_back(root.string() + ": no poses.txt: no ground truth");
    return;
  }
  const auto matrices = read_kitti_matrices(path.string());
  if (matrices.size() != times.size()) {
    throw FileError(path.string(), "has " + std::to_string(matrices.size()) + " poses but times.txt has " +
                                       std::to_string(times.size()) + " times: the counts must match");
  }
  if (!body_is_cam0) {
    c.notes.push_back(path.string() +
                      ": poses of cam0 cannot be related to the velodyne without calib.txt's Tr: "
                      "no ground truth");
    return;
  }
  c.groundtruth = SampleSeries(states_from_pose_rows(times, matrices));
}

}  // namespace

DatasetContents read_kitti_odometry(const std::string& root_dir) {
  const fs::path root(root_dir);
  DatasetContents c;
  c.layout = DatasetLayout::kitti_odometry;
  const fs::path times_path = root / "times.txt";
  if (!fs::exists(times_path)) throw FileError(times_path.string(), "missing: every frame needs its time");
  const std::vector<Time> times = read_times(times_path.string());
  std::optional<KittiCalib> calib;
  if (fs::exists(root / "calib.txt")) calib = KittiCalib::read((root / "calib.txt").string());
  add_scans(root, times, calib, c);
  add_images(root, times, calib, c);
  if (!c.sensors.lidar && !c.sensors.camera) {
    throw FileError(root_dir, "KITTI odometry folder without scans (velodyne/) or images (image_0/)");
  }
  add_poses(root, times, calib.has_value(), c);
  c.notes.push_back(root_dir + ": no IMU in a KITTI odometry sequence");
  return c;
}

}  // namespace fednav::io::detail
