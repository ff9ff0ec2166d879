// A KITTI raw drive folder (devkit_raw_data readme), `_sync` (rectified) or `_extract`:
// oxts/data/*.txt + oxts/timestamps.txt (IMU and reference trajectory), velodyne_points/data/*.bin
// + timestamps_start.txt / timestamps_end.txt, image_00/data/*.png + timestamps.txt, and the
// calib_imu_to_velo.txt, calib_velo_to_cam.txt, calib_cam_to_cam.txt of the drive's day, in the
// drive folder or its parent.
//
// Body frame: the OXTS IMU (x forward, y left, z up) when oxts/ is present, else the velodyne when
// its scans are, else the (rectified) camera 00. Ground truth is the OXTS pose (docs/io.md).
#include <fednav/core/error.hpp>

#include "io/dataset_readers.hpp"
#include "io/kitti_calib.hpp"
#include "io/kitti_raw_parts.hpp"

#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace fednav::io::detail {

std::vector<FileEntry> kitti_raw_index(const fs::path& dir, const char* extension, const char* stamps,
                                       DatasetContents& c) {
  std::size_t ignored = 0;
  const std::vector<NumberedFile> files = list_numbered_files((dir / "data").string(), extension, ignored);
  if (ignored > 0) {
    c.notes.push_back((dir / "data").string() + ": " + std::to_string(ignored) + " files not named NNNNNNNNNN" +
                      extension + " are ignored");
  }
  if (files.empty()) return {};
  const fs::path stamp_path = dir / stamps;
  if (!fs::exists(stamp_path)) throw FileError(stamp_path.string(), "missing: the files in data/ need their times");
  const std::vector<Time> times = read_kitti_timestamps(stamp_path.string());
  return pair_files_with_times(files, times, stamp_path.string(), (dir / "data").string(), false, c.notes);
}

std::optional<KittiCalib> kitti_raw_calib(const fs::path& root, const char* name) {
  for (const fs::path& p : {root / name, root.parent_path() / name}) {
    if (fs::exists(p)) return KittiCalib::read(p.string());
  }
  return std::nullopt;
}

const KittiCalib& kitti_raw_require(const std::optional<KittiCalib>& calib, const fs::path& root, const char* name,
                                    const char* why) {
  if (!calib) throw FileError((root / name).string(), std::string("missing (also not in the parent folder): ") + why);
  return *calib;
}

namespace {

enum class Body { imu, velodyne, camera };

void add_oxts(const fs::path& root, DatasetContents& c) {
  const std::vector<FileEntry> files = kitti_raw_index(root / "oxts", ".txt", "timestamps.txt", c);
  if (files.empty()) {
    c.notes.push_back(root.string() + ": no oxts/data/*.txt: no IMU and no ground truth");
    return;
  }
  std::vector<OxtsRecord> records;
  std::vector<Time> times;
  std::vector<ImuSample> samples;
  for (const FileEntry& f : files) {
    records.push_back(read_oxts_file(f.filename));
    times.push_back(f.time);
    samples.push_back(oxts_imu_sample(records.back(), f.time));
  }
  c.imu = SampleSeries(std::move(samples));
  c.groundtruth = SampleSeries(oxts_states(records, times));
  ImuInfo imu;
  imu.rate_hz = median_rate_hz(times, 10.0);
  imu.model = "OXTS RT3003";
  c.sensors.imu = imu;
  c.notes.push_back(root.string() + ": OXTS IMU noise figures are not in the recording (left 0); " +
                    "ground truth is the OXTS GPS/IMU solution");
}

void add_scans(const fs::path& root, Body body, DatasetContents& c) {
  const fs::path dir = root / "velodyne_points";
  const char* stamps = fs::exists(dir / "timestamps_start.txt") ? "timestamps_start.txt" : "timestamps.txt";
  c.lidar = kitti_raw_index(dir, ".bin", stamps, c);
  if (c.lidar.empty()) {
    c.notes.push_back(root.string() + ": no velodyne_points/data/*.bin: no LiDAR");
    return;
  }
  if (std::string(stamps) == "timestamps.txt") {
    c.notes.push_back(dir.string() + ": no timestamps_start.txt: scan times are timestamps.txt's (laser forward)");
  }
  c.lidar_format = ScanFormat::kitti_bin;
  LidarInfo l;
  l.rate_hz = median_rate_hz(c.lidar, 10.0);
  l.beams = 64;
  l.elevation_min_deg = -24.9;
  l.elevation_max_deg = 2.0;
  l.azimuth_step_deg = 0.09;
  l.min_range = 0.9;
  l.max_range = 120.0;
  if (body == Body::imu) {
    const auto calib = kitti_raw_calib(root, "calib_imu_to_velo.txt");
    l.T_body_sensor = kitti_raw_require(calib, root, "calib_imu_to_velo.txt", "the scans need T_velo_imu")
                          .transform_r_t("R", "T")
                          .inverse();
  }
  c.sensors.lidar = l;
  c.notes.push_back(root.string() + ": KITTI scans carry no ring or per-point time (stored as 0)");
}

}  // namespace

DatasetContents read_kitti_raw(const std::string& root_dir) {
  const fs::path root(root_dir);
  DatasetContents c;
  c.layout = DatasetLayout::kitti_raw;
  const bool has_oxts = fs::is_directory(root / "oxts" / "data");
  const bool has_velo = fs::is_directory(root / "velodyne_points" / "data");
  const Body body = has_oxts ? Body::imu : has_velo ? Body::velodyne : Body::camera;
  if (has_oxts) add_oxts(root, c);
  if (has_velo) add_scans(root, body, c);
  if (fs::is_directory(root / "image_00" / "data")) {
    const SE3 T_body_velo = c.sensors.lidar ? c.sensors.lidar->T_body_sensor
                            : body == Body::imu
                                ? kitti_raw_require(kitti_raw_calib(root, "calib_imu_to_velo.txt"), root,
                                                    "calib_imu_to_velo.txt", "the camera needs T_velo_imu")
                                      .transform_r_t("R", "T")
                                      .inverse()
                                : SE3();
    add_kitti_raw_camera(root, body == Body::camera, T_body_velo, c);
  } else {
    c.notes.push_back(root_dir + ": no image_00/data: no camera");
  }
  if (!c.sensors.imu && !c.sensors.lidar && !c.sensors.camera) {
    throw FileError(root_dir, "KITTI raw drive without oxts, scans or images");
  }
  const char* body_name = body == Body::imu ? "the OXTS IMU" : body == Body::velodyne ? "the velodyne" : "camera 00";
  c.notes.push_back(root_dir + ": body frame = " + body_name);
  return c;
}

}  // namespace fednav::io::detail
