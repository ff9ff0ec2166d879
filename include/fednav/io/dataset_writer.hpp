#pragma once
/// @file
/// Writing a dataset folder in the fednav layout (docs/design.md): images and scans are
/// written as they arrive (`cam0/data/<ns>.png`, `lidar0/data/<ns>.bin`), the CSV files and
/// `sensors.yaml` by `finish()`. Only sensors present in the SensorsInfo get a folder.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset_csv.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include <string>
#include <vector>

namespace fednav::io {

/// Streams one dataset to disk.
class DatasetWriter {
 public:
  /// Creates `dir` (and the sensor folders); throws FileError when it cannot.
  DatasetWriter(std::string dir, SensorsInfo sensors);

  void add_imu(const ImuSample& sample) { imu_.push_back(sample); }
  void add_magnetometer(const MagnetometerSample& sample) { mag_.push_back(sample); }
  /// Writes the image now (PNG, 8-bit grey).
  void add_camera_frame(const CameraFrame& frame);
  /// Writes the scan now (fednav .bin).
  void add_lidar_scan(const LidarScan& scan);
  void add_groundtruth(const NavState& state) { groundtruth_.push_back(state); }

  /// Writes sensors.yaml and every CSV. Call once, at the end.
  void finish();

  [[nodiscard]] std::size_t imu_count() const { return imu_.size(); }
  [[nodiscard]] std::size_t magnetometer_count() const { return mag_.size(); }
  [[nodiscard]] std::size_t camera_count() const { return camera_.size(); }
  [[nodiscard]] std::size_t lidar_count() const { return lidar_.size(); }

 private:
  std::string dir_;
  SensorsInfo sensors_;
  std::vector<ImuSample> imu_;
  std::vector<MagnetometerSample> mag_;
  std::vector<NavState> groundtruth_;
  std::vector<FileEntry> camera_;
  std::vector<FileEntry> lidar_;
};

}  // namespace fednav::io
