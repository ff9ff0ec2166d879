#pragma once
/// @file
/// The feature-based baseline (docs/paper.md §4: the paper compared ORB-SLAM with DSO indoors): ORB
/// features (OpenCV), brute-force Hamming matching with the ratio test; initialisation by the
/// essential matrix (RANSAC) and recoverPose between the first keyframe and a frame with enough
/// parallax, triangulating the inlier matches; afterwards PnP RANSAC (refined on its inliers) of
/// each frame against the landmarks of the whole map, matched near where the constant-motion guess
/// projects them (search by projection, as ORB-SLAM's local-map tracking), and new keyframes (with
/// new landmarks triangulated against the previous keyframe) when too few landmarks remain tracked. No bundle
/// adjustment, no relocalisation, no loop closure: "simple but working".

#include <fednav/vision/visual_odometry.hpp>

#include <memory>

namespace fednav::vision {

/// Settings of the ORB baseline.
struct OrbConfig {
  int features = 1000;                     ///< ORB features per frame; higher → slower, more robust
  float scale_factor = 1.2f;               ///< ORB pyramid scale factor
  int levels = 8;                          ///< ORB pyramid levels
  int fast_threshold = 12;                 ///< FAST threshold (grey levels); lower → more corners on weak texture
  float ratio = 0.8f;                      ///< Lowe ratio test (best / second-best distance); lower → stricter
  int max_hamming = 64;                    ///< largest accepted descriptor distance (bits)
  double init_min_parallax_deg = 1.5;      ///< median triangulation angle to accept the initial map
  int init_min_inliers = 80;               ///< essential-matrix inliers needed to initialise
  int init_max_frames = 60;                ///< restart the initialisation from the newest frame after this many
  double pnp_reprojection_px = 2.5;        ///< PnP RANSAC inlier threshold (px)
  double search_radius_px = 15.0;          ///< landmarks are matched to features this close to their predicted pixel
  int min_tracked = 30;                    ///< fewer PnP inliers → lost
  int keyframe_below = 150;                ///< a new keyframe when fewer landmarks are tracked
  double keyframe_min_parallax_deg = 1.0;  ///< ... and the new keyframe is at least this far (median angle)
};

/// The ORB baseline. Throws fednav::Error for an unusable camera (validate()).
[[nodiscard]] std::unique_ptr<VisualOdometry> make_orb_odometry(const PinholeCamera& camera,
                                                                const OrbConfig& config = {});

}  // namespace fednav::vision
