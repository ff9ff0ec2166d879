#pragma once
/// @file
/// PNG images: 8-bit grey camera frames (`cam0/data/<ns>.png`) and 8-bit RGB pictures (maps,
/// bird's-eye views). libpng stays inside image_png.cpp.

#include <cstdint>
#include <string>
#include <vector>

namespace fednav::io {

/// An 8-bit image, row-major, `channels` bytes per pixel (1 grey, 3 RGB).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;  ///< width * height * channels bytes
};

/// Reads a PNG as 8-bit grey (colour is converted to luminance, 16-bit scaled to 8-bit).
/// Throws FileError when the file is missing or not a valid PNG.
[[nodiscard]] Image8 read_png_grey(const std::string& path);

/// Writes a grey (channels 1) or RGB (channels 3) image; `fast` trades file size for speed
/// (the simulator writes 1800 frames a minute). Throws FileError.
void write_png(const std::string& path, const Image8& image, bool fast = true);

}  // namespace fednav::io
