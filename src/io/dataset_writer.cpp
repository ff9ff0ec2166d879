#include <fednav/core/error.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/lidar_bin.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {
void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw FileError(p.string(), "cannot create folder: " + ec.message());
}
}  // namespace

DatasetWriter::DatasetWriter(std::string dir, SensorsInfo sensors)
    : dir_(std::move(dir)), sensors_(std::move(sensors)) {
  const fs::path root(dir_);
  make_dir(root / "groundtruth");
  if (sensors_.imu) make_dir(root / "imu0");
  if (sensors_.mag) make_dir(root / "mag0");
  if (sensors_.camera) make_dir(root / "cam0" / "data");
  if (sensors_.lidar) make_dir(root / "lidar0" / "data");
}

void DatasetWriter::add_camera_frame(const CameraFrame& frame) {
  if (!sensors_.camera) throw Error(dir_ + ": camera frame added but the dataset has no cam0");
  const std::string name = std::to_string(to_nanoseconds(frame.time)) + ".png";
  write_png((fs::path(dir_) / "cam0" / "data" / name).string(), Image8{frame.width, frame.height, 1, frame.pixels});
  camera_.push_back({frame.time, name});
}

void DatasetWriter::add_lidar_scan(const LidarScan& scan) {
  if (!sensors_.lidar) throw Error(dir_ + ": LiDAR scan added but the dataset has no lidar0");
  const std::string name = std::to_string(to_nanoseconds(scan.time)) + ".bin";
  write_lidar_bin((fs::path(dir_) / "lidar0" / "data" / name).string(), scan.points);
  lidar_.push_back({scan.time, name});
}

void DatasetWriter::finish() {
  const fs::path root(dir_);
  write_sensors_yaml((root / "sensors.yaml").string(), sensors_);
  if (sensors_.imu) write_imu_csv((root / "imu0" / "data.csv").string(), imu_);
  if (sensors_.mag) write_mag_csv((root / "mag0" / "data.csv").string(), mag_);
  if (sensors_.camera) write_file_list_csv((root / "cam0" / "data.csv").string(), camera_);
  if (sensors_.lidar) write_file_list_csv((root / "lidar0" / "data.csv").string(), lidar_);
  write_groundtruth_csv((root / "groundtruth" / "data.csv").string(), groundtruth_);
}

}  // namespace fednav::io
