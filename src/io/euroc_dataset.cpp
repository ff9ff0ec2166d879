// A EuRoC MAV recording (`mav0/`), read unchanged: body = the IMU frame (`T_BS` of each
// sensor.yaml), ground truth of that frame in the Vicon/Leica world. Every sensor is optional: a
// folder with only `cam0/` opens as a camera-only dataset.
#include <fednav/core/error.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/imu_csv.hpp>

#include "io/dataset_readers.hpp"

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io::detail {

DatasetContents read_euroc_folder(const std::string& mav0) {
  DatasetContents c;
  c.layout = DatasetLayout::euroc;
  const fs::path m(mav0);
  if (fs::exists(m / "imu0" / "data.csv")) {
    if (fs::exists(m / "imu0" / "sensor.yaml")) {
      c.sensors.imu = read_euroc_imu_yaml((m / "imu0" / "sensor.yaml").string());
    } else {
      c.sensors.imu = ImuInfo{};
      c.notes.push_back(mav0 + ": imu0/ has no sensor.yaml: default IMU figures, T_body_sensor = identity");
    }
    c.imu = open_imu_csv((m / "imu0" / "data.csv").string());
  } else {
    c.notes.push_back(mav0 + ": no imu0/data.csv: no IMU");
  }
  if (fs::exists(m / "cam0" / "data.csv")) {
    if (!fs::exists(m / "cam0" / "sensor.yaml")) throw FileError((m / "cam0").string(), "camera without sensor.yaml");
    c.sensors.camera = read_euroc_camera_yaml((m / "cam0" / "sensor.yaml").string());
    c.camera = index_listed_files((m / "cam0").string(), c.notes);
  } else {
    c.notes.push_back(mav0 + ": no cam0/data.csv: no camera");
  }
  const fs::path gt = m / "state_groundtruth_estimate0" / "data.csv";
  if (fs::exists(gt)) {
    c.groundtruth = open_groundtruth_csv(gt.string());
  } else {
    c.notes.push_back(mav0 + ": no state_groundtruth_estimate0/data.csv: no ground truth");
  }
  return c;
}

}  // namespace fednav::io::detail
