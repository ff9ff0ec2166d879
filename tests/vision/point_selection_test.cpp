// Point selection: the wanted count, spread over the image, nothing on a blank image.
#include <fednav/vision/point_selection.hpp>

#include <gtest/gtest.h>

#include <random>

namespace fednav::vision {
namespace {

ImagePyramid random_texture(double contrast_left, double contrast_right) {
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 1.0f);
  ImageF image{640, 480, std::vector<float>(640 * 480)};
  // Blobs of 4x4 px so that gradients are those of texture, not of single-pixel noise.
  std::vector<float> coarse(160 * 120);
  for (float& c : coarse) {
    c = n(rng);
  }
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double contrast = x < 320 ? contrast_left : contrast_right;
      image.data[static_cast<std::size_t>(y) * 640 + x] =
          static_cast<float>(128.0 + contrast * coarse[static_cast<std::size_t>(y / 4) * 160 + x / 4]);
    }
  }
  return build_pyramid(image, 460, 460, 319.5, 239.5, 1);
}

TEST(PointSelection, BlankImageGivesNoPoints) {
  const ImageF blank{640, 480, std::vector<float>(640 * 480, 0.0f)};
  EXPECT_TRUE(select_points(build_pyramid(blank, 460, 460, 319.5, 239.5, 1).levels[0], {}).empty());
}

TEST(PointSelection, ReachesTheTargetAndSpreadsOverWeakTextureToo) {
  // Strong texture on the left, weak on the right: the region-adaptive threshold still samples the
  // right half (a global threshold would leave it almost empty).
  const ImagePyramid p = random_texture(40.0, 6.0);
  PointSelectionConfig config;
  const auto points = select_points(p.levels[0], config);
  const double n = static_cast<double>(points.size());
  EXPECT_GT(n, 0.75 * config.target_points);
  EXPECT_LT(n, 1.3 * config.target_points);
  int right = 0;
  for (const auto& q : points) {
    EXPECT_GE(q.x(), config.border);
    EXPECT_GE(q.y(), config.border);
    EXPECT_LT(q.x(), 640 - config.border);
    EXPECT_LT(q.y(), 480 - config.border);
    right += q.x() >= 320 ? 1 : 0;
  }
  EXPECT_GT(right, 0.3 * n);
}

}  // namespace
}  // namespace fednav::vision
