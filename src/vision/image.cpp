// Pyramids with gradients and bilinear sampling.
#include <fednav/core/error.hpp>
#include <fednav/vision/image.hpp>

#include <cmath>

namespace fednav::vision {

IntensityGradient PyramidLevel::sample(float x, float y) const {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float dx = x - static_cast<float>(x0), dy = y - static_cast<float>(y0);
  const IntensityGradient* p = &pixels[static_cast<std::size_t>(y0) * width + x0];
  return (1 - dy) * ((1 - dx) * p[0] + dx * p[1]) + dy * ((1 - dx) * p[width] + dx * p[width + 1]);
}

float PyramidLevel::sample_intensity(float x, float y) const {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float dx = x - static_cast<float>(x0), dy = y - static_cast<float>(y0);
  const IntensityGradient* p = &pixels[static_cast<std::size_t>(y0) * width + x0];
  return (1 - dy) * ((1 - dx) * p[0][0] + dx * p[1][0]) + dy * ((1 - dx) * p[width][0] + dx * p[width + 1][0]);
}

namespace {

PyramidLevel make_level(const std::vector<float>& intensity, int w, int h, float fx, float fy, float cx, float cy) {
  PyramidLevel level;
  level.width = w;
  level.height = h;
  level.fx = fx;
  level.fy = fy;
  level.cx = cx;
  level.cy = cy;
  level.pixels.assign(static_cast<std::size_t>(w) * h, IntensityGradient::Zero());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      // Central differences inside, one-sided at the border.
      const float gx = (x > 0 && x < w - 1) ? 0.5f * (intensity[i + 1] - intensity[i - 1]) : 0.0f;
      const float gy = (y > 0 && y < h - 1) ? 0.5f * (intensity[i + w] - intensity[i - w]) : 0.0f;
      level.pixels[i] = IntensityGradient(intensity[i], gx, gy);
    }
  }
  return level;
}

}  // namespace

ImagePyramid build_pyramid(const ImageF& image, float fx, float fy, float cx, float cy, int num_levels) {
  if (image.width <= 0 || image.height <= 0 ||
      image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw Error("vision: build_pyramid needs a non-empty image whose buffer matches its size");
  }
  ImagePyramid pyramid;
  std::vector<float> current = image.data;
  int w = image.width, h = image.height;
  for (int l = 0; l < num_levels; ++l) {
    pyramid.levels.push_back(make_level(current, w, h, fx, fy, cx, cy));
    const int w2 = w / 2, h2 = h / 2;
    if (w2 < 16 || h2 < 16) {
      break;
    }
    std::vector<float> next(static_cast<std::size_t>(w2) * h2);
    for (int y = 0; y < h2; ++y) {
      for (int x = 0; x < w2; ++x) {
        const std::size_t i = static_cast<std::size_t>(2 * y) * w + 2 * x;
        next[static_cast<std::size_t>(y) * w2 + x] =
            0.25f * (current[i] + current[i + 1] + current[i + w] + current[i + w + 1]);
      }
    }
    current.swap(next);
    w = w2;
    h = h2;
    // Pixel centres: level-l pixel x covers level-0 pixels 2x, 2x+1 → x_l = (x_0 − 0.5) / 2.
    fx *= 0.5f;
    fy *= 0.5f;
    cx = (cx + 0.5f) * 0.5f - 0.5f;
    cy = (cy + 0.5f) * 0.5f - 0.5f;
  }
  return pyramid;
}

}  // namespace fednav::vision
