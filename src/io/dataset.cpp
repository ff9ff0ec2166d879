#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/lidar_bin.hpp>

#include <filesystem>
#include <limits>

namespace fs = std::filesystem;

namespace fednav::io {

Dataset Dataset::open(const std::string& dir) {
  if (!fs::is_directory(dir)) throw FileError(dir, "not a folder");
  Dataset d;
  d.root_ = fs::absolute(dir).lexically_normal().string();
  const fs::path root(d.root_);
  if (fs::exists(root / "sensors.yaml")) {
    d.open_fednav();
  } else if (fs::is_directory(root / "mav0")) {
    d.open_euroc((root / "mav0").string());
  } else if (fs::exists(root / "imu0" / "sensor.yaml") || fs::exists(root / "cam0" / "sensor.yaml")) {
    d.open_euroc(d.root_);
  } else {
    throw FileError(dir, "not a dataset: no sensors.yaml (fednav layout) and no mav0/ or */sensor.yaml (EuRoC layout)");
  }
  return d;
}

void Dataset::index_files(const std::string& folder, std::vector<FileEntry>& out) {
  const fs::path list = fs::path(folder) / "data.csv";
  std::size_t missing = 0;
  std::string first_missing;
  for (FileEntry& e : read_file_list_csv(list.string())) {
    const fs::path file = fs::path(folder) / "data" / e.filename;
    if (!fs::exists(file)) {
      if (missing++ == 0) first_missing = file.string();
      continue;
    }
    out.push_back({e.time, file.string()});
  }
  if (missing > 0) {
    notes_.push_back(list.string() + ": " + std::to_string(missing) + " listed files are missing (first: " +
                     first_missing + "); they are skipped");
  }
}

void Dataset::open_fednav() {
  layout_ = DatasetLayout::fednav;
  const fs::path root(root_);
  sensors_ = read_sensors_yaml((root / "sensors.yaml").string());
  if (fs::exists(root / "imu0" / "data.csv")) {
    imu_ = read_imu_csv((root / "imu0" / "data.csv").string());
  } else {
    notes_.push_back(root_ + ": no imu0/data.csv");
  }
  if (fs::exists(root / "mag0" / "data.csv")) mag_ = read_mag_csv((root / "mag0" / "data.csv").string());
  if (fs::exists(root / "cam0" / "data.csv")) index_files((root / "cam0").string(), camera_);
  if (fs::exists(root / "lidar0" / "data.csv")) index_files((root / "lidar0").string(), lidar_);
  if (fs::exists(root / "groundtruth" / "data.csv")) {
    groundtruth_ = read_groundtruth_csv((root / "groundtruth" / "data.csv").string());
  } else {
    notes_.push_back(root_ + ": no groundtruth/data.csv");
  }
}

void Dataset::open_euroc(const std::string& mav0) {
  layout_ = DatasetLayout::euroc;
  const fs::path m(mav0);
  if (fs::exists(m / "imu0" / "data.csv")) {
    if (fs::exists(m / "imu0" / "sensor.yaml")) sensors_.imu = read_euroc_imu_yaml((m / "imu0" / "sensor.yaml").string());
    else sensors_.imu = ImuInfo{};
    imu_ = read_imu_csv((m / "imu0" / "data.csv").string());
  } else {
    notes_.push_back(mav0 + ": no imu0/data.csv");
  }
  if (fs::exists(m / "cam0" / "data.csv")) {
    if (!fs::exists(m / "cam0" / "sensor.yaml")) throw FileError((m / "cam0").string(), "camera without sensor.yaml");
    sensors_.camera = read_euroc_camera_yaml((m / "cam0" / "sensor.yaml").string());
    index_files((m / "cam0").string(), camera_);
  }
  const fs::path gt = m / "state_groundtruth_estimate0" / "data.csv";
  if (fs::exists(gt)) {
    groundtruth_ = read_groundtruth_csv(gt.string());
  } else {
    notes_.push_back(mav0 + ": no state_groundtruth_estimate0/data.csv");
  }
}

CameraFrame Dataset::load_camera_frame(std::size_t i) const {
  if (i >= camera_.size()) throw Error(root_ + ": camera frame " + std::to_string(i) + " out of range");
  Image8 image = read_png_grey(camera_[i].filename);
  CameraFrame frame;
  frame.time = camera_[i].time;
  frame.width = image.width;
  frame.height = image.height;
  frame.pixels = std::move(image.pixels);
  return frame;
}

LidarScan Dataset::load_lidar_scan(std::size_t i) const {
  if (i >= lidar_.size()) throw Error(root_ + ": LiDAR scan " + std::to_string(i) + " out of range");
  return LidarScan{lidar_[i].time, read_lidar_bin(lidar_[i].filename)};
}

DatasetStream Dataset::stream() const { return DatasetStream(*this); }

std::optional<Measurement> DatasetStream::next() {
  constexpr double kEnd = std::numeric_limits<double>::infinity();
  const Dataset& d = *dataset_;
  const double t_imu = imu_ < d.imu().size() ? d.imu()[imu_].time : kEnd;
  const double t_lidar = lidar_ < d.lidar_index().size() ? d.lidar_index()[lidar_].time : kEnd;
  const double t_camera = camera_ < d.camera_index().size() ? d.camera_index()[camera_].time : kEnd;
  if (t_imu == kEnd && t_lidar == kEnd && t_camera == kEnd) return std::nullopt;
  if (t_imu <= t_lidar && t_imu <= t_camera) return d.imu()[imu_++];
  if (t_lidar <= t_camera) return d.load_lidar_scan(lidar_++);
  return d.load_camera_frame(camera_++);
}

}  // namespace fednav::io
