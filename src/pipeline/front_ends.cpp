#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/fusion/measurements.hpp>
#include <fednav/ins/gyro_integration.hpp>
#include <fednav/pipeline/front_ends.hpp>

#include <algorithm>
#include <optional>

namespace fednav::pipeline {
namespace {

// The gyro reading nearest to t (zero without IMU samples).
Eigen::Vector3d angular_velocity_at(const std::vector<ImuSample>& imu, Time t) {
  if (imu.empty()) return Eigen::Vector3d::Zero();
  const auto it = std::lower_bound(imu.begin(), imu.end(), t, [](const ImuSample& s, Time x) { return s.time < x; });
  if (it == imu.end()) return imu.back().angular_velocity;
  if (it != imu.begin() && (t - (it - 1)->time) < (it->time - t)) return (it - 1)->angular_velocity;
  return it->angular_velocity;
}

// A run of frames between two (re-)initialisations of the VO, in one VO world frame.
struct Segment {
  std::size_t begin = 0, end = 0;  // frame indices [begin, end)
};

std::vector<Segment> segments_of(const std::vector<vision::FrameResult>& frames) {
  std::vector<Segment> segments;
  bool inside = false;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const bool init = frames[i].initialized;
    if (init && !inside) segments.push_back({i, i + 1});
    if (init) segments.back().end = i + 1;
    inside = init;
  }
  return segments;
}

// Metres per VO unit over the start of a segment: reference path length / VO path length of the
// camera positions, sampled every `step` seconds, until the reference has covered `path` metres.
// Also returns the time the scale became known. Nothing when the reference never covers it.
struct ScaleFit {
  double scale = 1.0;
  Time known_at = 0.0;
};
std::optional<ScaleFit> fit_scale(const std::vector<vision::FrameResult>& frames, const Segment& segment,
                                  const Trajectory& reference, const SE3& T_body_cam, double path) {
  constexpr double kStep = 0.2;  // s between samples: longer than the VO's frame-to-frame noise
  double ref_length = 0.0, vo_length = 0.0;
  std::optional<Eigen::Vector3d> last_ref, last_vo;
  Time last_t = -1e300;
  for (std::size_t i = segment.begin; i < segment.end; ++i) {
    const auto& f = frames[i];
    if (!f.tracking_ok || f.time - last_t < kStep) continue;
    const auto T_ref = reference.interpolate(f.time);
    if (!T_ref) continue;
    const Eigen::Vector3d p_ref = (*T_ref * T_body_cam).translation();
    const Eigen::Vector3d p_vo = f.T_world_cam.translation();
    if (last_ref) {
      ref_length += (p_ref - *last_ref).norm();
      vo_length += (p_vo - *last_vo).norm();
    }
    last_ref = p_ref;
    last_vo = p_vo;
    last_t = f.time;
    if (ref_length >= path && vo_length > 1e-9) return ScaleFit{ref_length / vo_length, f.time};
  }
  return std::nullopt;
}

SE3 scaled(const SE3& T, double scale) { return SE3(T.rotation(), scale * T.translation()); }

}  // namespace

LidarRun run_lidar(const io::Dataset& dataset, const lidar::OdometryConfig& config, const SE3& T_nav_body0,
                   const Progress& progress) {
  if (!dataset.sensors().lidar) throw Error(dataset.root() + ": the dataset has no LiDAR (lidar0)");
  lidar::Odometry odometry(config, dataset.sensors().lidar->T_body_sensor, T_nav_body0);
  LidarRun run;
  const auto& index = dataset.lidar_index();
  // the previous result, rejected ones included: the odometry's velocity is taken from its pose
  std::optional<Eigen::Matrix3d> previous_position_cov;
  Time previous_time = 0.0;
  for (std::size_t i = 0; i < index.size(); ++i) {
    const LidarScan scan = dataset.load_lidar_scan(i);
    const double start = thread_cpu_seconds();
    lidar::OdometryResult r = odometry.process(scan);
    run.seconds += thread_cpu_seconds() - start;
    if (r.valid) {
      fusion::LidarFix fix;
      fix.time = r.time;
      fix.p_nav = r.T_world_body.translation();
      fix.v_nav = r.velocity_world;
      fix.R_nav_body = r.T_world_body.rotation();
      // [p, ε] → [p, v, Euler]; the velocity is the odometry's pose difference (measurements.hpp)
      fix.covariance = fusion::lidar_fix_covariance(r.covariance, r.T_world_body.rotation(), previous_position_cov,
                                                    r.time - previous_time);
      fix.degenerate = r.degenerate;
      // the scan-to-map normal equations are in world (= nav) axes: so is their weakest direction
      if (r.degenerate) fix.degenerate_direction = r.degeneracy_detail.weakest_translation;
      run.fixes.push_back(fix);
      run.trajectory.push_back(r.time, r.T_world_body);
    }
    if (r.degenerate) ++run.degenerate;
    if (r.time > previous_time || !previous_position_cov) {  // a refused out-of-order scan keeps the old one
      previous_position_cov = r.covariance.topLeftCorner<3, 3>();
      previous_time = r.time;
    }
    run.results.push_back(std::move(r));
    if (progress) progress(static_cast<double>(i + 1) / static_cast<double>(index.size()));
  }
  return run;
}

vision::PinholeCamera camera_model(const io::Dataset& dataset) {
  if (!dataset.sensors().camera) throw Error(dataset.root() + ": the dataset has no camera (cam0)");
  const io::CameraInfo& c = *dataset.sensors().camera;
  vision::PinholeCamera camera;
  camera.width = c.width;
  camera.height = c.height;
  camera.fx = c.fx;
  camera.fy = c.fy;
  camera.cx = c.cx;
  camera.cy = c.cy;
  camera.distortion = c.distortion;
  return camera;
}

VisualRun run_visual(const io::Dataset& dataset, vision::VisualOdometry& odometry, const SE3& T_nav_body0,
                     const Trajectory& reference, const VisualFrontEndConfig& config, const Progress& progress) {
  if (!dataset.sensors().camera) throw Error(dataset.root() + ": the dataset has no camera (cam0)");
  if (config.velocity_span < 1) throw Error("visual front end: velocity_span must be at least 1");
  const SE3 T_body_cam = dataset.sensors().camera->T_body_sensor;
  VisualRun run;
  run.method = odometry.name();
  const auto& index = dataset.camera_index();
  const SO3 R_bc = T_body_cam.rotation();
  for (std::size_t i = 0; i < index.size(); ++i) {
    const CameraFrame frame = dataset.load_camera_frame(i);
    std::optional<SO3> prior;
    if (config.gyro_rotation_prior && i > 0) {
      const std::optional<SO3> R_body = ins::integrate_gyro(dataset.imu(), index[i - 1].time, frame.time);
      if (R_body) prior = R_bc.inverse() * *R_body * R_bc;  // R_prevcam_curcam
    }
    const double start = thread_cpu_seconds();
    run.frames.push_back(odometry.track(frame, prior));
    run.seconds += thread_cpu_seconds() - start;
    if (run.frames.back().tracking_ok) ++run.tracked;
    if (progress) progress(static_cast<double>(i + 1) / static_cast<double>(index.size()));
  }

  // Each segment (one VO world frame, one scale) is placed where the previous one ended; the
  // first starts at the known initial pose.
  SE3 T_nav_cam_start = T_nav_body0 * T_body_cam;
  const Eigen::Vector3d t_bc = T_body_cam.translation();
  for (const Segment& segment : segments_of(run.frames)) {
    const auto fit = fit_scale(run.frames, segment, reference, T_body_cam, config.min_scale_path);
    const double scale = fit ? fit->scale : run.scale;
    if (fit && !run.scale_known) {
      run.scale = fit->scale;
      run.scale_known = true;
    }
    const SE3 T_w_cam_first = scaled(run.frames[segment.begin].T_world_cam, scale);
    const SE3 T_nav_w = T_nav_cam_start * T_w_cam_first.inverse();
    std::optional<std::size_t> span_start;
    for (std::size_t i = segment.begin; i < segment.end; ++i) {
      const auto& f = run.frames[i];
      if (!f.tracking_ok) {
        span_start.reset();
        fusion::VisualFix lost;
        lost.time = f.time;
        lost.tracking_ok = false;
        run.fixes.push_back(lost);
        continue;
      }
      const SE3 T_nav_cam = T_nav_w * scaled(f.T_world_cam, scale);
      run.trajectory.push_back(f.time, T_nav_cam * T_body_cam.inverse());
      T_nav_cam_start = T_nav_cam;
      if (!span_start) span_start = i;
      if (i - *span_start < static_cast<std::size_t>(config.velocity_span)) continue;
      const auto& f0 = run.frames[*span_start];
      span_start = i;
      if (!fit || f.time < fit->known_at) continue;  // causal: no fix before the scale is known
      const SE3 T_rel = f0.T_world_cam.inverse() * f.T_world_cam;
      const double dt = f.time - f0.time;
      if (dt <= 0.0) continue;
      const SO3 R_half = SO3::exp(0.5 * T_rel.rotation().log());
      const Eigen::Vector3d v_cam = R_half.inverse() * (scale * T_rel.translation() / dt);
      const Time t_mid = 0.5 * (f0.time + f.time);
      const Eigen::Vector3d omega_b = angular_velocity_at(dataset.imu(), t_mid);
      fusion::VisualFix fix;
      fix.time = t_mid;
      fix.velocity = R_bc * v_cam - omega_b.cross(t_bc);
      fix.frame = fusion::VelocityFrame::kBody;
      run.fixes.push_back(fix);
    }
  }
  std::sort(run.fixes.begin(), run.fixes.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return run;
}

}  // namespace fednav::pipeline
