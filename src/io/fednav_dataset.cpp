// The fednav layout (docs/design.md, "File formats"): sensors.yaml and EuRoC-style
// CSV lists; the body frame is the one sensors.yaml's T_body_sensor entries name.
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/imu_csv.hpp>

#include "io/dataset_readers.hpp"

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io::detail {

DatasetContents read_fednav_folder(const std::string& root_dir) {
  DatasetContents c;
  c.layout = DatasetLayout::fednav;
  c.lidar_format = ScanFormat::fednav_bin;
  const fs::path root(root_dir);
  c.sensors = read_sensors_yaml((root / "sensors.yaml").string());
  if (fs::exists(root / "imu0" / "data.csv")) {
    c.imu = open_imu_csv((root / "imu0" / "data.csv").string());
  } else {
    c.notes.push_back(root_dir + ": no imu0/data.csv");
  }
  if (fs::exists(root / "mag0" / "data.csv")) c.mag = open_mag_csv((root / "mag0" / "data.csv").string());
  if (fs::exists(root / "cam0" / "data.csv")) c.camera = index_listed_files((root / "cam0").string(), c.notes);
  if (fs::exists(root / "lidar0" / "data.csv")) c.lidar = index_listed_files((root / "lidar0").string(), c.notes);
  if (fs::exists(root / "groundtruth" / "data.csv")) {
    c.groundtruth = open_groundtruth_csv((root / "groundtruth" / "data.csv").string());
  } else {
    c.notes.push_back(root_dir + ": no groundtruth/data.csv");
  }
  return c;
}

}  // namespace fednav::io::detail
