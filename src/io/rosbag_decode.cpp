// Decoding the large messages of a ROS 1 bag: sensor_msgs/PointCloud2 into LiDAR points and
// sensor_msgs/Image / CompressedImage into 8-bit grey frames (docs/io.md, "ROS 1 bags").
#if FEDNAV_HAVE_ROSBAG

#include <fednav/core/error.hpp>

#include "io/rosbag_source.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <limits>

namespace fednav::io::detail {
namespace {

using sensor_msgs::PointField;

std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
double read_as(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// One field of a point record, read as a double whatever its stored type (little-endian).
struct FieldReader {
  std::size_t offset = 0;
  std::uint8_t datatype = 0;
  bool present = false;

  [[nodiscard]] bool is_integer() const { return datatype != PointField::FLOAT32 && datatype != PointField::FLOAT64; }
  [[nodiscard]] double read(const std::uint8_t* point) const {
    const std::uint8_t* p = point + offset;
    switch (datatype) {
      case PointField::INT8:
        return read_as<std::int8_t>(p);
      case PointField::UINT8:
        return read_as<std::uint8_t>(p);
      case PointField::INT16:
        return read_as<std::int16_t>(p);
      case PointField::UINT16:
        return read_as<std::uint16_t>(p);
      case PointField::INT32:
        return read_as<std::int32_t>(p);
      case PointField::UINT32:
        return read_as<std::uint32_t>(p);
      case PointField::FLOAT32:
        return read_as<float>(p);
      case PointField::FLOAT64:
        return read_as<double>(p);
      default:
        return 0.0;
    }
  }
};

const PointField* find_field(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const PointField& f : msg.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

FieldReader field_reader(const sensor_msgs::PointCloud2& msg, const std::string& name, const std::string& path,
                         const std::string& where) {
  FieldReader r;
  const PointField* f = find_field(msg, name);
  if (f == nullptr) return r;
  const std::size_t size = datatype_size(f->datatype);
  if (size == 0) {
    throw FileError(path,
                    where + ": PointCloud2 field '" + name + "' has unknown datatype " + std::to_string(f->datatype));
  }
  if (f->offset + size > msg.point_step) {
    throw FileError(path, where + ": PointCloud2 field '" + name + "' (offset " + std::to_string(f->offset) +
                              ") does not fit in point_step " + std::to_string(msg.point_step));
  }
  r.offset = f->offset;
  r.datatype = f->datatype;
  r.present = true;
  return r;
}

// The per-point time fields of the common drivers: Velodyne `time` (float32 s after the header
// stamp), Ouster `t` (uint32 ns after the header stamp), RoboSense / Hesai `timestamp` (float64
// absolute s). Integer fields are nanoseconds, floating ones seconds (nanoseconds when above 1e12,
// as Livox writes them); a value above 1e6 s is absolute and taken relative to the header stamp.
const char* const kTimeFields[] = {"time", "t", "timestamp"};

float point_time_offset(const FieldReader& field, const std::uint8_t* point, Time stamp) {
  double v = field.read(point);
  if (field.is_integer() || v > 1e12) v *= 1e-9;
  if (v > 1e6) v -= stamp;
  return static_cast<float>(v);
}

std::uint8_t grey_of(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
  // ITU-R BT.601 weights in 14-bit fixed point (as libpng's and OpenCV's grey conversions).
  return static_cast<std::uint8_t>((r * 4899u + g * 9617u + b * 1868u + 8192u) >> 14);
}

}  // namespace

LidarScan decode_point_cloud(const sensor_msgs::PointCloud2& msg, const std::string& path, const std::string& where) {
  if (msg.is_bigendian) throw FileError(path, where + ": big-endian PointCloud2 is not supported");
  const FieldReader x = field_reader(msg, "x", path, where);
  const FieldReader y = field_reader(msg, "y", path, where);
  const FieldReader z = field_reader(msg, "z", path, where);
  if (!x.present || !y.present || !z.present) {
    std::string names;
    for (const PointField& f : msg.fields) names += (names.empty() ? "" : ", ") + f.name;
    throw FileError(path,
                    where + ": PointCloud2 without x, y, z fields (it has: " + (names.empty() ? "none" : names) + ")");
  }
  const FieldReader intensity = field_reader(msg, "intensity", path, where);
  const FieldReader ring = field_reader(msg, "ring", path, where);
  FieldReader time;
  for (const char* name : kTimeFields) {
    if (!time.present) time = field_reader(msg, name, path, where);
  }
  const std::size_t width = msg.width, height = msg.height, step = msg.point_step, row = msg.row_step;
  if (width > 0 && height > 0 && (step == 0 || width * step > row || row * height > msg.data.size())) {
    throw FileError(path, where + ": PointCloud2 of " + std::to_string(width) + " x " + std::to_string(height) +
                              " points, point_step " + std::to_string(step) + ", row_step " + std::to_string(row) +
                              " does not fit its " + std::to_string(msg.data.size()) + " data bytes");
  }
  LidarScan scan;
  scan.time = to_seconds(msg.header.stamp);
  scan.points.reserve(width * height);
  for (std::size_t v = 0; v < height; ++v) {
    for (std::size_t u = 0; u < width; ++u) {
      const std::uint8_t* point = msg.data.data() + v * row + u * step;
      LidarPoint p;
      p.x = static_cast<float>(x.read(point));
      p.y = static_cast<float>(y.read(point));
      p.z = static_cast<float>(z.read(point));
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      if (intensity.present) p.intensity = static_cast<float>(intensity.read(point));
      if (ring.present) {
        const double r = ring.read(point);
        p.ring = r >= 0 && r <= std::numeric_limits<std::uint16_t>::max() ? static_cast<std::uint16_t>(r) : 0;
      }
      if (time.present) p.time_offset = point_time_offset(time, point, scan.time);
      scan.points.push_back(p);
    }
  }
  return scan;
}

std::vector<std::string> unused_cloud_fields(const sensor_msgs::PointCloud2& msg) {
  std::vector<std::string> unused;
  bool time_taken = false;
  for (const PointField& f : msg.fields) {
    const bool is_time = f.name == "time" || f.name == "t" || f.name == "timestamp";
    if (is_time && !time_taken) {
      // Only the first of the time fields, in kTimeFields' order, is used.
      for (const char* name : kTimeFields) {
        if (find_field(msg, name) != nullptr) {
          time_taken = true;
          if (f.name != name) unused.push_back(f.name);
          break;
        }
      }
      continue;
    }
    if (f.name == "x" || f.name == "y" || f.name == "z" || f.name == "intensity" || f.name == "ring") continue;
    unused.push_back(f.name);
  }
  return unused;
}

CameraFrame decode_image(const sensor_msgs::Image& msg, const std::string& path, const std::string& where) {
  const std::string& e = msg.encoding;
  std::size_t channels = 0, bytes = 1;
  if (e == "mono8" || e == "8UC1")
    channels = 1;
  else if (e == "mono16" || e == "16UC1")
    channels = 1, bytes = 2;
  else if (e == "rgb8" || e == "bgr8" || e == "8UC3")
    channels = 3;
  else if (e == "rgba8" || e == "bgra8" || e == "8UC4")
    channels = 4;
  else {
    throw FileError(path, where + ": image encoding '" + e +
                              "' is not supported (mono8, mono16, rgb8, bgr8, rgba8, bgra8, 8UC1, 16UC1, 8UC3, 8UC4)");
  }
  const std::size_t w = msg.width, h = msg.height, step = msg.step;
  if (w == 0 || h == 0 || step < w * channels * bytes || step * h > msg.data.size()) {
    throw FileError(path, where + ": image of " + std::to_string(w) + " x " + std::to_string(h) + " " + e + ", step " +
                              std::to_string(step) + " does not fit its " + std::to_string(msg.data.size()) +
                              " data bytes");
  }
  const bool rgb_order = e == "rgb8" || e == "rgba8";  // 8UC3 / 8UC4 are taken as OpenCV's BGR
  CameraFrame frame;
  frame.time = to_seconds(msg.header.stamp);
  frame.width = static_cast<int>(w);
  frame.height = static_cast<int>(h);
  frame.pixels.resize(w * h);
  for (std::size_t v = 0; v < h; ++v) {
    const std::uint8_t* src = msg.data.data() + v * step;
    std::uint8_t* dst = frame.pixels.data() + v * w;
    for (std::size_t u = 0; u < w; ++u) {
      const std::uint8_t* p = src + u * channels * bytes;
      if (bytes == 2) {
        const std::uint32_t value = msg.is_bigendian ? (p[0] << 8u | p[1]) : (p[1] << 8u | p[0]);
        dst[u] = static_cast<std::uint8_t>(value >> 8u);  // the high byte: 16 → 8 bit
      } else if (channels == 1) {
        dst[u] = p[0];
      } else if (rgb_order) {
        dst[u] = grey_of(p[0], p[1], p[2]);
      } else {
        dst[u] = grey_of(p[2], p[1], p[0]);
      }
    }
  }
  return frame;
}

CameraFrame decode_compressed_image(const sensor_msgs::CompressedImage& msg, const std::string& path,
                                    const std::string& where) {
  const std::string& f = msg.format;
  if (f.find("jpeg") == std::string::npos && f.find("jpg") == std::string::npos && f.find("png") == std::string::npos) {
    throw FileError(path, where + ": compressed image format '" + f + "' is not supported (jpeg, png)");
  }
  if (f.find("compressedDepth") != std::string::npos) {
    throw FileError(path, where + ": compressedDepth images are not supported (jpeg, png)");
  }
  const cv::Mat bytes(1, static_cast<int>(msg.data.size()), CV_8UC1, const_cast<std::uint8_t*>(msg.data.data()));
  cv::Mat grey;
  try {
    grey = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw FileError(path, where + ": cannot decode the " + f + " image: " + e.what());
  }
  if (grey.empty() || grey.type() != CV_8UC1) throw FileError(path, where + ": cannot decode the " + f + " image");
  CameraFrame frame;
  frame.time = to_seconds(msg.header.stamp);
  frame.width = grey.cols;
  frame.height = grey.rows;
  frame.pixels.resize(static_cast<std::size_t>(grey.cols) * grey.rows);
  for (int v = 0; v < grey.rows; ++v) {
    std::memcpy(frame.pixels.data() + static_cast<std::size_t>(v) * grey.cols, grey.ptr(v), grey.cols);
  }
  return frame;
}

}  // namespace fednav::io::detail

#endif  // FEDNAV_HAVE_ROSBAG
