#include "pipeline/lidar_front_end.hpp"

#include <fednav/fusion/measurements.hpp>

namespace fednav::pipeline {
namespace {
// (m/s)² given to the velocity of a fix whose odometry velocity is not valid: far above any
// ground robot's speed, so the rows carry no information.
constexpr double kNoVelocityVariance = 1e4;
}  // namespace

LidarFrontEnd::LidarFrontEnd(const lidar::OdometryConfig& config, const SE3& T_body_lidar, const SE3& T_nav_body0)
    : odometry_(config, T_body_lidar, T_nav_body0) {}

fusion::LidarFix LidarFrontEnd::make_fix(const lidar::OdometryResult& r) const {
  fusion::LidarFix fix;
  fix.time = r.time;
  fix.p_nav = r.T_world_body.translation();
  fix.v_nav = r.velocity_world;
  fix.R_nav_body = r.T_world_body.rotation();
  // [p, ε] → [p, v, Euler]; the velocity is the odometry's pose difference (measurements.hpp)
  fix.covariance = fusion::lidar_fix_covariance(r.covariance, r.T_world_body.rotation(), previous_position_covariance_,
                                                r.time - previous_time_);
  if (!r.velocity_valid) {
    fix.covariance.block<3, 9>(3, 0).setZero();
    fix.covariance.block<9, 3>(0, 3).setZero();
    fix.covariance.block<3, 3>(3, 3).diagonal().setConstant(kNoVelocityVariance);
  }
  fix.degenerate = r.degenerate;
  // the registration's normal equations are in world (= nav) axes (either mode): so is their weakest direction
  if (r.degenerate) fix.degenerate_direction = r.degeneracy_detail.weakest_translation;
  return fix;
}

LidarStep LidarFrontEnd::process(const LidarScan& scan, const std::optional<lidar::MotionPrediction>& prediction) {
  LidarStep step;
  step.result = prediction ? odometry_.process(scan, *prediction) : odometry_.process(scan);
  const lidar::OdometryResult& r = step.result;
  if (r.valid) step.fix = make_fix(r);
  if (r.time > previous_time_ || !previous_position_covariance_) {  // a refused out-of-order scan keeps the old one
    previous_position_covariance_ = r.covariance.topLeftCorner<3, 3>();
    previous_time_ = r.time;
  }
  return step;
}

}  // namespace fednav::pipeline
