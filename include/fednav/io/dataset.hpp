#pragma once
/// @file
/// Reading a recording folder as one dataset (docs/design.md, "File formats"; every
/// layout, its fields, time base and body frame are described in docs/io.md):
/// - fednav (`sensors.yaml`, `imu0/`, `mag0/`, `cam0/`, `lidar0/`, `groundtruth/`);
/// - EuRoC MAV (`mav0/` — or the folder itself — with `imu0/`, `cam0/`,
///   `state_groundtruth_estimate0/`, each with its `sensor.yaml`), with or without the IMU;
/// - KITTI odometry sequence (`velodyne/`, `image_0/`, `times.txt`, `calib.txt`, `poses.txt`);
/// - KITTI raw drive (`oxts/`, `velodyne_points/`, `image_00/`, `calib_*.txt` here or one up);
/// - TUM RGB-D (`rgb.txt`, `rgb/`, `groundtruth.txt`) and TUM monoVO (`times.txt`, `camera.txt`,
///   `images/`);
/// - a folder of PCD scans with a times file (`scans/*.pcd`, `times.txt`, `optimized_poses.txt`);
/// - a ROS 1 bag (`*.bag`; when fednav is built with Debian's ROS 1 libraries, rosbag_supported()):
///   topics found by message type or named in DatasetOptions::topics.
/// Any subset of a layout's sensors loads; sensors a folder lacks are simply absent (SensorsInfo's
/// optionals) and named in `notes()`.
///
/// The IMU, magnetometer, ground truth, odometry, GNSS fixes and IMU orientation are series
/// (sample_series.hpp): from the CSV files of the fednav and EuRoC layouts and from a bag's topics
/// they are checked at open and then read from the file at each pass, so a run over a long
/// recording holds a few samples of them, not the recording; the other layouts (KITTI, TUM, PCD
/// folders: one file per sample, or short logs) hold them in memory. Images and scans are only
/// listed (for a bag: by their position in the bag) and loaded on demand (`load_camera_frame`,
/// `load_lidar_scan`, or through `DatasetStream`). Files a list names but that are missing are left
/// out of the index and reported in `notes()`.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset_csv.hpp>
#include <fednav/io/odometry_gnss.hpp>
#include <fednav/io/sample_series.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace fednav::io {

/// Which layout a folder was read as.
enum class DatasetLayout { fednav, euroc, kitti_odometry, kitti_raw, tum_rgbd, tum_mono, pcd_folder, rosbag };

/// Name of a layout ("fednav", "euroc", "kitti-odometry", "kitti-raw", "tum-rgbd", "tum-mono",
/// "pcd-folder", "rosbag").
[[nodiscard]] const char* to_string(DatasetLayout layout);

/// The file format of the scans in a dataset's LiDAR index.
enum class ScanFormat {
  fednav_bin,  ///< float32 x y z intensity ring t (lidar_bin.hpp)
  kitti_bin,   ///< float32 x y z reflectance; ring and per-point time absent (stored as 0)
  pcd,         ///< PCD, any DATA kind; intensity, ring and t/time fields used when present
  rosbag,      ///< sensor_msgs/PointCloud2 messages in a ROS 1 bag (docs/io.md "ROS 1 bags")
};

/// The topics of a ROS 1 bag to read, one per role. An empty name means "find it by message type":
/// the first topic in name order of an accepted type (notes() says when there was a choice). A
/// named topic must exist and have an accepted type (FileError otherwise).
struct RosbagTopics {
  std::string imu;          ///< sensor_msgs/Imu
  std::string lidar;        ///< sensor_msgs/PointCloud2
  std::string camera;       ///< sensor_msgs/Image or sensor_msgs/CompressedImage
  std::string camera_info;  ///< sensor_msgs/CameraInfo (intrinsics of the camera)
  std::string odometry;     ///< nav_msgs/Odometry (wheel odometry)
  /// geometry_msgs/PoseStamped, geometry_msgs/TransformStamped, or nav_msgs/Odometry. By type only
  /// the first two are taken, and an Odometry topic whose name contains `ground_truth` or
  /// `groundtruth`; any other Odometry topic is odometry.
  std::string groundtruth;
  std::string gnss;  ///< sensor_msgs/NavSatFix
};

/// How to open a dataset; the defaults read everything a recording has.
struct DatasetOptions {
  RosbagTopics topics;  ///< ROS bags only; ignored for folders
  /// ROS bags only: a sensors.yaml (sensors_yaml.hpp) read instead of one beside the bag, for the
  /// mountings /tf_static does not give. Empty: the one beside the bag, if any.
  std::string sensors_file;
  /// ROS bags only: bytes up to which each small topic's samples (IMU, its orientation, odometry,
  /// ground truth, GNSS) are held in memory after open; a topic with more is read from the bag
  /// again at each pass, which decompresses its chunks again (docs/io.md, "ROS 1 bags"). 4 MiB:
  /// 6 minutes of 200 Hz IMU.
  std::size_t bag_held_bytes = std::size_t{4} << 20;
};

/// True when fednav was built with ROS 1 bag support (cmake/FednavDependencies.cmake).
[[nodiscard]] bool rosbag_supported();

/// One item of the time-ordered measurement stream.
using Measurement = std::variant<ImuSample, LidarScan, CameraFrame>;

class DatasetStream;

namespace detail {
/// Where the scans and images of a bag are, and the open bag they are read from (src/io/rosbag_*.cpp).
struct BagSource;

/// What a layout reader (src/io/*_dataset.cpp, kitti_*.cpp, tum_*.cpp, pcd_folder.cpp) fills in.
struct DatasetContents {
  DatasetLayout layout = DatasetLayout::fednav;
  SensorsInfo sensors;
  SampleSeries<ImuSample> imu;
  SampleSeries<MagnetometerSample> mag;
  SampleSeries<NavState> groundtruth;
  SampleSeries<OdometrySample> odometry;
  SampleSeries<GnssFix> gnss;
  SampleSeries<ImuOrientation> imu_orientation;
  std::vector<FileEntry> camera;
  std::vector<FileEntry> lidar;
  ScanFormat lidar_format = ScanFormat::fednav_bin;
  std::vector<std::string> notes;
  /// Set for a bag: camera and lidar entries are messages in it, not files.
  std::shared_ptr<BagSource> bag;
};
}  // namespace detail

/// An opened dataset folder.
class Dataset {
 public:
  /// Opens `path`: a folder, recognising its layout by the files in it, or a ROS 1 bag (a file
  /// ending in `.bag`). Throws FileError (ParseError for a bad line) naming the file when it is no
  /// known layout or a file in it is malformed or inconsistent (counts that do not match, times
  /// that do not increase, missing calibration); for a bag also naming the topic.
  [[nodiscard]] static Dataset open(const std::string& path, const DatasetOptions& options = {});

  [[nodiscard]] const std::string& root() const { return root_; }
  [[nodiscard]] DatasetLayout layout() const { return c_.layout; }
  /// The sensors present, each with T_body_sensor into the layout's body frame (docs/io.md).
  [[nodiscard]] const SensorsInfo& sensors() const { return c_.sensors; }
  /// The IMU samples, as a series to walk (`reader()`) or to ask its size and span.
  [[nodiscard]] const SampleSeries<ImuSample>& imu_series() const { return c_.imu; }
  [[nodiscard]] const SampleSeries<MagnetometerSample>& magnetometer_series() const { return c_.mag; }
  /// Ground truth of the body frame in the world frame; empty when the folder has none.
  [[nodiscard]] const SampleSeries<NavState>& groundtruth_series() const { return c_.groundtruth; }
  /// The same series whole in memory (read from the file on the first call, then held: for tools
  /// and tests; `fednav run` walks the series instead).
  [[nodiscard]] const std::vector<ImuSample>& imu() const { return c_.imu.all(); }
  [[nodiscard]] const std::vector<MagnetometerSample>& magnetometer() const { return c_.mag.all(); }
  [[nodiscard]] const std::vector<NavState>& groundtruth() const { return c_.groundtruth.all(); }
  /// Odometry messages (wheel odometry of a bag's nav_msgs/Odometry topic), in time order; empty
  /// when the dataset has none. Not part of stream().
  [[nodiscard]] const SampleSeries<OdometrySample>& odometry_series() const { return c_.odometry; }
  /// Satellite fixes (a bag's sensor_msgs/NavSatFix topic), in time order; empty when none. Not
  /// part of stream().
  [[nodiscard]] const SampleSeries<GnssFix>& gnss_series() const { return c_.gnss; }
  /// The IMU's own orientation (a bag's sensor_msgs/Imu messages that carry one: orientation
  /// covariance[0] ≠ −1 and a non-zero quaternion), in time order; empty when none. Not part of
  /// stream().
  [[nodiscard]] const SampleSeries<ImuOrientation>& imu_orientation_series() const { return c_.imu_orientation; }
  /// The same series whole in memory (as imu()).
  [[nodiscard]] const std::vector<OdometrySample>& odometry() const { return c_.odometry.all(); }
  [[nodiscard]] const std::vector<GnssFix>& gnss() const { return c_.gnss.all(); }
  [[nodiscard]] const std::vector<ImuOrientation>& imu_orientation() const { return c_.imu_orientation.all(); }
  /// Images present on disk, in time order (absolute paths in `filename`; for a bag, the bag's
  /// path and the topic, `X.bag:/topic`).
  [[nodiscard]] const std::vector<FileEntry>& camera_index() const { return c_.camera; }
  /// Scans present on disk, in time order (absolute paths in `filename`; for a bag `X.bag:/topic`).
  [[nodiscard]] const std::vector<FileEntry>& lidar_index() const { return c_.lidar; }
  /// The format of every file in lidar_index().
  [[nodiscard]] ScanFormat lidar_format() const { return c_.lidar_format; }
  /// Remarks about the folder (missing files, absent sensors, fields not carried), one line each.
  [[nodiscard]] const std::vector<std::string>& notes() const { return c_.notes; }

  /// Loads image i of camera_index() as 8-bit grey.
  [[nodiscard]] CameraFrame load_camera_frame(std::size_t i) const;
  /// Loads scan i of lidar_index() (non-finite points dropped).
  [[nodiscard]] LidarScan load_lidar_scan(std::size_t i) const;

  /// All measurements in time order (IMU before LiDAR before camera at equal times).
  [[nodiscard]] DatasetStream stream() const;

 private:
  std::string root_;
  detail::DatasetContents c_;
};

/// A forward pass over a dataset's measurements, merged by time; images and scans are read when
/// they are reached. The dataset must outlive the stream.
class DatasetStream {
 public:
  explicit DatasetStream(const Dataset& dataset);
  /// The next measurement, or nothing at the end.
  [[nodiscard]] std::optional<Measurement> next();

 private:
  const Dataset* dataset_;
  std::unique_ptr<SampleReader<ImuSample>> imu_reader_;
  std::optional<ImuSample> imu_;  // the next IMU sample, read ahead
  std::size_t lidar_ = 0, camera_ = 0;
};

}  // namespace fednav::io
