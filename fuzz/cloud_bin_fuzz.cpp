// libFuzzer target: the byte-level cloud parsers (fednav .bin, KITTI .bin, PLY). Only fednav::Error
// may escape; a returned cloud must be consistent, and fednav .bin must round-trip.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  const std::string bytes = fuzz::as_text(data, size);
  try {
    const cloud::PointCloud c = io::parse_fednav_bin(bytes, "fuzz.bin");
    c.check_consistent("fuzz.bin");
    fuzz::require(c.size() * 24 == bytes.size(), "fednav .bin: 24 bytes per point");
    const cloud::PointCloud again = io::parse_fednav_bin(io::format_fednav_bin(c), "again.bin");
    fuzz::require(again.size() == c.size(), "fednav .bin round trip keeps the count");
  } catch (const Error&) {
  }
  try {
    const cloud::PointCloud c = io::parse_kitti_bin(bytes, "fuzz_kitti.bin");
    fuzz::require(c.size() * 16 == bytes.size(), "KITTI .bin: 16 bytes per point");
  } catch (const Error&) {
  }
  try {
    const cloud::PointCloud c = io::parse_ply(bytes, "fuzz.ply");
    c.check_consistent("fuzz.ply");
    const cloud::PointCloud again = io::parse_ply(io::format_ply(c), "again.ply");
    fuzz::require(again.size() == c.size(), "PLY round trip keeps the count");
  } catch (const Error&) {
  }
  return 0;
}
