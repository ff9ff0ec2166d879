// A folder of PCD scans with a times file (e.g. the keyframes a LiDAR SLAM system saves):
// scans/NNNNNN.pcd (or NNNNNN.pcd in the folder itself), times.txt (one time in s per scan, in
// scan order) and optionally optimized_poses.txt or poses.txt (KITTI 3x4 rows of T_world_body per
// scan) as ground truth. odom_poses.txt (an odometry estimate) is not taken as ground truth.
//
// Body frame: the scans' frame (T_body_lidar = identity).
#include <fednav/core/error.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "io/dataset_readers.hpp"

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io::detail {
namespace {

void add_poses(const fs::path& root, const std::vector<Time>& times, DatasetContents& c) {
  fs::path path;
  for (const char* name : {"optimized_poses.txt", "poses.txt"}) {
    if (path.empty() && fs::exists(root / name)) path = root / name;
  }
  if (fs::exists(root / "odom_poses.txt")) {
    c.notes.push_back((root / "odom_poses.txt").string() + ": an odometry estimate, not read as ground truth");
  }
  if (path.empty()) {
    c.notes.push_back(root.string() + ": no optimized_poses.txt or poses.txt: no ground truth");
    return;
  }
  const auto matrices = read_kitti_matrices(path.string());
  if (matrices.size() != times.size()) {
    throw FileError(path.string(), "has " + std::to_string(matrices.size()) + " poses but times.txt has " +
                                       std::to_string(times.size()) + " times: the counts must match");
  }
  c.groundtruth = SampleSeries(states_from_pose_rows(times, matrices));
}

}  // namespace

DatasetContents read_pcd_folder(const std::string& root_dir) {
  const fs::path root(root_dir);
  DatasetContents c;
  c.layout = DatasetLayout::pcd_folder;
  c.lidar_format = ScanFormat::pcd;
  const fs::path scans = fs::is_directory(root / "scans") ? root / "scans" : root;
  std::size_t ignored = 0;
  const std::vector<NumberedFile> files = list_numbered_files(scans.string(), ".pcd", ignored);
  if (files.empty()) throw FileError(scans.string(), "no scans named NNNNNN.pcd");
  const fs::path times_path = root / "times.txt";
  const std::vector<Time> times = read_times(times_path.string());
  c.lidar = pair_files_with_times(files, times, times_path.string(), scans.string(), true, c.notes);
  LidarInfo lidar;
  lidar.rate_hz = median_rate_hz(times, 10.0);
  c.sensors.lidar = lidar;
  add_poses(root, times, c);
  c.notes.push_back(root_dir +
                    ": LiDAR model unknown: beams, elevations and ranges are LidarInfo's defaults; "
                    "body frame = the scans' frame; no IMU, no camera");
  return c;
}

}  // namespace fednav::io::detail
