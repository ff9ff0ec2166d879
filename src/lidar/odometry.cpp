#include <fednav/lidar/odometry.hpp>

#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/lidar/deskew.hpp>
#include <fednav/lidar/scan_points.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace fednav::lidar {
namespace {

void check(const OdometryConfig& c) {
  auto fail = [](const std::string& what) { throw Error("lidar::Odometry: " + what); };
  if (!(c.min_range >= 0.0) || !(c.max_range > c.min_range)) fail("need 0 <= min_range < max_range");
  if (!(c.frame_voxel_size > 0.0) || !(c.registration_voxel_size > 0.0)) fail("voxel sizes must be positive");
  if (c.min_points < 1) fail("min_points must be at least 1");
  if (!(c.reference_fraction >= 0.0 && c.reference_fraction <= 1.0)) fail("reference_fraction must be in [0, 1]");
  if (!(c.map_update_distance >= 0.0) || !(c.map_update_angle >= 0.0)) fail("map update thresholds must be >= 0");
  if (!(c.covariance_scale > 0.0)) fail("covariance_scale must be positive");
  if (!(c.degenerate_sigma > 0.0)) fail("degenerate_sigma must be positive");
  if (!(c.min_position_sigma >= 0.0) || !(c.min_rotation_sigma >= 0.0)) fail("covariance floors must be >= 0");
  if (!(c.threshold.initial > 0.0) || !(c.threshold.sigma_factor > 0.0) || !(c.threshold.min_threshold >= 0.0) ||
      !(c.threshold.min_motion >= 0.0)) {
    fail("threshold settings out of range");
  }
}

std::vector<Eigen::Vector3d> transformed(const std::vector<Eigen::Vector3d>& points, const SE3& T) {
  std::vector<Eigen::Vector3d> out(points.size());
  const Eigen::Matrix3d R = T.rotation().matrix();
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = R * points[i] + T.translation();
  return out;
}

}  // namespace

struct Odometry::Impl {
  OdometryConfig config;
  SE3 T_body_lidar;
  SE3 T_world_body0;
  VoxelMap map;
  AdaptiveThreshold threshold;
  bool started = false;       // a scan has been processed
  Time last_time = 0.0;
  SE3 last_pose;              // T_world_body at last_time
  Vector6d twist = Vector6d::Zero();  // body twist per second, for the constant-velocity model
  double span = 0.0;          // time span of the last sweep with points (s)
  SE3 last_map_pose;          // T_world_body of the last scan added to the map

  Impl(const OdometryConfig& c, const SE3& T_bl, const SE3& T0)
      : config(c), T_body_lidar(T_bl), T_world_body0(T0), map(c.map), threshold(c.threshold, c.max_range) {}

  // Σ = scale · σ² H⁻¹ with the eigenvalues of H floored (an unconstrained direction gets a large,
  // finite variance), plus the configured floors.
  [[nodiscard]] Matrix6d covariance(const ScanToMapResult& r) const {
    Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information);
    const double floor = std::max(eig.eigenvalues().maxCoeff(), 1.0) * 1e-12;
    const Vector6d inv = eig.eigenvalues().cwiseMax(floor).cwiseInverse();
    Matrix6d P = config.covariance_scale * r.residual_variance * eig.eigenvectors() * inv.asDiagonal() *
                 eig.eigenvectors().transpose();
    P = 0.5 * (P + P.transpose());
    P.diagonal().head<3>().array() += config.min_position_sigma * config.min_position_sigma;
    P.diagonal().tail<3>().array() += config.min_rotation_sigma * config.min_rotation_sigma;
    for (const Eigen::Vector3d& v : r.held_directions) {
      P.topLeftCorner<3, 3>() += config.degenerate_sigma * config.degenerate_sigma * v * v.transpose();
    }
    return P;
  }
};

Odometry::Odometry(const OdometryConfig& config, const SE3& T_body_lidar, const SE3& T_world_body0) {
  check(config);
  impl_ = std::make_unique<Impl>(config, T_body_lidar, T_world_body0);
}

Odometry::~Odometry() = default;
Odometry::Odometry(Odometry&&) noexcept = default;
Odometry& Odometry::operator=(Odometry&&) noexcept = default;

namespace {

// The largest finite point time offset of a sweep; nothing when it has no points.
std::optional<double> sweep_span(const LidarScan& scan) {
  std::optional<double> span;
  for (const LidarPoint& p : scan.points) {
    if (std::isfinite(p.time_offset)) span = std::max(span.value_or(0.0), static_cast<double>(p.time_offset));
  }
  return span;
}

}  // namespace

Time Odometry::reference_time(const LidarScan& scan) const {
  return scan.time + impl_->config.reference_fraction * sweep_span(scan).value_or(impl_->span);
}

std::vector<Eigen::Vector3d> Odometry::map_points() const { return impl_->map.points(); }
const OdometryConfig& Odometry::config() const { return impl_->config; }

OdometryResult Odometry::process(const LidarScan& scan, const std::optional<SE3>& predicted_T_world_body) {
  const double cpu0 = thread_cpu_seconds();
  Impl& m = *impl_;
  const OdometryConfig& c = m.config;
  OdometryResult result;
  const std::optional<double> span = sweep_span(scan);
  if (span) m.span = *span;
  const double reference_offset = c.reference_fraction * m.span;
  result.time = scan.time + reference_offset;

  if (m.started && !(result.time > m.last_time)) {
    result.T_world_body = m.last_pose;
    result.status = "scan time " + std::to_string(result.time) + " s is not after the previous scan's " +
                    std::to_string(m.last_time) + " s";
    result.seconds = thread_cpu_seconds() - cpu0;
    return result;
  }
  const double dt = m.started ? result.time - m.last_time : 0.0;

  // The guess: the prediction given, else constant velocity; the initial pose at the first scan.
  SE3 T_predicted = m.T_world_body0;
  if (predicted_T_world_body) {
    T_predicted = *predicted_T_world_body;
  } else if (m.started) {
    T_predicted = m.last_pose * SE3::exp(dt * m.twist);
  }
  // The motion over this sweep: that from the last pose to the guess (constant velocity).
  const Vector6d sweep_twist = m.started ? body_twist(m.last_pose, T_predicted, dt) : Vector6d::Zero();

  // Keep predicting: the state moves on to the guess, the map is left alone.
  auto reject = [&](const std::string& why) {
    result.T_world_body = T_predicted;
    result.velocity_world = T_predicted.rotation() * sweep_twist.head<3>();
    result.status = why;
    result.covariance = Matrix6d::Identity();
    if (m.started) m.twist = sweep_twist;
    m.last_pose = T_predicted;
    m.last_time = result.time;
    m.started = true;
    result.map_points = m.map.num_points();
    result.seconds = thread_cpu_seconds() - cpu0;
    return result;
  };

  const TimedPoints points = scan_points(scan, c.min_range, c.max_range);
  result.input_points = points.points.size();
  if (points.points.size() < c.min_points) {
    return reject("too few points: " + std::to_string(points.points.size()) + " returns within " +
                  std::to_string(c.min_range) + "-" + std::to_string(c.max_range) + " m (" +
                  std::to_string(scan.points.size()) + " in the scan), need " + std::to_string(c.min_points));
  }
  const std::vector<Eigen::Vector3d> body =
      deskew(points.points, points.times, m.T_body_lidar, c.deskew ? sweep_twist : Vector6d::Zero(), reference_offset);
  const std::vector<Eigen::Vector3d> frame = voxel_subsample(body, c.frame_voxel_size);
  const std::vector<Eigen::Vector3d> source = voxel_subsample(frame, c.registration_voxel_size);
  result.registered_points = source.size();

  SE3 T_estimated = T_predicted;
  if (m.map.empty()) {
    // The first usable scan defines the map at the guess.
    result.status = "ok: map initialised";
    result.covariance.setZero();
    result.covariance.diagonal().head<3>().setConstant(c.min_position_sigma * c.min_position_sigma);
    result.covariance.diagonal().tail<3>().setConstant(c.min_rotation_sigma * c.min_rotation_sigma);
    result.degeneracy = 1.0;
  } else {
    result.correspondence_distance = m.threshold.threshold();
    const ScanToMapResult reg = register_scan(source, m.map, T_predicted, result.correspondence_distance, c.icp);
    result.iterations = reg.iterations;
    result.correspondences = reg.correspondences;
    result.planar_correspondences = reg.planar;
    if (!reg.ok) return reject("registration failed: " + reg.failure);
    T_estimated = reg.T_world_body;
    const double motion = m.started ? (m.last_pose.inverse() * T_estimated).translation().norm() : 0.0;
    m.threshold.update(T_predicted.inverse() * T_estimated, motion);
    result.covariance = m.covariance(reg);
    result.degeneracy_detail = reg.degeneracy;
    const Eigen::Vector3d& l = reg.degeneracy.translation_eigenvalues;
    result.degeneracy = l(2) > 0.0 ? l(0) / l(2) : 0.0;
    result.degenerate = !reg.degeneracy_reason.empty();
    result.status = result.degenerate ? "ok, " + reg.degeneracy_reason : "ok";
    if (!reg.converged) result.status += " (iteration cap reached)";
  }

  // The map takes the scan after enough motion since the last one it took (see
  // map_update_distance); the first scan always (the map is empty then).
  const SE3 since_map = m.last_map_pose.inverse() * T_estimated;
  if (m.map.empty() || since_map.translation().norm() >= c.map_update_distance ||
      since_map.rotation().angle() >= c.map_update_angle) {
    m.map.add(transformed(frame, T_estimated));
    m.last_map_pose = T_estimated;
  }
  m.map.crop(T_estimated.translation());
  if (m.started) {
    m.twist = body_twist(m.last_pose, T_estimated, dt);
    result.velocity_world = (T_estimated.translation() - m.last_pose.translation()) / dt;
  }
  m.last_pose = T_estimated;
  m.last_time = result.time;
  m.started = true;
  result.T_world_body = T_estimated;
  result.valid = true;
  result.map_points = m.map.num_points();
  result.seconds = thread_cpu_seconds() - cpu0;
  return result;
}

}  // namespace fednav::lidar
