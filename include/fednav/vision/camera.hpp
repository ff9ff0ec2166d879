#pragma once
/// @file
/// Checking a camera description and undistorting its images with a precomputed remap table
/// (radial-tangential model, the same formula as sim/camera_model.hpp).

#include <fednav/core/sensor_data.hpp>
#include <fednav/vision/image.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::vision {

/// Throws fednav::Error naming the field when the camera cannot be used: non-positive or
/// non-finite size or focal length, principal point outside the image, non-finite distortion, or a
/// distortion so strong that it folds the image (the radial factor turns negative or decreasing
/// inside the image).
void validate(const PinholeCamera& camera);

/// Distorts normalised coordinates (x, y) = (X/Z, Y/Z) with k1, k2, p1, p2.
[[nodiscard]] Eigen::Vector2d distort(const PinholeCamera& camera, const Eigen::Vector2d& xy);

/// Maps distorted frames to the ideal pinhole camera with the same fx, fy, cx, cy (no distortion):
/// for every output pixel the remap table holds the input pixel it comes from, and the image is
/// resampled bilinearly. With zero distortion it only converts to float.
class Undistorter {
 public:
  /// Validates the camera (throws fednav::Error) and builds the table.
  explicit Undistorter(const PinholeCamera& camera);

  /// Undistorts one 8-bit frame. Throws fednav::Error when its size differs from the camera's or
  /// its pixel buffer has the wrong length. Output pixels whose source lies outside the input get
  /// the value of the nearest border pixel.
  [[nodiscard]] ImageF apply(const CameraFrame& frame) const;

  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }
  /// True when the camera has no distortion (the table is not used).
  [[nodiscard]] bool is_identity() const { return identity_; }

 private:
  PinholeCamera camera_;
  bool identity_ = true;
  std::vector<float> map_x_, map_y_;  // source pixel of each output pixel
};

}  // namespace fednav::vision
