// PCD files read by our own code: header, then ASCII or binary data (see pcd_format.hpp).
#include "io/pcd_format.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include <fstream>
#include <sstream>

namespace fednav::io {

cloud::PointCloud read_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  const std::string bytes = std::move(buffer).str();
  const pcd::Header header = pcd::parse_header(bytes, path);
  const std::string_view data = std::string_view(bytes).substr(header.data_offset);
  return header.data == "ascii" ? pcd::parse_ascii(data, header, path) : pcd::parse_binary(data, header, path);
}

}  // namespace fednav::io
