#pragma once
/// @file
/// Region-adaptive selection of high-gradient pixels, in the manner of DSO (Engel et al. 2018,
/// §3.2 "Point selection"): the gradient threshold of each 32x32 region is its median gradient
/// magnitude plus a constant, so that points spread over the whole image, textured or not; the image
/// is split into cells whose size adapts to reach the wanted number of points, and each cell gives
/// its strongest pixel above the threshold. Cells with none are tried again on twice the cell size
/// at a lower threshold, so that weak but present texture (white walls' edges) is still sampled.

#include <fednav/vision/image.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::vision {

/// Point selection settings.
struct PointSelectionConfig {
  int target_points = 1500;          ///< wanted number of points (±20 % is reached); higher → denser, slower
  int region_size = 32;              ///< px, side of the regions with their own threshold
  float threshold_offset = 7.0f;     ///< grey levels added to a region's median gradient; higher → stricter
  float second_pass_factor = 0.75f;  ///< threshold factor for the second pass on 2x cells, 0..1
  int border = 8;                    ///< px kept free at the image edges (the residual pattern reaches 2 px)
};

/// Selects points on a pyramid level (level 0: full resolution); pixel coordinates, row-major order.
[[nodiscard]] std::vector<Eigen::Vector2i> select_points(const PyramidLevel& level, const PointSelectionConfig& config);

}  // namespace fednav::vision
