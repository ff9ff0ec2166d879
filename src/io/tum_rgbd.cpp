// A TUM RGB-D sequence folder (the benchmark's "file formats" page): rgb.txt (`timestamp filename`,
// s and a path relative to the folder), rgb/*.png (colour, read as grey), groundtruth.txt (TUM
// poses of the colour camera's optical centre in the motion-capture world).
//
// Body frame: the colour camera (T_body_camera = identity). Intrinsics: a camera.yaml (EuRoC
// sensor.yaml keys) or a fednav sensors.yaml (its cam0) beside rgb.txt when present; otherwise the
// published values of the Kinect of freiburg 1, 2 or 3, told by the sequence name in rgb.txt's
// `# file:` comment or in the folder's name (docs/io.md lists them).
#include <fednav/core/error.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "io/dataset_readers.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace fednav::io::detail {
namespace {

/// Parses one `timestamp filename` line; false for a comment or blank line.
bool parse_list_line(const std::string& line, const std::string& path, std::size_t number, FileEntry& out) {
  std::istringstream fields(line);
  std::string time, name, extra;
  if (!(fields >> time) || time[0] == '#') return false;
  if (!(fields >> name) || (fields >> extra)) throw ParseError(path, number, "expected 'timestamp filename'");
  double t = 0.0;
  const auto [ptr, ec] = std::from_chars(time.data(), time.data() + time.size(), t);
  if (ec != std::errc() || ptr != time.data() + time.size() || !std::isfinite(t)) {
    throw ParseError(path, number, "timestamp '" + time + "' is not a number");
  }
  out = {t, name};
  return true;
}

/// The entries of rgb.txt whose files exist (absolute paths); the sequence name of `# file:`.
std::vector<FileEntry> read_image_list(const fs::path& root, const std::string& path, std::string& sequence,
                                       std::vector<std::string>& notes) {
  std::istringstream text(read_text_file(path));
  std::vector<FileEntry> entries;
  std::string line;
  std::size_t number = 0, listed = 0, missing = 0;
  double previous = 0.0;
  while (std::getline(text, line)) {
    ++number;
    if (line.rfind("# file:", 0) == 0) sequence = line;
    FileEntry e;
    if (!parse_list_line(line, path, number, e)) continue;
    if (listed++ > 0 && !(e.time > previous)) throw ParseError(path, number, "timestamp does not increase");
    previous = e.time;
    const fs::path file = root / e.filename;
    if (!fs::exists(file)) {
      ++missing;
      continue;
    }
    entries.push_back({e.time, file.string()});
  }
  if (listed == 0) throw FileError(path, "no images listed");
  if (missing > 0) {
    notes.push_back(path + ": " + std::to_string(missing) + " of " + std::to_string(listed) +
                    " listed images are missing; they are skipped");
  }
  return entries;
}

/// The Kinect colour camera of freiburg 1/2/3 (TUM's page): fr3 images are undistorted by TUM;
/// fr1/fr2 calibrations have a k3 term CameraInfo cannot hold, so the ROS default set TUM suggests
/// (525, 525, 319.5, 239.5, no distortion) is used for them, with a note.
CameraInfo kinect_camera(const std::string& name, const std::string& rgb_list, std::vector<std::string>& notes) {
  CameraInfo cam;
  auto has = [&](const char* a, const char* b) {
    return name.find(a) != std::string::npos || name.find(b) != std::string::npos;
  };
  if (has("freiburg3", "fr3")) {
    cam.fx = 535.4, cam.fy = 539.2, cam.cx = 320.1, cam.cy = 247.6;
  } else if (has("freiburg1", "fr1") || has("freiburg2", "fr2")) {
    cam.fx = 525.0, cam.fy = 525.0, cam.cx = 319.5, cam.cy = 239.5;
    notes.push_back(rgb_list +
                    ": freiburg 1/2 camera: TUM's ROS default intrinsics (525, 525, 319.5, 239.5), "
                    "no distortion; its calibrated model (with k3) needs a camera.yaml");
  } else {
    throw FileError(rgb_list,
                    "cannot tell freiburg 1, 2 or 3 from the '# file:' line or the folder name, and "
                    "there is no camera.yaml or sensors.yaml beside it for the intrinsics");
  }
  cam.rate_hz = 30.0;
  return cam;
}

CameraInfo camera_of(const fs::path& root, const std::string& sequence, std::vector<std::string>& notes) {
  if (fs::exists(root / "camera.yaml")) return read_euroc_camera_yaml((root / "camera.yaml").string());
  if (fs::exists(root / "sensors.yaml")) {
    const SensorsInfo s = read_sensors_yaml((root / "sensors.yaml").string());
    if (!s.camera) throw FileError((root / "sensors.yaml").string(), "no cam0 entry for rgb/");
    return *s.camera;
  }
  return kinect_camera(sequence + " " + root.filename().string(), (root / "rgb.txt").string(), notes);
}

void add_groundtruth(const fs::path& root, DatasetContents& c) {
  const fs::path path = root / "groundtruth.txt";
  if (!fs::exists(path)) {
    c.notes.push_back(root.string() + ": no groundtruth.txt: no ground truth");
    return;
  }
  std::vector<StampedPose> poses = read_tum_poses(path.string(), TimeOrder::non_decreasing);
  std::vector<StampedPose> kept;
  for (const StampedPose& p : poses) {
    if (kept.empty() || p.time > kept.back().time) kept.push_back(p);
  }
  if (kept.size() < poses.size()) {
    c.notes.push_back(path.string() + ": " + std::to_string(poses.size() - kept.size()) +
                      " poses repeat a timestamp; the first of each is kept");
  }
  c.groundtruth = SampleSeries(states_from_poses(kept));
}

}  // namespace

DatasetContents read_tum_rgbd(const std::string& root_dir) {
  const fs::path root(root_dir);
  DatasetContents c;
  c.layout = DatasetLayout::tum_rgbd;
  std::string sequence;
  c.camera = read_image_list(root, (root / "rgb.txt").string(), sequence, c.notes);
  if (c.camera.empty()) throw FileError((root / "rgb.txt").string(), "none of the listed images is present");
  CameraInfo cam = camera_of(root, sequence, c.notes);
  int width = 0, height = 0;
  png_size(c.camera.front().filename, width, height);
  const bool from_file = fs::exists(root / "camera.yaml") || fs::exists(root / "sensors.yaml");
  if (from_file && (width != cam.width || height != cam.height)) {
    throw FileError(c.camera.front().filename, "is " + std::to_string(width) + "x" + std::to_string(height) +
                                                   " but the camera file gives " + std::to_string(cam.width) + "x" +
                                                   std::to_string(cam.height));
  }
  cam.width = width;
  cam.height = height;
  cam.rate_hz = median_rate_hz(c.camera, cam.rate_hz);
  cam.T_body_sensor = SE3();
  c.sensors.camera = cam;
  add_groundtruth(root, c);
  c.notes.push_back(root_dir + ": depth and accelerometer streams are not read; body frame = the colour camera");
  return c;
}

}  // namespace fednav::io::detail
