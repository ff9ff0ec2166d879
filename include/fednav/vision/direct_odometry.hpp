#pragma once
/// @file
/// Direct sparse monocular odometry in the manner of DSO (Engel, Koltun, Cremers, "Direct Sparse
/// Odometry", IEEE TPAMI 2018), the paper's visual front end (docs/paper.md, §4):
///
/// - undistortion by a remap table, image pyramids with gradients;
/// - region-adaptive selection of high-gradient points (point_selection.hpp);
/// - the photometric error of each point over DSO's 8-pixel pattern with Huber weights and an affine
///   brightness transfer cur ≈ e^a · ref + b per frame (DSO eq. 4);
/// - coarse-to-fine Levenberg–Marquardt tracking of each frame against the latest keyframe (SE(3)
///   and a, b), from the constant-motion guess; an optional rotation prior (the gyro) both starts
///   and constrains the rotation;
/// - monocular initialisation: the first keyframe's inverse depths start at 1 and are optimised
///   jointly with the pose of each following frame (Schur complement on the depths), regularised
///   towards 1 until the baseline is large enough (DSO's CoarseInitializer idea);
/// - a per-point inverse-depth filter: epipolar search while the depth is uncertain, Gauss–Newton
///   afterwards, fused in information form, with a scale anchor: the points that were mature when
///   the keyframe was made keep their median inverse depth and each frame's translation is rescaled
///   to match (without it tracking and depth filter feed each other a slightly short translation and
///   the map shrinks keyframe by keyframe);
/// - keyframes on optical flow, lost view or brightness change;
/// - DSO's sliding window (DirectWindowConfig): each new keyframe joins a window of up to 6; the
///   poses, affine brightness parameters and the inverse depths of the mature points of all its
///   keyframes are optimised jointly by Levenberg–Marquardt on the photometric energy (pattern
///   residuals in every other keyframe, Huber and gradient-dependent weights), the depths eliminated
///   by the Schur complement; with the gyro, consecutive keyframes' rotations are held to the chained
///   rotation priors. Keyframes leave as DSO chooses them (out of view, brightness change, distance
///   score) and are marginalised into a Gaussian prior on the others, with first-estimate
///   Jacobians; the residuals of other points into a leaving keyframe are dropped, as are points no
///   keyframe sees. A keyframe's reported pose is its optimised one, later frames are tracked
///   relative to it, and its depths come from the points of every keyframe in the window (DSO's
///   tracking reference);
/// - lost tracking (too few points, too high residual) → TrackingState::kLost with the reason, a
///   second try from no motion since the last frame, then a new initialisation (and window) that
///   continues from the last good pose.
///
/// Each tracked frame reports its pose covariance from the tracker's normal equations
/// (FrameResult::covariance); the photometric calibration (response, vignette, exposure) is applied
/// to the frames before they reach the odometry (photometric_calibration.hpp). What DSO has and
/// this does not: immature points as separate candidates (the depth filter of the newest keyframe
/// plays their part), the window optimisation on a second thread. See docs/vision.md.

#include <fednav/vision/point_selection.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <memory>

namespace fednav::vision {

/// Frame-to-keyframe tracking.
struct DirectTrackingConfig {
  float huber_threshold = 9.0f;     ///< grey levels (DSO: 9); lower → more robust, slower convergence
  float outlier_threshold = 40.0f;  ///< grey levels; a pattern residual beyond it is dropped at level 0
                                    ///< (doubled per coarser level); lower → stricter
  int iterations_fine = 6;          ///< LM iterations at level 0
  int iterations_coarse = 12;       ///< LM iterations at the coarsest level (linear in between)
  double affine_prior = 50.0;  ///< weight (1/σ² in grey² units) pulling a, b to the keyframe's; higher → stiffer
  double max_rms = 22.0;       ///< grey levels; above → lost
  double min_inlier_ratio = 0.4;  ///< share of the projected pattern residuals kept; below → lost
  int min_points = 40;            ///< fewer usable points → lost
  double max_gain_change = 1.1;   ///< |a| (log gain) against the keyframe; above → lost (a black or
                                  ///< saturated frame is "explained" by a gain of 0 otherwise)
  double min_contrast = 3.0;      ///< grey levels, standard deviation of the frame; below → blank, lost
  /// rad, σ of a rotation prior (track()'s rotation_prior, e.g. the gyro between two frames): the
  /// rotation is then held to it with weight (photometric_sigma / σ)², not only started from it.
  /// Why held: a narrow forward-looking camera hardly tells a small yaw from a sideways step; left
  /// to the photometric error alone, the tracker trades one for the other, the translations come
  /// out short and the map's scale collapses (30x within 6 s on the simulated circle; bench_vo
  /// --gyro). The photometric energy counts the 8 pattern residuals of ~1000 points as independent
  /// and so overstates its own rotation information; σ is therefore set in those units, below the
  /// gyro's true ~3e-5 rad per frame: with 5e-5 the scale falls 5x in 20 s, with 1e-5 it holds.
  /// ≤ 0 → start only.
  double rotation_prior_sigma = 1e-5;
  double photometric_sigma = 6.0;  ///< grey levels, typical residual: the unit of the prior's weight
  /// Pose covariance (FrameResult::covariance) = σ² · c · H⁻¹ from the final level-0 normal
  /// equations, σ the RMS of the kept residuals, at least covariance_min_sigma (grey levels; an image
  /// without noise does not give an exact pose: interpolation and the shared Jacobian remain).
  double covariance_min_sigma = 2.0;
  /// c: the 8 residuals of a pattern sample one image patch through one Jacobian (taken at the
  /// centre) and bilinear interpolation, so their errors are strongly correlated; H counts them as
  /// independent and overstates the information about that many times. ≥ 1.
  double residual_correlation = 8.0;
};

/// Monocular initialisation.
struct DirectInitConfig {
  double min_parallax = 0.06;  ///< |t| · median inverse depth to accept (baseline / depth); higher → later, safer
  int min_frames = 6;          ///< frames after the first before the map may be accepted
  int max_frames = 90;         ///< restart from the newest frame after this many without success
  double depth_prior_weight = 1000.0;  ///< information of the prior idepth = 1 of each point while the
                                       ///< baseline is small (1 % of it afterwards); higher → steadier, slower
  int min_points = 150;                ///< fewer selected points → "lost: too little texture"
};

/// Inverse-depth filter of keyframe points.
struct DirectDepthConfig {
  float intensity_sigma = 4.0f;         ///< grey levels, noise of one pattern residual (sets depth information)
  int max_search_steps = 40;            ///< samples of the epipolar search
  float max_search_rms = 14.0f;         ///< grey levels; a search result worse than this is discarded
  float mature_relative_sigma = 0.25f;  ///< σ(idepth)/idepth below which a point is used for tracking
  float max_relative_info = 1e4f;       ///< cap of information · idepth² (no overconfidence)
  float propagated_info_factor = 0.5f;  ///< information kept when a depth moves to the next keyframe
};

/// Keyframe creation (flows in share of width + height, as DSO's setting_kfGlobalWeight terms).
struct DirectKeyframeConfig {
  double translation_flow = 0.035;     ///< mean flow caused by translation alone; lower → more keyframes
  double total_flow = 0.12;            ///< mean flow of rotation and translation
  double min_visible = 0.7;            ///< share of keyframe points still inside the image; higher → more keyframes
  double max_brightness_change = 0.7;  ///< |a| (log gain) relative to the keyframe
};

/// The sliding window of keyframes optimised jointly (DSO §3.2, §4: windowed photometric bundle
/// adjustment with marginalisation).
struct DirectWindowConfig {
  bool enabled = true;                 ///< off → each keyframe keeps the pose it was tracked with
  int max_keyframes = 6;               ///< keyframes in the window (DSO: 5–7)
  int iterations = 4;                  ///< Levenberg–Marquardt iterations after each new keyframe
  int max_points = 2000;               ///< active points over the window (DSO preset 0: 2000); fewer → faster
  float huber_threshold = 9.0f;        ///< grey levels (DSO: 9)
  float gradient_weight_c = 50.0f;     ///< c of DSO's weight c²/(c² + |∇I|²); lower → edges count less
  float outlier_threshold = 20.0f;     ///< grey levels RMS over a pattern; above → that residual is dropped
  double min_visible_share = 0.05;     ///< a keyframe with a smaller share of its points in the newest leaves
  double max_brightness_change = 0.7;  ///< |a| (log gain) against the newest above which a keyframe leaves
  double first_pose_prior = 1e8;       ///< information (grey² per unit²) fixing the first keyframe: the gauge
};

/// All settings of the direct odometry.
struct DirectConfig {
  int pyramid_levels = 4;  ///< levels; the coarsest is 640/2^(n−1) px wide
  PointSelectionConfig selection;
  DirectTrackingConfig tracking;
  DirectInitConfig init;
  DirectDepthConfig depth;
  DirectKeyframeConfig keyframe;
  DirectWindowConfig window;
};

/// The direct sparse odometry. Throws fednav::Error for an unusable camera (validate()).
[[nodiscard]] std::unique_ptr<VisualOdometry> make_direct_odometry(const PinholeCamera& camera,
                                                                   const DirectConfig& config = {});

}  // namespace fednav::vision
