#pragma once
// The fields of every settings struct, listed once: `describe(v, config)` calls
// v(name, field[, check]) for each field, in file order. The YAML reader, the YAML writer and the
// JSON record of metrics.json are visitors (config_yaml.cpp). A nested struct is visited through
// its own describe(); an enum is written by the names of EnumNames<E>; a check (Range, Choices)
// is enforced on reading and printed as the field's comment on writing (a Note only printed).
//
// Ranges follow the doc comments of the modules' headers; where a module allows a sentinel
// ("≤ 0 → off") the range admits it.

#include <fednav/pipeline/config_yaml.hpp>

#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/pipeline/methods.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/registration/pipeline.hpp>
#include <fednav/vision/direct_odometry.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace fednav::pipeline::config {

/// An interval of admitted values; open or closed at each end, unbounded by default.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  [[nodiscard]] bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
};
inline Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
inline Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range open(double lo, double hi) { return {lo, hi, true, true}; }
inline Range left_open(double lo, double hi) { return {lo, hi, true, false}; }
inline Range right_open(double lo, double hi) { return {lo, hi, false, true}; }

/// The admitted values of a string setting.
struct Choices {
  std::vector<std::string> names;
};

/// A remark printed as the field's comment (a sentinel value's meaning); nothing is checked.
struct Note {
  const char* text;
};

/// Names of the values of an enum, specialised per enum below.
template <class E>
struct EnumNames;

#define FEDNAV_ENUM_NAMES(E, ...)                                                  \
  template <>                                                                      \
  struct EnumNames<E> {                                                            \
    static std::vector<std::pair<E, std::string>> list() { return {__VA_ARGS__}; } \
  }

FEDNAV_ENUM_NAMES(fusion::MainFilterMode, {fusion::MainFilterMode::kPaperWls, "paper-wls"},
                  {fusion::MainFilterMode::kHybrid, "hybrid"}, {fusion::MainFilterMode::kClassic, "classic"},
                  {fusion::MainFilterMode::kClassicNoReset, "classic-no-reset"},
                  {fusion::MainFilterMode::kAdaptive, "adaptive"},
                  {fusion::MainFilterMode::kCentralized, "centralized"});
FEDNAV_ENUM_NAMES(ins::ErrorModelKind, {ins::ErrorModelKind::k12, "12-state"}, {ins::ErrorModelKind::k15, "15-state"});
FEDNAV_ENUM_NAMES(ins::GravityModel, {ins::GravityModel::kConstant, "constant"},
                  {ins::GravityModel::kNormal, "normal"});
FEDNAV_ENUM_NAMES(fusion::LidarDriftModel, {fusion::LidarDriftModel::kTimeGaussMarkov, "time-gauss-markov"},
                  {fusion::LidarDriftModel::kDistanceWalk, "distance-walk"});
FEDNAV_ENUM_NAMES(fusion::DegeneracyHandling, {fusion::DegeneracyHandling::kDrop, "drop"},
                  {fusion::DegeneracyHandling::kInflate, "inflate"});
FEDNAV_ENUM_NAMES(PoseSource, {PoseSource::kFused, "fused"}, {PoseSource::kLidarOdometry, "lidar-odometry"},
                  {PoseSource::kVisualOdometry, "visual-odometry"});
FEDNAV_ENUM_NAMES(VisualOdometryKind, {VisualOdometryKind::kDirect, "direct"}, {VisualOdometryKind::kOrb, "orb"});
FEDNAV_ENUM_NAMES(fusion::OdometerCalibration,
                  {fusion::OdometerCalibration::kWithAbsoluteAiding, "with-absolute-aiding"},
                  {fusion::OdometerCalibration::kEstimated, "estimated"},
                  {fusion::OdometerCalibration::kFixed, "fixed"});
FEDNAV_ENUM_NAMES(fusion::GnssAxes, {fusion::GnssAxes::kHorizontal, "horizontal"}, {fusion::GnssAxes::kAll, "all"});
FEDNAV_ENUM_NAMES(ImuOrientationUse, {ImuOrientationUse::kAiding, "aiding"},
                  {ImuOrientationUse::kAidingWithoutGnss, "aiding-without-gnss"},
                  {ImuOrientationUse::kUnused, "unused"});
FEDNAV_ENUM_NAMES(lidar::OdometryMode, {lidar::OdometryMode::kScanToMap, "scan-to-map"},
                  {lidar::OdometryMode::kPaper, "paper"});
FEDNAV_ENUM_NAMES(ReportedFrame, {ReportedFrame::kBody, "body"}, {ReportedFrame::kWheelBase, "wheel-base"});
FEDNAV_ENUM_NAMES(registration::Method, {registration::Method::voxel_sift, "voxel-sift"},
                  {registration::Method::icp, "icp"}, {registration::Method::icp_plane, "icp-plane"});
FEDNAV_ENUM_NAMES(registration::IcpMethod, {registration::IcpMethod::point_to_point, "point-to-point"},
                  {registration::IcpMethod::point_to_plane, "point-to-plane"});
FEDNAV_ENUM_NAMES(registration::RobustKernel, {registration::RobustKernel::none, "none"},
                  {registration::RobustKernel::huber, "huber"},
                  {registration::RobustKernel::geman_mcclure, "geman-mcclure"});
FEDNAV_ENUM_NAMES(features::VoxelMass, {features::VoxelMass::occupancy, "occupancy"},
                  {features::VoxelMass::density, "density"}, {features::VoxelMass::points, "points"});
FEDNAV_ENUM_NAMES(features::IssWeighting, {features::IssWeighting::density, "density"},
                  {features::IssWeighting::inverse_distance, "inverse-distance"},
                  {features::IssWeighting::none, "none"});
#undef FEDNAV_ENUM_NAMES

/// The methods by their own names (methods.hpp).
template <>
struct EnumNames<Method> {
  static std::vector<std::pair<Method, std::string>> list() {
    std::vector<std::pair<Method, std::string>> out;
    for (Method m : all_methods()) out.emplace_back(m, to_string(m));
    return out;
  }
};

// --- LiDAR odometry (lidar/odometry.hpp and the headers it includes)

template <class V>
void describe(V& v, registration::PipelineConfig& c);  // below, with the registration's settings

template <class V>
void describe(V& v, registration::DegeneracyThresholds& c) {
  v("min_translation_eigenvalue", c.min_translation_eigenvalue, at_least(0));
  v("min_rotation_ratio", c.min_rotation_ratio, at_least(0));
}

template <class V>
void describe(V& v, lidar::VoxelMapConfig& c) {
  v("voxel_size", c.voxel_size, above(0));
  v("max_points_per_voxel", c.max_points_per_voxel, at_least(1));
  v("max_distance", c.max_distance, above(0));
  v("min_plane_points", c.min_plane_points, at_least(1));
  v("max_plane_curvature", c.max_plane_curvature, at_least(0));
  v("min_plane_planarity", c.min_plane_planarity, at_least(0));
  v("neighbor_plane_points", c.neighbor_plane_points, closed(0, 16));
}

template <class V>
void describe(V& v, lidar::AdaptiveThresholdConfig& c) {
  v("initial", c.initial, above(0));
  v("min_motion", c.min_motion, at_least(0));
  v("sigma_factor", c.sigma_factor, above(0));
  v("min_threshold", c.min_threshold, at_least(0));
}

template <class V>
void describe(V& v, lidar::ScanToMapConfig& c) {
  v("max_iterations", c.max_iterations, at_least(1));
  v("translation_epsilon", c.translation_epsilon, at_least(0));
  v("rotation_epsilon", c.rotation_epsilon, at_least(0));
  v("noise_floor_step", c.noise_floor_step, at_least(0));
  v("kernel_factor", c.kernel_factor, above(0));
  v("point_to_point_fallback", c.point_to_point_fallback);
  v("min_correspondences", c.min_correspondences, at_least(6));
  v("hold_degenerate_directions", c.hold_degenerate_directions);
  v("degeneracy", c.degeneracy);
}

template <class V>
void describe(V& v, lidar::RelocalisationConfig& c) {
  v("max_gap", c.max_gap, above(0));
  v("sigma_factor", c.sigma_factor, above(0));
  v("typical_range", c.typical_range, above(0));
  v("min_search_distance", c.min_search_distance, above(0));
  v("max_search_distance", c.max_search_distance, above(0));
  v("min_fitness", c.min_fitness, closed(0, 1));
  v("global_registration", c.global_registration);
  v("max_global_offset", c.max_global_offset, above(0));
}

template <class V>
void describe(V& v, lidar::ScanToScanConfig& c) {
  v("keyframe_distance", c.keyframe_distance, at_least(0));
  v("keyframe_angle", c.keyframe_angle, at_least(0));
  v("max_correction", c.max_correction, above(0));
  v("max_correction_angle", c.max_correction_angle, above(0));
  v("icp_fallback", c.icp_fallback);
  v("registration", c.registration);
}

template <class V>
void describe(V& v, lidar::OdometryConfig& c) {
  v("mode", c.mode);
  v("min_range", c.min_range, at_least(0));
  v("max_range", c.max_range, above(0));
  v("deskew", c.deskew);
  v("reference_fraction", c.reference_fraction, closed(0, 1));
  v("frame_voxel_size", c.frame_voxel_size, above(0));
  v("registration_voxel_size", c.registration_voxel_size, above(0));
  v("map_update_distance", c.map_update_distance, at_least(0));
  v("map_update_angle", c.map_update_angle, at_least(0));
  v("map", c.map);
  v("threshold", c.threshold);
  v("icp", c.icp);
  v("min_points", c.min_points, at_least(1));
  v("covariance_scale", c.covariance_scale, above(0));
  v("min_position_sigma", c.min_position_sigma, at_least(0));
  v("min_rotation_sigma", c.min_rotation_sigma, at_least(0));
  v("degenerate_sigma", c.degenerate_sigma, above(0));
  v("relocalisation", c.relocalisation);
  v("scan_to_scan", c.scan_to_scan);
}

// --- direct visual odometry (vision/direct_odometry.hpp, point_selection.hpp)

template <class V>
void describe(V& v, vision::PointSelectionConfig& c) {
  v("target_points", c.target_points, at_least(1));
  v("region_size", c.region_size, at_least(1));
  v("threshold_offset", c.threshold_offset, at_least(0));
  v("second_pass_factor", c.second_pass_factor, closed(0, 1));
  v("border", c.border, at_least(0));
}

template <class V>
void describe(V& v, vision::DirectTrackingConfig& c) {
  v("huber_threshold", c.huber_threshold, above(0));
  v("outlier_threshold", c.outlier_threshold, above(0));
  v("iterations_fine", c.iterations_fine, at_least(1));
  v("iterations_coarse", c.iterations_coarse, at_least(1));
  v("affine_prior", c.affine_prior, at_least(0));
  v("max_rms", c.max_rms, above(0));
  v("min_inlier_ratio", c.min_inlier_ratio, closed(0, 1));
  v("min_points", c.min_points, at_least(1));
  v("max_gain_change", c.max_gain_change, above(0));
  v("min_contrast", c.min_contrast, at_least(0));
  v("rotation_prior_sigma", c.rotation_prior_sigma, Note{"<= 0: the prior only starts the rotation"});
  v("photometric_sigma", c.photometric_sigma, above(0));
  v("covariance_min_sigma", c.covariance_min_sigma, at_least(0));
  v("residual_correlation", c.residual_correlation, at_least(1));
}

template <class V>
void describe(V& v, vision::DirectInitConfig& c) {
  v("min_parallax", c.min_parallax, at_least(0));
  v("min_frames", c.min_frames, at_least(1));
  v("max_frames", c.max_frames, at_least(1));
  v("depth_prior_weight", c.depth_prior_weight, at_least(0));
  v("min_points", c.min_points, at_least(1));
}

template <class V>
void describe(V& v, vision::DirectDepthConfig& c) {
  v("intensity_sigma", c.intensity_sigma, above(0));
  v("max_search_steps", c.max_search_steps, at_least(1));
  v("max_search_rms", c.max_search_rms, above(0));
  v("mature_relative_sigma", c.mature_relative_sigma, above(0));
  v("max_relative_info", c.max_relative_info, above(0));
  v("propagated_info_factor", c.propagated_info_factor, closed(0, 1));
}

template <class V>
void describe(V& v, vision::DirectKeyframeConfig& c) {
  v("translation_flow", c.translation_flow, above(0));
  v("total_flow", c.total_flow, above(0));
  v("min_visible", c.min_visible, closed(0, 1));
  v("max_brightness_change", c.max_brightness_change, above(0));
}

template <class V>
void describe(V& v, vision::DirectWindowConfig& c) {
  v("enabled", c.enabled);
  v("max_keyframes", c.max_keyframes, at_least(2));
  v("iterations", c.iterations, at_least(0));
  v("max_points", c.max_points, at_least(1));
  v("huber_threshold", c.huber_threshold, above(0));
  v("gradient_weight_c", c.gradient_weight_c, above(0));
  v("outlier_threshold", c.outlier_threshold, above(0));
  v("min_visible_share", c.min_visible_share, closed(0, 1));
  v("max_brightness_change", c.max_brightness_change, above(0));
  v("first_pose_prior", c.first_pose_prior, above(0));
}

template <class V>
void describe(V& v, vision::DirectConfig& c) {
  v("pyramid_levels", c.pyramid_levels, closed(1, 8));
  v("selection", c.selection);
  v("tracking", c.tracking);
  v("init", c.init);
  v("depth", c.depth);
  v("keyframe", c.keyframe);
  v("window", c.window);
}

// --- INS and federated filter (ins/strapdown.hpp, ins/imu_noise.hpp, fusion/*.hpp)

template <class V>
void describe(V& v, ins::NavFrameConfig& c) {
  v("gravity_model", c.gravity_model);
  v("gravity_constant", c.gravity_constant, above(0));
  v("latitude_rad", c.latitude_rad, closed(-std::numbers::pi / 2, std::numbers::pi / 2));
  v("height_m", c.height_m);
  v("earth_rotation", c.earth_rotation);
}

template <class V>
void describe(V& v, ins::StrapdownConfig& c) {
  v("frame", c.frame);
  v("nominal_period", c.nominal_period, above(0));
  v("gap_factor", c.gap_factor, above(1));
  v("gyro_range", c.gyro_range, Note{"<= 0: no saturation check"});
  v("accel_range", c.accel_range, Note{"<= 0: no saturation check"});
  v("hold_vertical", c.hold_vertical);
}

template <class V>
void describe(V& v, ins::ImuNoise& c) {
  v("gyro_noise_density", c.gyro_noise_density, at_least(0));
  v("accel_noise_density", c.accel_noise_density, at_least(0));
  v("gyro_bias_random_walk", c.gyro_bias_random_walk, at_least(0));
  v("accel_bias_random_walk", c.accel_bias_random_walk, at_least(0));
  v("gyro_bias_correlation_time", c.gyro_bias_correlation_time, at_least(0));
  v("accel_bias_correlation_time", c.accel_bias_correlation_time, at_least(0));
}

template <class V>
void describe(V& v, fusion::InitialUncertainty& c) {
  v("position", c.position, at_least(0));
  v("velocity", c.velocity, at_least(0));
  v("tilt", c.tilt, at_least(0));
  v("heading", c.heading, at_least(0));
  v("accel_bias", c.accel_bias, at_least(0));
  v("gyro_bias", c.gyro_bias, at_least(0));
}

template <class V>
void describe(V& v, fusion::LidarErrorConfig& c) {
  v("drift_model", c.drift_model);
  v("tau", c.tau, above(0));
  v("position_drift_sigma", c.position_drift_sigma, at_least(0));
  v("velocity_drift_sigma", c.velocity_drift_sigma, above(0));
  v("attitude_drift_sigma", c.attitude_drift_sigma, at_least(0));
  v("position_walk", c.position_walk, at_least(0));
  v("heading_walk", c.heading_walk, at_least(0));
  v("distance_tau", c.distance_tau, Note{"<= 0: no decay"});
  v("position_noise", c.position_noise, at_least(0));
  v("velocity_noise", c.velocity_noise, at_least(0));
  v("attitude_noise", c.attitude_noise, at_least(0));
  v("initial_fraction", c.initial_fraction, at_least(0));
  v("degenerate_handling", c.degenerate_handling);
  v("degenerate_slide_speed", c.degenerate_slide_speed, at_least(0));
}

template <class V>
void describe(V& v, fusion::VisualErrorConfig& c) {
  v("scale_constant_sigma", c.scale_constant_sigma, at_least(0));
  v("scale_markov_sigma", c.scale_markov_sigma, at_least(0));
  v("scale_tau", c.scale_tau, above(0));
  v("velocity_noise", c.velocity_noise, at_least(0));
  v("max_scale_ratio", c.max_scale_ratio, Note{"<= 1: no scale test"});
  v("scale_test_window", c.scale_test_window, at_least(1));
  v("scale_test_min_speed", c.scale_test_min_speed, at_least(0));
}

template <class V>
void describe(V& v, fusion::OdometryErrorConfig& c) {
  v("calibration", c.calibration);
  v("scale_sigma", c.scale_sigma, above(0));
  v("mounting_yaw_sigma", c.mounting_yaw_sigma, above(0));
  v("velocity_noise", c.velocity_noise, above(0));
}

template <class V>
void describe(V& v, fusion::GnssErrorConfig& c) {
  v("axes", c.axes);
  v("bias_sigma", c.bias_sigma, above(0));
  v("bias_vertical_sigma", c.bias_vertical_sigma, above(0));
  v("bias_tau", c.bias_tau, above(0));
  v("frame_yaw_sigma", c.frame_yaw_sigma, above(0));
  v("position_noise", c.position_noise, above(0));
}

template <class V>
void describe(V& v, fusion::FaultDetectionConfig& c) {
  v("gate_probability", c.gate_probability, right_open(0, 1));
  v("window", c.window, at_least(1));
  v("window_probability", c.window_probability, open(0, 1));
  v("readmit_after", c.readmit_after, at_least(1));
}

template <class V>
void describe(V& v, fusion::MainFilterConfig& c) {
  v("classic_beta_lidar", c.classic_beta_lidar, open(0, 1));
  v("wls_window", c.wls_window, at_least(1));
  v("wls_decay", c.wls_decay, left_open(0, 1));
  v("hybrid_consistency_probability", c.hybrid_consistency_probability, open(0, 1));
  v("min_beta", c.min_beta, right_open(0, 1));
  v("split_local_states", c.split_local_states);
}

// The filter's settings as the navigator takes them: its mode is each method's (run.federated_mode
// for "federated"), its sensors and history the navigator's own.
template <class V>
void describe(V& v, fusion::NavigatorConfig& c) {
  v("error_model", c.error_model);
  v("strapdown", c.strapdown);
  v("imu_noise", c.imu_noise);
  v("initial", c.initial);
  v("lidar", c.lidar);
  v("visual", c.visual);
  v("odometry", c.odometry);
  v("gnss", c.gnss);
  v("faults", c.faults);
  v("main", c.main);
  v("max_fix_latency", c.max_fix_latency, at_least(0));
  v("attitude_sigma", c.attitude_sigma, above(0));
  v("zupt_sigma", c.zupt_sigma, above(0));
  v("nonholonomic_sigma", c.nonholonomic_sigma, above(0));
  v("van_loan_every_step", c.van_loan_every_step);
}

// --- the streaming navigator and the run (pipeline/navigator.hpp, pipeline/run.hpp)

template <class V>
void describe(V& v, VisualFrontEndConfig& c) {
  v("min_scale_path", c.min_scale_path, above(0));
  v("velocity_span", c.velocity_span, at_least(1));
  v("imu_rotation_prior", c.imu_rotation_prior);
  v("photometric_calibration", c.photometric_calibration);
  v("velocity_covariance", c.velocity_covariance);
  v("velocity_sigma_floor", c.velocity_sigma_floor, at_least(0));
}

template <class V>
void describe(V& v, NavigatorConfig& c) {
  v("use_imu", c.use_imu);
  v("use_lidar", c.use_lidar);
  v("use_camera", c.use_camera);
  v("use_odometry", c.use_odometry);
  v("use_gnss", c.use_gnss);
  v("imu_orientation", c.imu_orientation);
  v("imu_orientation_rate", c.imu_orientation_rate, above(0));
  v("gnss_alignment_distance", c.gnss_alignment_distance, above(0));
  v("output", c.output);
  v("reported_frame", c.reported_frame);
  v("visual_odometry", c.visual_odometry);
  v("filter", c.filter);
  v("lidar", c.lidar);
  v("direct", c.direct);
  v("visual", c.visual);
  v("nonholonomic_rate", c.nonholonomic_rate, at_least(0));
  v("closed_loop", c.closed_loop);
  v("max_latency", c.max_latency, at_least(0));
  v("sensors_in_order", c.sensors_in_order);
  v("silence_timeout", c.silence_timeout, above(0));
  v("gnss_silence_timeout", c.gnss_silence_timeout, above(0));
  v("output_covariance", c.output_covariance);
}

/// The `run` section: RunConfig without its navigator, which is a section of its own.
struct RunSection {
  RunConfig& c;
};

template <class V>
void describe(V& v, RunSection& s) {
  Choices modes;
  for (const auto& [mode, name] : EnumNames<fusion::MainFilterMode>::list()) modes.names.push_back(name);
  v("methods", s.c.methods);
  v("federated_mode", s.c.federated_mode, modes);
  v("output_rate", s.c.output_rate, above(0));
  v("metrics_rate", s.c.metrics_rate, above(0));
}

// --- registration and keypoints (registration/*.hpp, features/*.hpp)

template <class V>
void describe(V& v, registration::IcpConfig& c) {
  v("method", c.method);
  v("max_iterations", c.max_iterations, at_least(1));
  v("max_correspondence_distance", c.max_correspondence_distance, above(0));
  v("final_correspondence_distance", c.final_correspondence_distance, at_least(0));
  v("distance_rmse_factor", c.distance_rmse_factor, above(0));
  v("max_distance_shrink", c.max_distance_shrink, left_open(0, 1));
  v("translation_epsilon", c.translation_epsilon, at_least(0));
  v("rotation_epsilon", c.rotation_epsilon, at_least(0));
  v("noise_floor_step", c.noise_floor_step, at_least(0));
  v("kernel", c.kernel);
  v("kernel_scale", c.kernel_scale, above(0));
  v("min_correspondences", c.min_correspondences, at_least(6));
  v("min_fitness", c.min_fitness, closed(0, 1));
  v("min_close_fitness", c.min_close_fitness, closed(0, 1));
  v("fail_on_degenerate", c.fail_on_degenerate);
  v("degeneracy", c.degeneracy);
  v("local_search", c.local_search);
  v("local_search_motion", c.local_search_motion, above(0));
  v("coarse_stride", c.coarse_stride, at_least(1));
  v("coarse_min_points", c.coarse_min_points, at_least(0));
  v("num_threads", c.num_threads, at_least(1));
}

template <class V>
void describe(V& v, registration::RansacConfig& c) {
  v("inlier_threshold", c.inlier_threshold, above(0));
  v("edge_similarity", c.edge_similarity, open(0, 1));
  v("min_edge_length", c.min_edge_length, at_least(0));
  v("max_iterations", c.max_iterations, at_least(1));
  v("confidence", c.confidence, open(0, 1));
  v("min_inliers", c.min_inliers, at_least(3));
  v("seed", c.seed);
}

template <class V>
void describe(V& v, registration::MatchConfig& c) {
  v("ratio", c.ratio, left_open(0, 1));
  v("mutual", c.mutual);
  v("max_matches", c.max_matches, at_least(0));
}

template <class V>
void describe(V& v, features::VoxelSiftConfig& c) {
  v("voxel_size", c.voxel_size, above(0));
  v("base_scale", c.base_scale, above(0));
  v("levels", c.levels, closed(4, 8));
  v("mass", c.mass);
  v("kernel_extent", c.kernel_extent, closed(2, 4));
  v("scale_exponent", c.scale_exponent, closed(0, 4));
  v("contrast_threshold", c.contrast_threshold, at_least(0));
  v("edge_ratio", c.edge_ratio, at_least(1));
  v("max_offset", c.max_offset, above(0));
  v("align_grid", c.align_grid);
  v("max_voxels", c.max_voxels, at_least(1));
  v("describe", c.describe);
  v("descriptor_cell", c.descriptor_cell, at_least(0));
  v("descriptor_bins", c.descriptor_bins, closed(2, 32));
  v("viewpoint", c.viewpoint);
}

template <class V>
void describe(V& v, features::IssConfig& c) {
  v("salient_radius", c.salient_radius, at_least(0));
  v("non_max_radius", c.non_max_radius, at_least(0));
  v("density_radius", c.density_radius, at_least(0));
  v("gamma_21", c.gamma_21, left_open(0, 1));
  v("gamma_32", c.gamma_32, left_open(0, 1));
  v("min_neighbors", c.min_neighbors, at_least(1));
  v("weighting", c.weighting);
}

template <class V>
void describe(V& v, registration::PipelineConfig& c) {
  v("method", c.method);
  v("voxel_size", c.voxel_size, at_least(0));
  v("max_fine_points", c.max_fine_points, at_least(0));
  v("keypoints", c.keypoints);
  v("min_keypoints", c.min_keypoints, at_least(3));
  v("matching", c.matching);
  v("fallback_matching", c.fallback_matching);
  v("ransac", c.ransac);
  v("small_consensus_min_inliers", c.small_consensus_min_inliers, at_least(0));
  v("small_consensus_min_close_fitness", c.small_consensus_min_close_fitness, closed(0, 1));
  v("coarse_retry_scale", c.coarse_retry_scale, at_least(0));
  v("dense_retry_spacing", c.dense_retry_spacing, at_least(0));
  v("dense_retry_cell_scale", c.dense_retry_cell_scale, above(0));
  v("keypoint_icp", c.keypoint_icp);
  v("fine_icp", c.fine_icp);
  v("normal_neighbors", c.normal_neighbors, at_least(3));
}

template <class V>
void describe(V& v, FeaturesConfig& c) {
  v("method", c.method, Choices{{"voxel-sift", "iss"}});
  v("voxel_sift", c.voxel_sift);
  v("iss", c.iss);
}

/// The sections of a file, in file order.
template <class V>
void describe(V& v, ConfigFile& c) {
  RunSection run{c.run};
  v("run", run);
  v("navigator", c.run.navigator);
  v("registration", c.registration);
  v("features", c.features);
}

}  // namespace fednav::pipeline::config
