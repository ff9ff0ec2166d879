#pragma once
// Writers of the small synthetic recording folders the dataset-reader tests read back.
#include <fednav/io/dataset.hpp>
#include <fednav/io/image_png.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fednav::io::test_support {

/// Expects Dataset::open(dir) to throw E with a message naming `file` and saying `what`.
template <class E>
void expect_open_error(const std::filesystem::path& dir, const std::string& file, const std::string& what) {
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<E>(::testing::AllOf(::testing::HasSubstr(file), ::testing::HasSubstr(what))));
}

/// Writes `text` to `path`, creating the parent folders.
inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// Writes float32 x y z reflectance records (a KITTI Velodyne .bin).
inline void write_kitti_bin(const std::filesystem::path& path, const std::vector<float>& xyzr) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(xyzr.data()), static_cast<std::streamsize>(xyzr.size() * sizeof(float)));
}

/// Writes a grey w x h PNG whose pixel k is `first + k`.
inline void write_grey_png(const std::filesystem::path& path, int w, int h, int first = 0) {
  std::filesystem::create_directories(path.parent_path());
  Image8 image{w, h, 1, {}};
  for (int k = 0; k < w * h; ++k) image.pixels.push_back(static_cast<std::uint8_t>((first + k) % 256));
  write_png(path.string(), image);
}

}  // namespace fednav::io::test_support
