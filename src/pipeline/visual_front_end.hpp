#pragma once
/// @file
/// The visual front end of the navigator: the monocular VO, the metric scale of each of its
/// segments (the runs between (re-)initialisations, each in its own world frame and scale) from a
/// metric reference (the fused path, or the LiDAR odometry), the VO's poses placed in the
/// navigation frame, and sub-filter 2's velocity fixes (eqs. 14–17). Internal to the pipeline.
///
/// Scale: over the start of a segment the reference's camera path and the VO's path are sampled
/// every 0.2 s; once the reference has covered min_scale_path the ratio is the segment's scale,
/// and velocity fixes follow. Before that the poses use the running ratio (the previous
/// segment's scale until the first sample pair) and no fix is given: everything is causal.
///
/// Fix: the camera's velocity over `velocity_span` frames taken to the body origin,
/// v_b = R_bc v_c − ω_b × t_bc, in body axes, stamped at the middle of the span. With
/// velocity_covariance, its covariance is that of the span's translation from the two end frames'
/// pose covariances (taken as independent: each is against a keyframe taken as exact), times
/// (scale / Δt)², in body axes, plus the floor.
///
/// Photometric calibration: each image is corrected (response, vignette, exposure) before the VO;
/// an image the calibration does not fit is a lost frame with the reason.

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/vision/photometric_calibration.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <variant>

namespace fednav::pipeline {

/// What one frame gave.
struct VisualStep {
  vision::FrameResult frame;
  std::optional<fusion::VisualFix> fix;  ///< a velocity fix, or a "tracking lost" marker
  std::optional<SE3> T_nav_body;         ///< the VO's body pose in nav (tracked frames)
  bool new_segment = false;              ///< the VO (re-)initialised at this frame
};

class VisualFrontEnd {
 public:
  /// `photometric`: the camera's response and vignette (none: exposure times only).
  VisualFrontEnd(std::unique_ptr<vision::VisualOdometry> odometry, const SE3& T_body_camera,
                 const VisualFrontEndConfig& config, const SE3& T_nav_body0,
                 std::optional<vision::PhotometricCalibration> photometric = std::nullopt);

  /// Tracks one frame. `R_prevcam_cam`: the camera's rotation since the previous frame (IMU);
  /// `T_nav_body_reference`: the metric reference's body pose at the frame's time; `omega_body`:
  /// the body's angular rate (lever arm of the velocity).
  VisualStep process(const CameraFrame& frame, const std::optional<SO3>& R_prevcam_cam,
                     const std::optional<SE3>& T_nav_body_reference, const Eigen::Vector3d& omega_body);

  /// Metres per VO unit of the current segment, once fixed.
  [[nodiscard]] std::optional<double> scale() const;

  /// Measure the scale anew: the next tracked frame starts a new segment (placed where the VO's
  /// path stands), whose scale is taken against the reference over min_scale_path. For a VO whose
  /// own scale has collapsed (the filter's scale test failed), the map stays and only its units
  /// are re-measured; its fixes resume once the new scale is known.
  void remeasure_scale() { remeasure_ = true; }

 private:
  struct Segment {
    SE3 T_world_cam_first;          // VO pose at the segment's first frame
    SE3 T_nav_cam_start;            // where that frame is placed in nav
    double reference_length = 0.0;  // m
    double vo_length = 0.0;         // VO units
    std::optional<Eigen::Vector3d> last_reference, last_vo;
    Time last_sample = -1e300;
    std::optional<double> scale;  // fixed scale
  };
  void start_segment(const vision::FrameResult& frame);
  void sample_scale(const vision::FrameResult& frame, const std::optional<SE3>& T_nav_body_reference);
  [[nodiscard]] double current_scale() const;
  [[nodiscard]] std::optional<fusion::VisualFix> velocity_fix(const vision::FrameResult& frame,
                                                              const Eigen::Vector3d& omega_body);
  [[nodiscard]] Eigen::Matrix3d velocity_covariance(const vision::FrameResult& f0, const vision::FrameResult& f1,
                                                    const SE3& T_rel, const SO3& R_half, double dt) const;
  // The frame the VO sees (corrected), or why the calibration does not fit it.
  [[nodiscard]] std::variant<CameraFrame, std::string> calibrated(const CameraFrame& frame);

  std::unique_ptr<vision::VisualOdometry> odometry_;
  vision::PhotometricCalibration photometric_;
  SE3 T_body_camera_;
  VisualFrontEndConfig config_;
  std::optional<Segment> segment_;
  double last_scale_ = 1.0;  // scale of the latest segment that had one
  SE3 T_nav_cam_last_;       // the latest placed camera pose
  std::optional<vision::FrameResult> span_start_;
  int span_frames_ = 0;
  int segments_ = 0;        // segments started so far (VisualFix::segment)
  bool remeasure_ = false;  // remeasure_scale() was asked
};

}  // namespace fednav::pipeline
