// A TUM monoVO sequence folder (the dataset's readme, as DSO reads it): times.txt (`id time
// exposure_ms` per frame), camera.txt (line 1 the calibration, line 2 `width height`; lines 3-4,
// DSO's rectification target, are not used: images are given to the pipeline as recorded), images/
// with one PNG per frame id, and when present the photometric calibration: pcalib.txt (the inverse
// response, 256 numbers) and vignette.png (8- or 16-bit, the images' size).
//
// Body frame: the camera. No ground truth (groundtruthSync.txt aligns only the loop's ends).
#include <fednav/core/error.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/text_table.hpp>

#include "io/dataset_readers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace fednav::io::detail {
namespace {

/// Reads the numbers of one camera.txt line after an optional model name.
std::vector<double> line_numbers(const std::string& line, const std::string& path, std::size_t number,
                                 std::string& model) {
  std::istringstream fields(line);
  std::vector<double> values;
  std::string field;
  while (fields >> field) {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (ec == std::errc() && ptr == field.data() + field.size()) {
      values.push_back(v);
    } else if (values.empty() && model.empty()) {
      model = field;
    } else {
      throw ParseError(path, number, "'" + field + "' is not a number");
    }
  }
  return values;
}

/// camera.txt: Pinhole (fx fy cx cy [0]), RadTan (fx fy cx cy k1 k2 p1 p2), or the unnamed 5-number
/// FOV model when its omega is 0; relative values (cx, cy < 1) are scaled by the size and shifted
/// by -0.5 px, as DSO does.
CameraInfo read_camera_txt(const std::string& path) {
  std::istringstream text(read_text_file(path));
  std::string l1, l2;
  std::getline(text, l1);
  std::getline(text, l2);
  std::string model, none;
  std::vector<double> p = line_numbers(l1, path, 1, model);
  const std::vector<double> size = line_numbers(l2, path, 2, none);
  if (size.size() != 2 || !none.empty() || size[0] < 1 || size[1] < 1)
    throw ParseError(path, 2, "expected 'width height'");
  const bool pinhole = (model.empty() || model == "Pinhole" || model == "FOV") && (p.size() == 4 || p.size() == 5) &&
                       (p.size() == 4 || p[4] == 0.0);
  const bool radtan = (model.empty() || model == "RadTan") && p.size() == 8;
  if (!pinhole && !radtan) {
    throw ParseError(path, 1,
                     "calibration '" + l1 +
                         "' is not read: only Pinhole, RadTan (8 numbers) and FOV with "
                         "omega = 0 map to the pinhole + radial-tangential CameraInfo");
  }
  CameraInfo cam;
  cam.width = static_cast<int>(size[0]);
  cam.height = static_cast<int>(size[1]);
  if (p[2] < 1.0 && p[3] < 1.0) {
    p[0] *= cam.width, p[1] *= cam.height;
    p[2] = p[2] * cam.width - 0.5, p[3] = p[3] * cam.height - 0.5;
  }
  cam.fx = p[0], cam.fy = p[1], cam.cx = p[2], cam.cy = p[3];
  if (radtan) cam.distortion = {p[4], p[5], p[6], p[7]};
  return cam;
}

/// One line of times.txt.
struct FrameTime {
  Time time = 0.0;
  double exposure = 0.0;  // s; 0 when the column is absent
};

/// times.txt: frame id -> time and exposure, ids and times increasing, exposures positive.
std::map<std::size_t, FrameTime> read_frame_times(const std::string& path) {
  const std::string text = read_text_file(path);
  std::map<std::size_t, FrameTime> times;
  double previous = 0.0;
  for (const TableRow& row : parse_numeric_table(text, path)) {
    if (row.values.size() != 2 && row.values.size() != 3) {
      throw ParseError(path, row.line,
                       "expected 'id time [exposure_ms]', got " + std::to_string(row.values.size()) + " columns");
    }
    const long long id = parse_integer_field(row.first, path, row.line);
    if (id < 0) throw ParseError(path, row.line, "negative frame id");
    if (!times.empty() && !(row.values[1] > previous)) throw ParseError(path, row.line, "time does not increase");
    FrameTime t{row.values[1], 0.0};
    if (row.values.size() == 3) {
      if (!(std::isfinite(row.values[2]) && row.values[2] > 0.0))
        throw ParseError(path, row.line, "exposure " + std::to_string(row.values[2]) + " ms is not a positive number");
      t.exposure = 1e-3 * row.values[2];
    }
    if (!times.emplace(static_cast<std::size_t>(id), t).second) {
      throw ParseError(path, row.line, "frame id " + std::to_string(id) + " repeats");
    }
    previous = row.values[1];
  }
  if (times.empty()) throw FileError(path, "no frames");
  return times;
}

/// pcalib.txt: G⁻¹ of the 256 grey levels, whitespace-separated, non-decreasing and not constant.
std::vector<double> read_inverse_response(const std::string& path) {
  std::vector<double> g;
  for (const TableRow& row : parse_numeric_table(read_text_file(path), path))
    g.insert(g.end(), row.values.begin(), row.values.end());
  if (g.size() != 256)
    throw FileError(path, "has " + std::to_string(g.size()) + " values, expected 256 (G^-1 of each grey level)");
  for (std::size_t i = 1; i < g.size(); ++i) {
    if (g[i] < g[i - 1])
      throw FileError(path, "the inverse response is not monotonic: value " + std::to_string(i) + " (" +
                                std::to_string(g[i]) + ") < value " + std::to_string(i - 1) + " (" +
                                std::to_string(g[i - 1]) + ")");
  }
  if (!(g.back() > g.front())) throw FileError(path, "the inverse response is constant");
  return g;
}

/// vignette.png: one attenuation per pixel, the camera's size; scaled to a maximum of 1.
std::vector<float> read_vignette(const std::string& path, const CameraInfo& cam) {
  const ImageGrey16 v = read_png_grey16(path);
  if (v.width != cam.width || v.height != cam.height)
    throw FileError(path, "is " + std::to_string(v.width) + "x" + std::to_string(v.height) + ", the images are " +
                              std::to_string(cam.width) + "x" + std::to_string(cam.height));
  const std::uint16_t top = *std::max_element(v.pixels.begin(), v.pixels.end());
  if (top == 0) throw FileError(path, "is black");
  std::vector<float> out(v.pixels.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(v.pixels[i]) / top;
  return out;
}

}  // namespace

DatasetContents read_tum_mono(const std::string& root_dir) {
  const fs::path root(root_dir);
  DatasetContents c;
  c.layout = DatasetLayout::tum_mono;
  const fs::path images = root / "images";
  if (!fs::is_directory(images)) {
    const bool zipped = fs::exists(root / "images.zip");
    throw FileError(images.string(), zipped ? "missing: images.zip is not read; unzip it into images/" : "missing");
  }
  const std::map<std::size_t, FrameTime> times = read_frame_times((root / "times.txt").string());
  std::size_t ignored = 0;
  const std::vector<NumberedFile> files = list_numbered_files(images.string(), ".png", ignored);
  if (files.empty()) throw FileError(images.string(), "no NNNNN.png images (JPEG is not read; convert to PNG)");
  for (const NumberedFile& f : files) {
    const auto it = times.find(f.index);
    if (it == times.end()) throw FileError((root / "times.txt").string(), "has no time for image " + f.path);
    c.camera.push_back({it->second.time, f.path, it->second.exposure});
  }
  if (files.size() < times.size()) {
    c.notes.push_back(images.string() + ": " + std::to_string(times.size() - files.size()) +
                      " frames of times.txt have no image; they are skipped");
  }
  CameraInfo cam = read_camera_txt((root / "camera.txt").string());
  cam.rate_hz = median_rate_hz(c.camera, 30.0);
  if (fs::exists(root / "pcalib.txt")) cam.inverse_response = read_inverse_response((root / "pcalib.txt").string());
  if (fs::exists(root / "vignette.png")) cam.vignette = read_vignette((root / "vignette.png").string(), cam);
  c.sensors.camera = cam;
  c.notes.push_back(root_dir + ": no IMU, no LiDAR, no ground truth");
  return c;
}

}  // namespace fednav::io::detail
