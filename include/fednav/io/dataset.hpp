#pragma once
/// @file
/// Reading a dataset folder (docs/design.md, "File formats"): the fednav layout
/// (`sensors.yaml`, `imu0/`, `mag0/`, `cam0/`, `lidar0/`, `groundtruth/`) or a EuRoC MAV recording
/// (`mav0/` — or the folder itself — with `imu0/`, `cam0/`, `state_groundtruth_estimate0/`, each
/// with its `sensor.yaml`), read unchanged. Sensors a folder lacks are simply absent.
///
/// IMU, magnetometer and ground truth are small and loaded at once; images and scans are only
/// listed and loaded on demand (`load_camera_frame`, `load_lidar_scan`, or through `DatasetStream`).
/// Files a list names but that are missing are left out of the index and reported in `notes()`.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset_csv.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace fednav::io {

/// Which layout a folder was read as.
enum class DatasetLayout { fednav, euroc };

/// One item of the time-ordered measurement stream.
using Measurement = std::variant<ImuSample, LidarScan, CameraFrame>;

class DatasetStream;

/// An opened dataset folder.
class Dataset {
 public:
  /// Opens `dir`; throws FileError when it is neither layout or a file in it is malformed.
  [[nodiscard]] static Dataset open(const std::string& dir);

  [[nodiscard]] const std::string& root() const { return root_; }
  [[nodiscard]] DatasetLayout layout() const { return layout_; }
  [[nodiscard]] const SensorsInfo& sensors() const { return sensors_; }
  [[nodiscard]] const std::vector<ImuSample>& imu() const { return imu_; }
  [[nodiscard]] const std::vector<MagnetometerSample>& magnetometer() const { return mag_; }
  /// Ground truth of the body (IMU) frame in the world frame; empty when the folder has none.
  [[nodiscard]] const std::vector<NavState>& groundtruth() const { return groundtruth_; }
  /// Images present on disk, in time order (absolute paths in `filename`).
  [[nodiscard]] const std::vector<FileEntry>& camera_index() const { return camera_; }
  /// Scans present on disk, in time order (absolute paths in `filename`).
  [[nodiscard]] const std::vector<FileEntry>& lidar_index() const { return lidar_; }
  /// Remarks about the folder (missing files, absent sensors), one line each.
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }

  /// Loads image i of camera_index() as 8-bit grey.
  [[nodiscard]] CameraFrame load_camera_frame(std::size_t i) const;
  /// Loads scan i of lidar_index().
  [[nodiscard]] LidarScan load_lidar_scan(std::size_t i) const;

  /// All measurements in time order (IMU before LiDAR before camera at equal times).
  [[nodiscard]] DatasetStream stream() const;

 private:
  void open_fednav();
  void open_euroc(const std::string& mav0);
  void index_files(const std::string& folder, std::vector<FileEntry>& out);

  std::string root_;
  DatasetLayout layout_ = DatasetLayout::fednav;
  SensorsInfo sensors_;
  std::vector<ImuSample> imu_;
  std::vector<MagnetometerSample> mag_;
  std::vector<NavState> groundtruth_;
  std::vector<FileEntry> camera_;
  std::vector<FileEntry> lidar_;
  std::vector<std::string> notes_;
};

/// A forward pass over a dataset's measurements, merged by time; images and scans are read when
/// they are reached. The dataset must outlive the stream.
class DatasetStream {
 public:
  explicit DatasetStream(const Dataset& dataset) : dataset_(&dataset) {}
  /// The next measurement, or nothing at the end.
  [[nodiscard]] std::optional<Measurement> next();

 private:
  const Dataset* dataset_;
  std::size_t imu_ = 0, lidar_ = 0, camera_ = 0;
};

}  // namespace fednav::io
