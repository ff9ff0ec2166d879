#pragma once
/// @file
/// Float grey images and image pyramids with gradients, the data the direct odometry samples.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace fednav::vision {

/// A float grey image, row-major, grey levels 0..255.
struct ImageF {
  int width = 0;
  int height = 0;
  std::vector<float> data;  ///< width * height values

  [[nodiscard]] float at(int x, int y) const { return data[static_cast<std::size_t>(y) * width + x]; }
};

/// Intensity and its gradient at each pixel, interleaved (I, ∂I/∂x, ∂I/∂y) for cache locality.
using IntensityGradient = Eigen::Vector3f;

/// One level of a pyramid: intensities with central-difference gradients and the pinhole
/// intrinsics of that level (level l has fx/2^l and the pixel-centre-corrected principal point).
struct PyramidLevel {
  int width = 0;
  int height = 0;
  float fx = 0, fy = 0, cx = 0, cy = 0;   ///< px of this level
  std::vector<IntensityGradient> pixels;  ///< width * height

  [[nodiscard]] const IntensityGradient& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * width + x];
  }
  /// Bilinear interpolation of (I, gx, gy); (x, y) must satisfy 0 ≤ x < width−1, 0 ≤ y < height−1.
  [[nodiscard]] IntensityGradient sample(float x, float y) const;
  /// Bilinear interpolation of I only (same domain).
  [[nodiscard]] float sample_intensity(float x, float y) const;
  /// True when (x, y) is at least `margin` px inside the image (bilinear samples stay inside).
  [[nodiscard]] bool inside(float x, float y, float margin) const {
    return x >= margin && y >= margin && x < static_cast<float>(width) - 1.f - margin &&
           y < static_cast<float>(height) - 1.f - margin;
  }
};

/// A pyramid: level 0 is the full image, each level halves the size by 2x2 averaging.
struct ImagePyramid {
  std::vector<PyramidLevel> levels;
};

/// Builds `num_levels` levels from an image with level-0 intrinsics fx, fy, cx, cy. Levels smaller
/// than 16 px on a side are not built. Throws fednav::Error when the image is empty.
[[nodiscard]] ImagePyramid build_pyramid(const ImageF& image, float fx, float fy, float cx, float cy, int num_levels);

}  // namespace fednav::vision
