#include <fednav/core/error.hpp>
#include <fednav/io/image_png.hpp>

#include <png.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace fednav::io {

namespace {

// The simplified API's read: the header first (size and format), then the pixels in `format`.
png_image begin_read(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    throw FileError(path, std::string("cannot read PNG: ") + png.message);
  }
  return png;
}

std::vector<std::uint8_t> finish_read(png_image& png, png_uint_32 format, const std::string& path) {
  png.format = format;
  std::vector<std::uint8_t> buffer(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, buffer.data(), 0, nullptr) == 0) {
    const std::string message = png.message;
    png_image_free(&png);
    throw FileError(path, "cannot decode PNG: " + message);
  }
  return buffer;
}

}  // namespace

Image8 read_png_grey(const std::string& path) {
  png_image png = begin_read(path);
  Image8 image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.channels = 1;
  image.pixels = finish_read(png, PNG_FORMAT_GRAY, path);
  return image;
}

ImageGrey16 read_png_grey16(const std::string& path) {
  png_image png = begin_read(path);
  ImageGrey16 image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  // 8-bit files are read as 8-bit: asking libpng for 16 bits would also convert them from sRGB.
  image.bit_depth = (png.format & PNG_FORMAT_FLAG_LINEAR) != 0 ? 16 : 8;
  const std::vector<std::uint8_t> buffer =
      finish_read(png, image.bit_depth == 16 ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_GRAY, path);
  const std::size_t n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  image.pixels.resize(n);
  if (image.bit_depth == 16) {
    std::memcpy(image.pixels.data(), buffer.data(), n * sizeof(std::uint16_t));
  } else {
    for (std::size_t i = 0; i < n; ++i) image.pixels[i] = buffer[i];
  }
  return image;
}

namespace {

// libpng reports errors through longjmp; keep everything that needs destruction outside.
bool encode(FILE* file, const Image8& image, bool fast, std::string& message) {
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &message,
      [](png_structp p, png_const_charp text) {
        *static_cast<std::string*>(png_get_error_ptr(p)) = text;
        png_longjmp(p, 1);
      },
      nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               image.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (fast) {
    // Camera frames are noisy: entropy coding of horizontal differences compresses them about as
    // well as full deflate, several times faster.
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png, 2 /* Z_HUFFMAN_ONLY */);
  }
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(image.width) * image.channels;
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.pixels.data() + static_cast<std::size_t>(y) * stride);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::string& path, const Image8& image, bool fast) {
  if (image.channels != 1 && image.channels != 3) throw FileError(path, "PNG writer: channels must be 1 or 3");
  const std::size_t expected = static_cast<std::size_t>(image.width) * image.height * image.channels;
  if (image.width <= 0 || image.height <= 0 || image.pixels.size() != expected) {
    throw FileError(path, "PNG writer: pixel buffer does not match the image size");
  }
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw FileError(path, "cannot open file for writing");
  std::string message;
  const bool ok = encode(file, image, fast, message);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed)
    throw FileError(path, "cannot write PNG: " + (message.empty() ? std::string("write error") : message));
}

}  // namespace fednav::io
