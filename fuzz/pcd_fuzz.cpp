// libFuzzer target: PCD files (our header and size check, then PCL's reader, then field mapping).
// PCL reads from a path, so each input is written to a per-process temporary file. Only
// fednav::Error may escape; a returned cloud must be finite and consistent.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include <unistd.h>

#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  static const std::string path = "/tmp/fednav_pcd_fuzz_" + std::to_string(getpid()) + ".pcd";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const io::CloudReadResult r = io::read_cloud_file(path, io::CloudFormat::pcd);
    fuzz::require(!r.cloud.empty(), "a returned cloud has points");
    r.cloud.check_consistent(path);
    for (const auto& p : r.cloud.points) fuzz::require(p.allFinite(), "non-finite points are dropped");
  } catch (const Error&) {
  }
  return 0;
}
