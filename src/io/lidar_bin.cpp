#include <fednav/core/error.hpp>
#include <fednav/io/lidar_bin.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <iterator>

namespace fednav::io {
namespace {
constexpr std::size_t kFloatsPerPoint = 6;
constexpr std::size_t kBytesPerPoint = kFloatsPerPoint * sizeof(float);
static_assert(sizeof(float) == 4, "the .bin layout is float32");
}  // namespace

std::vector<LidarPoint> read_lidar_bin(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open LiDAR scan");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % kBytesPerPoint != 0) {
    throw FileError(path, "size " + std::to_string(bytes.size()) +
                              " bytes is not a multiple of 24 (x,y,z,intensity,ring,t float32)");
  }
  std::vector<LidarPoint> points(bytes.size() / kBytesPerPoint);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::array<float, kFloatsPerPoint> f{};
    std::copy_n(bytes.data() + i * kBytesPerPoint, kBytesPerPoint, reinterpret_cast<char*>(f.data()));
    for (float v : f) {
      if (!std::isfinite(v)) throw FileError(path, "point " + std::to_string(i) + " has a non-finite value");
    }
    if (f[4] < 0.0F || f[4] > 65535.0F || f[4] != std::floor(f[4])) {
      throw FileError(path, "point " + std::to_string(i) + " has ring " + std::to_string(f[4]) + ", not a beam index");
    }
    points[i] = LidarPoint{f[0], f[1], f[2], f[3], static_cast<std::uint16_t>(f[4]), f[5]};
  }
  return points;
}

void write_lidar_bin(const std::string& path, const std::vector<LidarPoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw FileError(path, "cannot open file for writing");
  std::vector<float> buffer;
  buffer.reserve(points.size() * kFloatsPerPoint);
  for (const LidarPoint& p : points) {
    buffer.insert(buffer.end(), {p.x, p.y, p.z, p.intensity, static_cast<float>(p.ring), p.time_offset});
  }
  out.write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(buffer.size() * sizeof(float)));
  if (!out) throw FileError(path, "write error");
}

}  // namespace fednav::io
