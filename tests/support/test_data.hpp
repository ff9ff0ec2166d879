#pragma once
// Access to the real recordings in ../shared/data for tests. A test that needs one calls
// FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd"), which skips the test with a
// message naming the missing path (never a silent pass).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fednav::test {

/// Absolute path of a file or folder under ../shared/data.
inline std::string shared_data(const std::string& relative) {
  return (std::filesystem::path(FEDNAV_SHARED_DATA_DIR) / relative).string();
}

/// A fresh empty folder under the build tree for a test's outputs.
inline std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(FEDNAV_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Writes `bytes` to `path` as they are (binary), replacing the file.
inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

}  // namespace fednav::test

#define FEDNAV_REQUIRE_SHARED_DATA(relative)                                            \
  do {                                                                                  \
    if (!std::filesystem::exists(::fednav::test::shared_data(relative))) {              \
      GTEST_SKIP() << "shared data missing: " << ::fednav::test::shared_data(relative); \
    }                                                                                   \
  } while (0)
