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

/// A grey image at its file's own depth: calibration images (a vignette) whose 16 bits matter.
struct ImageGrey16 {
  int width = 0;
  int height = 0;
  int bit_depth = 8;                  ///< 8 or 16: the file's depth
  std::vector<std::uint16_t> pixels;  ///< width * height values, 0..255 or 0..65535, unscaled
};

/// Reads a PNG as grey at its own depth (colour converted to luminance; a 16-bit file is taken as
/// linear, libpng's rule for 16-bit data). Throws FileError as read_png_grey does.
[[nodiscard]] ImageGrey16 read_png_grey16(const std::string& path);

/// Writes a grey (channels 1) or RGB (channels 3) image; `fast` trades file size for speed
/// (the simulator writes 1800 frames a minute). Throws FileError.
void write_png(const std::string& path, const Image8& image, bool fast = true);

}  // namespace fednav::io
