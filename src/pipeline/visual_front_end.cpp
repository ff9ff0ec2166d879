#include "pipeline/visual_front_end.hpp"

#include <fednav/core/error.hpp>

namespace fednav::pipeline {
namespace {
constexpr double kScaleSampleStep = 0.2;  // s between scale samples: longer than the VO's frame noise

SE3 scaled(const SE3& T, double scale) { return SE3(T.rotation(), scale * T.translation()); }
}  // namespace

VisualFrontEnd::VisualFrontEnd(std::unique_ptr<vision::VisualOdometry> odometry, const SE3& T_body_camera,
                               const VisualFrontEndConfig& config, const SE3& T_nav_body0,
                               std::optional<vision::PhotometricCalibration> photometric)
    : odometry_(std::move(odometry)),
      photometric_(photometric ? std::move(*photometric) : vision::PhotometricCalibration({}, {}, 0, 0)),
      T_body_camera_(T_body_camera),
      config_(config),
      T_nav_cam_last_(T_nav_body0 * T_body_camera) {
  if (config.velocity_span < 1) throw Error("visual front end: velocity_span must be at least 1");
  if (!(config.min_scale_path > 0.0)) throw Error("visual front end: min_scale_path must be positive");
  if (!(config.velocity_sigma_floor >= 0.0)) throw Error("visual front end: velocity_sigma_floor must be >= 0");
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
  if (config_.velocity_covariance && !f0.covariance.isZero(0.0) && !frame.covariance.isZero(0.0))
    fix.covariance = velocity_covariance(f0, frame, T_rel, R_half, dt);
  return fix;
}

// t_rel = R_w0ᵀ (p1 − p0) with p_i = p̂_i + R_wi ρ_i: δt_rel = R_01 ρ1 − ρ0 (rotation errors
// move t_rel only at second order over a span of a few frames).
Eigen::Matrix3d VisualFrontEnd::velocity_covariance(const vision::FrameResult& f0, const vision::FrameResult& f1,
                                                    const SE3& T_rel, const SO3& R_half, double dt) const {
  const Eigen::Matrix3d R01 = T_rel.rotation().matrix();
  const Eigen::Matrix3d cov_t =
      f0.covariance.topLeftCorner<3, 3>() + R01 * f1.covariance.topLeftCorner<3, 3>() * R01.transpose();
  const double k = *segment_->scale / dt;
  const Eigen::Matrix3d R_bc_half = (T_body_camera_.rotation() * R_half.inverse()).matrix();
  const double floor = config_.velocity_sigma_floor * config_.velocity_sigma_floor;
  return k * k * R_bc_half * cov_t * R_bc_half.transpose() + floor * Eigen::Matrix3d::Identity();
}

std::variant<CameraFrame, std::string> VisualFrontEnd::calibrated(const CameraFrame& frame) {
  if (!config_.photometric_calibration ||
      (frame.exposure == 0.0 && !photometric_.has_response() && !photometric_.has_vignette()))
    return frame;
  if (const auto why = photometric_.mismatch(frame)) return "photometric calibration: " + *why;
  return photometric_.correct(frame);
}

VisualStep VisualFrontEnd::process(const CameraFrame& frame, const std::optional<SO3>& R_prevcam_cam,
                                   const std::optional<SE3>& T_nav_body_reference, const Eigen::Vector3d& omega_body) {
  VisualStep step;
  const auto input = calibrated(frame);
  if (const auto* why = std::get_if<std::string>(&input)) {
    step.frame.time = frame.time;
    step.frame.state = vision::TrackingState::kLost;
    step.frame.initialized = segment_.has_value();
    step.frame.message = *why;
  } else {
    step.frame =
        odometry_->track(std::get<CameraFrame>(input), config_.imu_rotation_prior ? R_prevcam_cam : std::nullopt);
  }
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
