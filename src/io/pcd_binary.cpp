// PCD `DATA binary` and `DATA binary_compressed`, read by our own code (see pcd_format.hpp).
#include "io/pcd_format.hpp"

#include <fednav/core/error.hpp>

#include <cstring>

namespace fednav::io::pcd {
namespace {

/// One value of type `f.type`/`f.size` at `p` (little-endian, unaligned).
double value_at(const std::uint8_t* p, const Field& f) {
  const auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.type) {
    case 'F':
      return f.size == 4 ? load(float{}) : load(double{});
    case 'U':
      switch (f.size) {
        case 1:
          return load(std::uint8_t{});
        case 2:
          return load(std::uint16_t{});
        case 4:
          return load(std::uint32_t{});
        default:
          return load(std::uint64_t{});
      }
    default:
      switch (f.size) {
        case 1:
          return load(std::int8_t{});
        case 2:
          return load(std::int16_t{});
        case 4:
          return load(std::int32_t{});
        default:
          return load(std::int64_t{});
      }
  }
}

const Field* find_field(const Header& h, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const Field& f : h.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

}  // namespace

bool lzf_decompress(std::string_view in, std::vector<std::uint8_t>& out) {
  const auto* ip = reinterpret_cast<const std::uint8_t*>(in.data());
  const std::uint8_t* const in_end = ip + in.size();
  std::size_t op = 0;
  while (ip < in_end) {
    std::size_t ctrl = *ip++;
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t n = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < n || out.size() - op < n) return false;
      std::memcpy(out.data() + op, ip, n);
      ip += n;
      op += n;
      continue;
    }
    std::size_t len = ctrl >> 5;  // back reference
    if (len == 7) {
      if (ip >= in_end) return false;
      len += *ip++;
    }
    if (ip >= in_end) return false;
    const std::size_t distance = ((ctrl & 0x1f) << 8) + *ip++ + 1;
    len += 2;
    if (distance > op || out.size() - op < len) return false;
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - distance];  // may overlap itself
  }
  return op == out.size();
}

cloud::PointCloud parse_binary(std::string_view data, const Header& h, const std::string& path) {
  cloud::PointCloud out;
  if (h.points == 0) return out;
  const std::size_t n = h.points;
  std::vector<std::uint8_t> unpacked;
  const std::uint8_t* base = reinterpret_cast<const std::uint8_t*>(data.data());
  const bool compressed = h.data == "binary_compressed";
  if (compressed) {
    // parse_header checked that both sizes are there and consistent with the header and the file.
    std::uint32_t compressed_size = 0;
    std::memcpy(&compressed_size, data.data(), 4);
    unpacked.resize(n * h.point_step);
    if (!lzf_decompress(data.substr(8, compressed_size), unpacked)) {
      throw FileError(path, "corrupt PCD: the binary_compressed block does not decompress to " +
                                std::to_string(unpacked.size()) + " bytes");
    }
    base = unpacked.data();
  }
  // Element 0 of field f of point i: packed records, or field-major blocks when compressed.
  const auto at = [&](const Field& f, std::size_t i) {
    return compressed ? base + n * f.offset + i * f.count * static_cast<std::size_t>(f.size)
                      : base + i * h.point_step + f.offset;
  };
  const Field* fx = find_field(h, {"x"});
  const Field* fy = find_field(h, {"y"});
  const Field* fz = find_field(h, {"z"});
  const Field* fi = find_field(h, {"intensity"});
  const Field* fr = find_field(h, {"ring"});
  const Field* ft = find_field(h, {"t", "time"});
  out.points.resize(n);
  if (fi) out.intensities.resize(n);
  if (fr) out.rings.resize(n);
  if (ft) out.times.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.points[i] = {value_at(at(*fx, i), *fx), value_at(at(*fy, i), *fy), value_at(at(*fz, i), *fz)};
    if (fi) out.intensities[i] = to_float(value_at(at(*fi, i), *fi));
    if (ft) out.times[i] = to_float(value_at(at(*ft, i), *ft));
    if (fr) {
      const double r = value_at(at(*fr, i), *fr);
      if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r)) {
        throw FileError(path, "PCD point " + std::to_string(i) + ": ring value " + std::to_string(r) +
                                  " is not an integer in [0, 65535]");
      }
      out.rings[i] = static_cast<std::uint16_t>(r);
    }
  }
  return out;
}

}  // namespace fednav::io::pcd
