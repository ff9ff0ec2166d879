#pragma once
// Internal to the direct odometry: keyframes, their points, the residual pattern, and the three
// estimators that use the photometric error (tracking, initialisation, depth filter).

#include <fednav/core/se3.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/image.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace fednav::vision::detail {

/// DSO's 8-pixel residual pattern (Engel et al. 2018, Fig. 4), offsets in px of the level.
inline constexpr int kPatternSize = 8;
inline constexpr std::array<std::array<int, 2>, kPatternSize> kPattern{
    {{0, -2}, {-1, -1}, {1, -1}, {-2, 0}, {0, 0}, {2, 0}, {-1, 1}, {0, 2}}};
/// Margin (px) a projected pattern centre must keep from the border.
inline constexpr float kPatternMargin = 3.0f;

/// Affine brightness transfer: I_cur ≈ e^a · I_ref + b (DSO eq. 4, relative to the keyframe).
struct Affine {
  double a = 0.0;
  double b = 0.0;
};

/// A point of a keyframe, at full resolution.
struct KeyframePoint {
  Eigen::Vector2f pixel;                        ///< px, level 0 of the undistorted keyframe
  Eigen::Vector3f ray;                          ///< (x_n, y_n, 1): the point is ray / idepth in the keyframe
  float idepth = 1.0f;                          ///< inverse depth, 1/(unit of the map's scale)
  float info = 0.0f;                            ///< information of idepth (1/σ²)
  std::array<float, kPatternSize> reference{};  ///< keyframe intensities over the pattern
  int failures = 0;                             ///< consecutive frames whose depth measurement was rejected
  bool anchor = false;  ///< mature when the keyframe was made: its depth carries the map's scale
};

/// A keyframe: its pyramid, pose and points.
struct Keyframe {
  ImagePyramid pyramid;
  SE3 T_world_kf;
  Affine brightness;  ///< in the window: I = e^a · I₀ + b for the first keyframe's I₀ (DSO's a_i, b_i)
  std::vector<KeyframePoint> points;
};

/// A point as one pyramid level sees it, for the tracker.
struct LevelPoint {
  float x = 0, y = 0;   ///< px of the level
  Eigen::Vector3f ray;  ///< (x_n, y_n, 1)
  float idepth = 1.0f;
  std::array<float, kPatternSize> reference{};
};

/// Huber energy ρ(r) and IRLS weight ρ'(r)/(2r) of one residual with threshold k (DSO eq. 4's ‖·‖_γ).
inline void huber(float r, float k, float& energy, float& weight) {
  const float a = std::abs(r);
  if (a <= k) {
    energy = r * r;
    weight = 1.0f;
  } else {
    energy = 2.0f * k * a - k * k;
    weight = k / a;
  }
}

/// Is the point's depth good enough to track against?
[[nodiscard]] bool is_mature(const KeyframePoint& p, const DirectDepthConfig& config);

/// Points of `level` for the tracker: level 0 uses the mature points themselves; coarser levels
/// average the inverse depths of the points falling into each of their pixels (DSO's coarse depth
/// maps), weighted by information. When fewer than `min_points` are mature, all points are used.
[[nodiscard]] std::vector<LevelPoint> level_points(const Keyframe& kf, int level, const DirectDepthConfig& config,
                                                   int min_points);

/// Outcome of tracking one frame.
struct TrackResult {
  SE3 T_cur_kf;
  Affine affine;
  double rms = 0.0;           ///< grey levels, over the kept residuals at level 0
  int points = 0;             ///< points whose pattern centre projected inside at level 0
  int residuals = 0;          ///< residuals kept at level 0
  double inlier_ratio = 0.0;  ///< kept / projected pattern residuals at level 0
  /// Covariance of the left perturbation ξ = [ρ; φ] of T_cur_kf (exp(ξ) · T_cur_kf), the affine
  /// parameters marginalised out (DirectTrackingConfig::covariance_min_sigma, residual_correlation);
  /// zero when level 0 was not optimised or H was singular.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Coarse-to-fine LM tracking of `cur` against the keyframe's points (SE(3) + affine). With
/// `R_cur_kf_prior` the energy gains w ‖log(R R_prior⁻¹)‖², w = (photometric_sigma /
/// rotation_prior_sigma)² (when that σ > 0).
[[nodiscard]] TrackResult track_frame(const std::vector<std::vector<LevelPoint>>& points, const ImagePyramid& cur,
                                      const SE3& T_cur_kf_guess, const Affine& affine_guess,
                                      const DirectTrackingConfig& config,
                                      const std::optional<SO3>& R_cur_kf_prior = std::nullopt);

/// Outcome of one initialisation step.
struct InitStep {
  SE3 T_cur_kf;
  Affine affine;
  double rms = 0.0;
  double parallax = 0.0;  ///< |t| · median idepth
  int good_points = 0;    ///< points with a residual below the tracking outlier threshold
};

/// Joint estimation of the frame pose, affine brightness and all keyframe inverse depths (the
/// keyframe's `idepth` and `info` are updated), the depths eliminated by the Schur complement,
/// regularised towards 1 while the baseline is small (DSO's CoarseInitializer idea).
[[nodiscard]] InitStep initialise_step(Keyframe& kf, const ImagePyramid& cur, const SE3& T_cur_kf_guess,
                                       const Affine& affine_guess, const DirectTrackingConfig& tracking,
                                       const DirectInitConfig& init, const DirectDepthConfig& depth);

/// Outcome of one depth update.
struct DepthUpdate {
  int updated = 0;     ///< points whose depth was fused with a measurement
  double scale = 1.0;  ///< factor the frame's translation was too short by, from the anchor points
};

/// Refines the inverse depths of the keyframe's points from one tracked frame: epipolar search for
/// immature points, Gauss–Newton for mature ones, fused in information form.
///
/// Scale anchor: the translation of a tracked frame and the inverse depths measured with it are
/// known only up to a common factor (t · d is what the images see), and the tracker's translation
/// comes out slightly short (noisy depths attenuate it), so fusing the measurements as they are
/// inflates every inverse depth a little each frame — the map shrinks without bound. The
/// measurements are therefore first rescaled so that the anchor points (mature when the keyframe was
/// made) keep their median inverse depth; the factor is returned so that the caller lengthens the
/// frame's translation by it (the photometric error is unchanged under t → s·t, d → d/s).
DepthUpdate update_depths(Keyframe& kf, const PyramidLevel& cur, const SE3& T_cur_kf, const Affine& affine,
                          const DirectDepthConfig& config);

/// Samples the pattern intensities of a point at `pixel` of level 0 into `out`.
void sample_reference(const PyramidLevel& level, const Eigen::Vector2f& pixel, std::array<float, kPatternSize>& out);

}  // namespace fednav::vision::detail
