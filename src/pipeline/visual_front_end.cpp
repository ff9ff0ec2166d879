#include "pipeline/visual_front_end.hpp"

#include <fednav/core/error.hpp>

namespace fednav::pipeline {
namespace {
constexpr double kScaleSampleStep = 0.2;  // s between scale samples: longer than the VO's frame noise

SE3 scaled(const SE3& T, double scale) { return SE3(T.rotation(), scale * T.translation()); }
}  // namespace

VisualFrontEnd::VisualFrontEnd(std::unique_ptr<vision::VisualOdometry> odometry, const SE3& T_body_camera,
                               const VisualFrontEndConfig& config, const SE3& T_nav_body0)
    : odometry_(std::move(odometry)),
      T_body_camera_(T_body_camera),
      config_(config),
      T_nav_cam_last_(T_nav_body0 * T_body_camera) {
  if (config.velocity_span < 1) throw Error("visual front end: velocity_span must be at least 1");
  if (!(config.min_scale_path > 0.0)) throw Error("visual front end: min_scale_path must be positive");
}

std::optional<double> VisualFrontEnd::scale() const { return segment_ ? segment_->scale : std::nullopt; }

// A new segment starts where the previous one ended (the first at the known start).
void VisualFrontEnd::start_segment(const vision::FrameResult& frame) {
  segment_ = Segment{};
  ++segments_;
  remeasure_ = false;
  segment_->T_world_cam_first = frame.T_world_cam;
  segment_->T_nav_cam_start = T_nav_cam_last_;
  span_start_.reset();
}

double VisualFrontEnd::current_scale() const {
  if (segment_->scale) return *segment_->scale;
  if (segment_->vo_length > 1e-9 && segment_->reference_length > 0.0)
    return segment_->reference_length / segment_->vo_length;
  return last_scale_;
}

void VisualFrontEnd::sample_scale(const vision::FrameResult& frame, const std::optional<SE3>& T_nav_body_reference) {
  Segment& s = *segment_;
  if (s.scale || !T_nav_body_reference || frame.time - s.last_sample < kScaleSampleStep) return;
  const Eigen::Vector3d p_ref = (*T_nav_body_reference * T_body_camera_).translation();
  const Eigen::Vector3d p_vo = frame.T_world_cam.translation();
  if (s.last_reference) {
    s.reference_length += (p_ref - *s.last_reference).norm();
    s.vo_length += (p_vo - *s.last_vo).norm();
  }
  s.last_reference = p_ref;
  s.last_vo = p_vo;
  s.last_sample = frame.time;
  if (s.reference_length >= config_.min_scale_path && s.vo_length > 1e-9) {
    s.scale = s.reference_length / s.vo_length;
    last_scale_ = *s.scale;
  }
}

// Every velocity_span tracked frames once the scale is known: v_b = R_bc v_c − ω_b × t_bc.
std::optional<fusion::VisualFix> VisualFrontEnd::velocity_fix(const vision::FrameResult& frame,
                                                              const Eigen::Vector3d& omega_body) {
  if (!span_start_) {
    span_start_ = frame;
    span_frames_ = 0;
    return std::nullopt;
  }
  if (++span_frames_ < config_.velocity_span) return std::nullopt;
  const vision::FrameResult f0 = *span_start_;
  span_start_ = frame;
  span_frames_ = 0;
  const double dt = frame.time - f0.time;
  if (!segment_->scale || dt <= 0.0) return std::nullopt;
  const SE3 T_rel = f0.T_world_cam.inverse() * frame.T_world_cam;
  const SO3 R_half = SO3::exp(0.5 * T_rel.rotation().log());
  const Eigen::Vector3d v_cam = R_half.inverse() * (*segment_->scale * T_rel.translation() / dt);
  fusion::VisualFix fix;
  fix.time = 0.5 * (f0.time + frame.time);
  fix.velocity = T_body_camera_.rotation() * v_cam - omega_body.cross(T_body_camera_.translation());
  fix.frame = fusion::VelocityFrame::kBody;
  fix.segment = segments_;
  return fix;
}

VisualStep VisualFrontEnd::process(const CameraFrame& frame, const std::optional<SO3>& R_prevcam_cam,
                                   const std::optional<SE3>& T_nav_body_reference, const Eigen::Vector3d& omega_body) {
  VisualStep step;
  step.frame = odometry_->track(frame, config_.imu_rotation_prior ? R_prevcam_cam : std::nullopt);
  const vision::FrameResult& f = step.frame;
  if (!f.initialized) {
    segment_.reset();
    span_start_.reset();
    return step;
  }
  if (!segment_) {
    start_segment(f);
    step.new_segment = true;
  }
  if (!f.tracking_ok()) {
    span_start_.reset();
    fusion::VisualFix lost;
    lost.time = f.time;
    lost.tracking_ok = false;
    step.fix = lost;
    return step;
  }
  if (remeasure_) {
    start_segment(f);
    step.new_segment = true;
  }
  sample_scale(f, T_nav_body_reference);
  const double scale = current_scale();
  const SE3 T_nav_w = segment_->T_nav_cam_start * scaled(segment_->T_world_cam_first, scale).inverse();
  T_nav_cam_last_ = T_nav_w * scaled(f.T_world_cam, scale);
  step.T_nav_body = T_nav_cam_last_ * T_body_camera_.inverse();
  step.fix = velocity_fix(f, omega_body);
  return step;
}

}  // namespace fednav::pipeline
