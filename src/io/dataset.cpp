#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/lidar_bin.hpp>

#include "io/dataset_readers.hpp"
#include "io/rosbag_reader.hpp"

#include <filesystem>
#include <limits>
#include <utility>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

bool is_file(const fs::path& p) { return fs::is_regular_file(p); }
bool is_dir(const fs::path& p) { return fs::is_directory(p); }

bool looks_like_euroc(const fs::path& root) {
  return is_file(root / "imu0" / "sensor.yaml") || is_file(root / "cam0" / "sensor.yaml");
}

bool looks_like_kitti_odometry(const fs::path& root) {
  return (is_dir(root / "velodyne") || is_dir(root / "image_0")) &&
         (is_file(root / "times.txt") || is_file(root / "calib.txt"));
}

bool looks_like_kitti_raw(const fs::path& root) {
  return is_dir(root / "oxts" / "data") || is_dir(root / "velodyne_points" / "data") ||
         is_dir(root / "image_00" / "data");
}

bool looks_like_tum_mono(const fs::path& root) { return is_file(root / "camera.txt") && is_file(root / "times.txt"); }

bool looks_like_pcd_folder(const fs::path& root) {
  if (!is_file(root / "times.txt")) return false;
  for (const fs::path& dir : {root / "scans", root}) {
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
      if (it->path().extension() == ".pcd") return true;
    }
  }
  return false;
}

// The layouts are told apart by their marker files; the order matters only where markers could
// overlap (a TUM RGB-D folder may carry a sensors.yaml for its camera).
detail::DatasetContents read_layout(const fs::path& root, const std::string& dir) {
  if (is_file(root / "rgb.txt")) return detail::read_tum_rgbd(root.string());
  if (is_file(root / "sensors.yaml")) return detail::read_fednav_folder(root.string());
  if (is_dir(root / "mav0")) return detail::read_euroc_folder((root / "mav0").string());
  if (looks_like_euroc(root)) return detail::read_euroc_folder(root.string());
  if (looks_like_kitti_odometry(root)) return detail::read_kitti_odometry(root.string());
  if (looks_like_kitti_raw(root)) return detail::read_kitti_raw(root.string());
  if (looks_like_tum_mono(root)) return detail::read_tum_mono(root.string());
  if (looks_like_pcd_folder(root)) return detail::read_pcd_folder(root.string());
  throw FileError(dir,
                  "not a dataset: none of sensors.yaml (fednav), mav0/ or */sensor.yaml (EuRoC), velodyne/ or "
                  "image_0/ with times.txt (KITTI odometry), oxts/ velodyne_points/ image_00/ (KITTI raw), rgb.txt "
                  "(TUM RGB-D), camera.txt with times.txt (TUM mono), *.pcd with times.txt (PCD folder)");
}

std::vector<LidarPoint> lidar_points(const cloud::PointCloud& cloud) {
  std::vector<LidarPoint> points(cloud.size());
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    LidarPoint& p = points[k];
    p.x = static_cast<float>(cloud.points[k].x());
    p.y = static_cast<float>(cloud.points[k].y());
    p.z = static_cast<float>(cloud.points[k].z());
    if (cloud.has_intensity()) p.intensity = cloud.intensities[k];
    if (cloud.has_ring()) p.ring = cloud.rings[k];
    if (cloud.has_time()) p.time_offset = cloud.times[k];
  }
  return points;
}

}  // namespace

const char* to_string(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::fednav:
      return "fednav";
    case DatasetLayout::euroc:
      return "euroc";
    case DatasetLayout::kitti_odometry:
      return "kitti-odometry";
    case DatasetLayout::kitti_raw:
      return "kitti-raw";
    case DatasetLayout::tum_rgbd:
      return "tum-rgbd";
    case DatasetLayout::tum_mono:
      return "tum-mono";
    case DatasetLayout::pcd_folder:
      return "pcd-folder";
    case DatasetLayout::rosbag:
      return "rosbag";
  }
  return "unknown";
}

bool rosbag_supported() { return FEDNAV_HAVE_ROSBAG != 0; }

Dataset Dataset::open(const std::string& path, const DatasetOptions& options) {
  const bool bag = fs::path(path).extension() == ".bag";
  if (bag && !fs::is_regular_file(path)) throw FileError(path, "no such bag file");
  if (!bag && !fs::is_directory(path)) throw FileError(path, "not a folder (nor a ROS 1 bag, *.bag)");
  Dataset d;
  d.root_ = fs::absolute(path).lexically_normal().string();
  if (d.root_.size() > 1 && d.root_.back() == '/') d.root_.pop_back();
  if (bag) {
#if FEDNAV_HAVE_ROSBAG
    d.c_ = detail::read_rosbag(d.root_, options);
#else
    (void)options;
    throw FileError(path,
                    "fednav was built without ROS 1 bag support (scripts/install_deps.sh installs the ROS 1 "
                    "libraries; cmake/FednavDependencies.cmake finds them)");
#endif
  } else {
    d.c_ = read_layout(fs::path(d.root_), path);
  }
  return d;
}

CameraFrame Dataset::load_camera_frame(std::size_t i) const {
  if (i >= c_.camera.size()) throw Error(root_ + ": camera frame " + std::to_string(i) + " out of range");
#if FEDNAV_HAVE_ROSBAG
  if (c_.bag) return detail::load_bag_frame(*c_.bag, i);
#endif
  Image8 image = read_png_grey(c_.camera[i].filename);
  CameraFrame frame;
  frame.time = c_.camera[i].time;
  frame.width = image.width;
  frame.height = image.height;
  frame.pixels = std::move(image.pixels);
  frame.exposure = c_.camera[i].exposure;
  return frame;
}

LidarScan Dataset::load_lidar_scan(std::size_t i) const {
  if (i >= c_.lidar.size()) throw Error(root_ + ": LiDAR scan " + std::to_string(i) + " out of range");
  const FileEntry& e = c_.lidar[i];
  switch (c_.lidar_format) {
    case ScanFormat::fednav_bin:
      return LidarScan{e.time, read_lidar_bin(e.filename)};
    case ScanFormat::kitti_bin:
      return LidarScan{e.time, lidar_points(read_cloud(e.filename, CloudFormat::kitti_bin))};
    case ScanFormat::pcd:
      return LidarScan{e.time, lidar_points(read_cloud(e.filename, CloudFormat::pcd))};
    case ScanFormat::rosbag:
#if FEDNAV_HAVE_ROSBAG
      if (c_.bag) return detail::load_bag_scan(*c_.bag, i);
#endif
      break;
  }
  throw Error(root_ + ": unknown scan format");
}

DatasetStream Dataset::stream() const { return DatasetStream(*this); }

DatasetStream::DatasetStream(const Dataset& dataset)
    : dataset_(&dataset), imu_reader_(dataset.imu_series().reader()), imu_(imu_reader_->next()) {}

std::optional<Measurement> DatasetStream::next() {
  constexpr double kEnd = std::numeric_limits<double>::infinity();
  const Dataset& d = *dataset_;
  const double t_imu = imu_ ? imu_->time : kEnd;
  const double t_lidar = lidar_ < d.lidar_index().size() ? d.lidar_index()[lidar_].time : kEnd;
  const double t_camera = camera_ < d.camera_index().size() ? d.camera_index()[camera_].time : kEnd;
  if (t_imu == kEnd && t_lidar == kEnd && t_camera == kEnd) return std::nullopt;
  if (t_imu <= t_lidar && t_imu <= t_camera) return std::exchange(imu_, imu_reader_->next());
  if (t_lidar <= t_camera) return d.load_lidar_scan(lidar_++);
  return d.load_camera_frame(camera_++);
}

}  // namespace fednav::io
