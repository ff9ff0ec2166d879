#include <fednav/lidar/odometry.hpp>

#include "lidar/relocalise.hpp"

#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/core/order_statistics.hpp>
#include <fednav/lidar/deskew.hpp>
#include <fednav/lidar/scan_points.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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
  const RelocalisationConfig& r = c.relocalisation;
  if (!(r.max_gap > 0.0) || !(r.sigma_factor > 0.0) || !(r.typical_range > 0.0) || !(r.max_global_offset > 0.0))
    fail("relocalisation: max_gap, sigma_factor, typical_range and max_global_offset must be positive");
  if (!(r.min_search_distance > 0.0) || !(r.max_search_distance >= r.min_search_distance))
    fail("relocalisation: need 0 < min_search_distance <= max_search_distance");
  if (!(r.min_fitness >= 0.0 && r.min_fitness <= 1.0)) fail("relocalisation: min_fitness must be in [0, 1]");
}

// The largest finite point time offset of a sweep; nothing when it has no points.
std::optional<double> sweep_span(const LidarScan& scan) {
  std::optional<double> span;
  for (const LidarPoint& p : scan.points) {
    if (std::isfinite(p.time_offset)) span = std::max(span.value_or(0.0), static_cast<double>(p.time_offset));
  }
  return span;
}

// The scan prepared for registration: the guess and the de-skewed, subsampled points.
struct PreparedScan {
  double dt = 0.0;  // s since the previous scan (0 at the first)
  SE3 T_predicted;  // the guess
  Vector6d sweep_twist = Vector6d::Zero();
  double search_distance = 0.0;         // m, the prediction's 3σ displacement at typical range
  std::vector<SE3> alternatives;        // other guesses, when the motion model cannot be trusted
  double heading_search = 0.0;          // rad, the prediction's 3σ rotation
  std::vector<Eigen::Vector3d> frame;   // what enters the map (body frame; empty in the paper's mode)
  std::vector<Eigen::Vector3d> source;  // what is registered (body frame; the paper's mode: the keyframe too)
};

// The prediction turned about the world's vertical by multiples of kHeadingStep up to ±`search`
// (at most half a turn), nearest first: the coarse search converges from about a step's error, the
// heading of a ground vehicle is what an uncertain prediction gets most wrong.
std::vector<SE3> heading_hypotheses(const SE3& predicted, double search) {
  constexpr double kHeadingStep = 10.0 * M_PI / 180.0;
  std::vector<SE3> out;
  const int steps = static_cast<int>(std::min(search, M_PI) / kHeadingStep);
  for (int k = 1; k <= steps; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const SO3 turn = SO3::exp(Eigen::Vector3d(0.0, 0.0, sign * k * kHeadingStep));
      out.emplace_back(turn * predicted.rotation(), predicted.translation());
    }
  }
  return out;
}

// The guesses a re-localisation starts from: the prediction, the alternatives, the headings;
// and how it chooses between them.
std::pair<std::vector<SE3>, GuessChoice> relocalisation_guesses(const PreparedScan& scan) {
  std::vector<SE3> guesses{scan.T_predicted};
  guesses.insert(guesses.end(), scan.alternatives.begin(), scan.alternatives.end());
  const std::vector<SE3> headings = heading_hypotheses(scan.T_predicted, scan.heading_search);
  guesses.insert(guesses.end(), headings.begin(), headings.end());
  return {guesses, headings.empty() ? GuessChoice::kFirstAccepted : GuessChoice::kBestFitness};
}

}  // namespace

struct Odometry::Impl {
  OdometryConfig config;
  SE3 T_body_lidar;
  SE3 T_world_body0;
  VoxelMap map;
  ScanToScan keyframes;  // the paper's mode
  AdaptiveThreshold threshold;
  bool started = false;  // a scan has been processed
  bool lost = false;     // the last scan with points failed to register
  Time last_time = 0.0;
  SE3 last_pose;  // T_world_body at last_time
  Time last_registered_time = 0.0;
  SE3 last_registered_pose;             // T_world_body at last_registered_time
  std::deque<double> recent_intervals;  // s between the last scans, newest last
  Vector6d twist = Vector6d::Zero();    // body twist per second, for the constant-velocity model
  double span = 0.0;                    // time span of the last sweep with points (s)
  SE3 last_map_pose;                    // T_world_body of the last scan added to the map

  Impl(const OdometryConfig& c, const SE3& T_bl, const SE3& T0)
      : config(c),
        T_body_lidar(T_bl),
        T_world_body0(T0),
        map(c.map),
        keyframes(c.scan_to_scan, c.icp.degeneracy),
        threshold(c.threshold, c.max_range) {}

  OdometryResult process(const LidarScan& scan, const MotionPrediction* prediction);

 private:
  [[nodiscard]] SE3 guess(double dt, const MotionPrediction* prediction) const;
  [[nodiscard]] double typical_interval() const;
  [[nodiscard]] bool after_gap(Time time) const;
  [[nodiscard]] std::vector<SE3> alternative_guesses(Time time, const MotionPrediction* prediction) const;
  void note_interval(double dt);
  [[nodiscard]] PreparedScan prepare(const TimedPoints& points, double dt, const MotionPrediction* prediction,
                                     double reference_offset) const;
  [[nodiscard]] bool needs_relocalisation(const PreparedScan& scan) const;
  [[nodiscard]] bool accepted(const ScanToMapResult& reg) const;
  [[nodiscard]] bool paper() const { return config.mode == OdometryMode::kPaper; }
  [[nodiscard]] bool has_reference() const { return paper() ? keyframes.has_keyframe() : !map.empty(); }
  [[nodiscard]] std::size_t reference_points() const { return paper() ? keyframes.keyframe_size() : map.num_points(); }
  void initialise_map(OdometryResult& result) const;
  void take(const ScanToMapResult& reg, OdometryOutcome outcome, OdometryResult& result) const;
  bool register_to_map(const PreparedScan& scan, OdometryResult& result, std::string& why);
  bool register_to_keyframe(const PreparedScan& scan, OdometryResult& result, std::string& why) const;
  void update_reference(const PreparedScan& scan, const SE3& T_estimated);
  OdometryResult& reject(OdometryResult& result, const PreparedScan& scan, OdometryOutcome outcome,
                         const std::string& why, double cpu0);
  void accept(OdometryResult& result, const PreparedScan& scan, const SE3& T_estimated, double cpu0);
  [[nodiscard]] Matrix6d covariance(const ScanToMapResult& r) const;
};

// Σ = scale · σ² H⁻¹ with the eigenvalues of H floored (an unconstrained direction gets a large,
// finite variance), plus the configured floors.
Matrix6d Odometry::Impl::covariance(const ScanToMapResult& r) const {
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

// The prediction given, else constant velocity; the initial pose at the first scan.
SE3 Odometry::Impl::guess(double dt, const MotionPrediction* prediction) const {
  if (prediction) return prediction->T_world_body;
  if (started) return last_pose * SE3::exp(dt * twist);
  return T_world_body0;
}

// The median of the recent intervals between scans (0 before the second scan).
double Odometry::Impl::typical_interval() const {
  std::vector<double> v(recent_intervals.begin(), recent_intervals.end());
  return upper_median(v, 0.0);
}

// More than max_gap since the last registered scan.
bool Odometry::Impl::after_gap(Time time) const { return time - last_registered_time > config.relocalisation.max_gap; }

void Odometry::Impl::note_interval(double dt) {
  constexpr std::size_t kIntervals = 10;
  if (!(dt > 0.0)) return;
  recent_intervals.push_back(dt);
  if (recent_intervals.size() > kIntervals) recent_intervals.pop_front();
}

// Without a prediction, after a gap or a failure the constant-velocity extrapolation may be far
// off (a robot that stopped for the interval is extrapolated at its earlier speed): the last
// registered pose (no motion since) and that pose moved by one typical interval at the last
// twist are tried as well.
std::vector<SE3> Odometry::Impl::alternative_guesses(Time time, const MotionPrediction* prediction) const {
  if (prediction || !started || !(lost || after_gap(time))) return {};
  return {last_registered_pose, last_registered_pose * SE3::exp(typical_interval() * twist)};
}

PreparedScan Odometry::Impl::prepare(const TimedPoints& points, double dt, const MotionPrediction* prediction,
                                     double reference_offset) const {
  const OdometryConfig& c = config;
  PreparedScan s;
  s.dt = dt;
  s.T_predicted = guess(dt, prediction);
  s.alternatives = alternative_guesses(last_time + dt, prediction);
  // The motion over this sweep: the caller's twist, else that from the last pose to the guess.
  if (prediction && prediction->twist_body) {
    s.sweep_twist = *prediction->twist_body;
  } else if (started) {
    s.sweep_twist = body_twist(last_pose, s.T_predicted, dt);
  }
  if (prediction) {
    const RelocalisationConfig& r = c.relocalisation;
    s.search_distance = r.sigma_factor * (prediction->position_sigma + prediction->rotation_sigma * r.typical_range);
    s.heading_search = r.sigma_factor * prediction->rotation_sigma;
  }
  const std::vector<Eigen::Vector3d> body =
      deskew(points.points, points.times, T_body_lidar, c.deskew ? s.sweep_twist : Vector6d::Zero(), reference_offset);
  if (paper()) {
    s.source = keyframes.downsample(body);
    return s;
  }
  s.frame = voxel_subsample(body, c.frame_voxel_size);
  s.source = voxel_subsample(s.frame, c.registration_voxel_size);
  return s;
}

// After a gap, a failure, or a prediction too uncertain for the tracking threshold.
bool Odometry::Impl::needs_relocalisation(const PreparedScan& scan) const {
  if (lost) return true;
  if (started && scan.dt > 0.0 && scan.T_predicted.translation().allFinite() && after_gap(last_time + scan.dt))
    return true;
  return scan.search_distance > threshold.threshold();
}

bool Odometry::Impl::accepted(const ScanToMapResult& reg) const {
  return reg.ok && reg.fitness >= config.relocalisation.min_fitness;
}

void Odometry::Impl::initialise_map(OdometryResult& result) const {
  result.outcome = OdometryOutcome::kMapInitialised;
  result.status = "ok: map initialised";
  result.covariance.setZero();
  result.covariance.diagonal().head<3>().setConstant(config.min_position_sigma * config.min_position_sigma);
  result.covariance.diagonal().tail<3>().setConstant(config.min_rotation_sigma * config.min_rotation_sigma);
  result.degeneracy = 1.0;
}

// The registration's part of `result`: pose, covariance, degeneracy, counters, status.
void Odometry::Impl::take(const ScanToMapResult& reg, OdometryOutcome outcome, OdometryResult& result) const {
  result.outcome = outcome;
  result.T_world_body = reg.T_world_body;
  result.iterations = reg.iterations;
  result.correspondences = reg.correspondences;
  result.planar_correspondences = reg.planar;
  result.covariance = covariance(reg);
  result.degeneracy_detail = reg.degeneracy;
  const Eigen::Vector3d& l = reg.degeneracy.translation_eigenvalues;
  result.degeneracy = l(2) > 0.0 ? l(0) / l(2) : 0.0;
  result.degenerate = !reg.degeneracy_reason.empty();
  result.status = outcome == OdometryOutcome::kTracked ? "ok" : std::string("ok: ") + to_string(outcome);
  if (result.degenerate) result.status += ", " + reg.degeneracy_reason;
  if (!reg.converged) result.status += " (iteration cap reached)";
}

// Tracking from the guess, and re-localisation when tracking is not possible or fails its checks.
// Fills the registration's part of `result`; false (with `why`) when nothing was accepted.
bool Odometry::Impl::register_to_map(const PreparedScan& scan, OdometryResult& result, std::string& why) {
  const ScanToMapConfig& icp = config.icp;
  const double tracking_distance = threshold.threshold();
  result.correspondence_distance = tracking_distance;
  std::optional<ScanToMapResult> reg;
  OdometryOutcome outcome = OdometryOutcome::kTracked;
  if (!needs_relocalisation(scan)) {
    ScanToMapResult tracked = register_scan(scan.source, map, scan.T_predicted, tracking_distance, icp);
    if (accepted(tracked)) {
      reg = std::move(tracked);
    } else {
      why = tracked.ok ? "tracking: " + std::to_string(tracked.fitness) + " of the points paired" : tracked.failure;
    }
  }
  if (!reg) {
    const double wide =
        std::clamp(std::max(scan.search_distance, 2.0 * tracking_distance), config.relocalisation.min_search_distance,
                   config.relocalisation.max_search_distance);
    const auto [guesses, choice] = relocalisation_guesses(scan);
    Relocalisation found = relocalise(scan.source, map, guesses, choice, wide, tracking_distance, config);
    if (!found.result || !accepted(*found.result)) {
      why += (why.empty() ? "" : "; ") + found.failure;
      return false;
    }
    reg = std::move(*found.result);
    outcome = found.global ? OdometryOutcome::kRelocalisedGlobal : OdometryOutcome::kRelocalised;
  }
  take(*reg, outcome, result);
  // Only a tracking correction measures how good the motion model is.
  if (outcome == OdometryOutcome::kTracked) {
    const double motion = started ? (last_pose.inverse() * reg->T_world_body).translation().norm() : 0.0;
    threshold.update(scan.T_predicted.inverse() * reg->T_world_body, motion);
  }
  return true;
}

// The paper's mode: the Fig. 2 pipeline against the keyframe from the guess (scan_to_scan.hpp).
bool Odometry::Impl::register_to_keyframe(const PreparedScan& scan, OdometryResult& result, std::string& why) const {
  const ScanToScanResult r = keyframes.register_scan(scan.source, scan.T_predicted, scan.search_distance);
  if (r.stage == ScanToScanStage::kFailed) {
    why = r.registration.failure;
    return false;
  }
  take(r.registration,
       r.stage == ScanToScanStage::kKeypoints ? OdometryOutcome::kTracked : OdometryOutcome::kTrackedByIcp, result);
  return true;
}

// Keep predicting: the state moves on to the guess, the map is left alone.
OdometryResult& Odometry::Impl::reject(OdometryResult& result, const PreparedScan& scan, OdometryOutcome outcome,
                                       const std::string& why, double cpu0) {
  result.T_world_body = scan.T_predicted;
  result.velocity_world = scan.T_predicted.rotation() * scan.sweep_twist.head<3>();
  result.outcome = outcome;
  result.status = why;
  result.covariance = Matrix6d::Identity();
  if (started) twist = scan.sweep_twist;
  note_interval(scan.dt);
  last_pose = scan.T_predicted;
  last_time = result.time;
  started = true;
  result.map_points = reference_points();
  result.seconds = thread_cpu_seconds() - cpu0;
  return result;
}

// The map takes the scan after enough motion since the last one it took (see
// map_update_distance); the first scan always (the map is empty then). The paper's mode: the
// scan becomes the keyframe after enough motion since it (ScanToScanConfig).
void Odometry::Impl::update_reference(const PreparedScan& scan, const SE3& T_estimated) {
  if (paper()) {
    (void)keyframes.offer_keyframe(scan.source, T_estimated);
    return;
  }
  const SE3 since_map = last_map_pose.inverse() * T_estimated;
  if (map.empty() || since_map.translation().norm() >= config.map_update_distance ||
      since_map.rotation().angle() >= config.map_update_angle) {
    map.add(transformed(scan.frame, T_estimated));
    last_map_pose = T_estimated;
  }
  map.crop(T_estimated.translation());
}

void Odometry::Impl::accept(OdometryResult& result, const PreparedScan& scan, const SE3& T_estimated, double cpu0) {
  update_reference(scan, T_estimated);
  if (started && scan.dt > 0.0) {
    twist = body_twist(last_pose, T_estimated, scan.dt);
    result.velocity_world = (T_estimated.translation() - last_pose.translation()) / scan.dt;
    result.velocity_valid = !lost && !after_gap(result.time);
  }
  note_interval(scan.dt);
  last_pose = T_estimated;
  last_time = result.time;
  last_registered_time = result.time;
  last_registered_pose = T_estimated;
  started = true;
  lost = false;
  result.T_world_body = T_estimated;
  result.valid = true;
  result.map_points = reference_points();
  result.seconds = thread_cpu_seconds() - cpu0;
}

OdometryResult Odometry::Impl::process(const LidarScan& scan, const MotionPrediction* prediction) {
  const double cpu0 = thread_cpu_seconds();
  const OdometryConfig& c = config;
  OdometryResult result;
  if (const std::optional<double> s = sweep_span(scan)) span = *s;
  const double reference_offset = c.reference_fraction * span;
  result.time = scan.time + reference_offset;
  if (started && !(result.time > last_time)) {
    result.T_world_body = last_pose;
    result.outcome = OdometryOutcome::kNotAfterPrevious;
    result.status = "scan time " + std::to_string(result.time) + " s is not after the previous scan's " +
                    std::to_string(last_time) + " s";
    result.seconds = thread_cpu_seconds() - cpu0;
    return result;
  }
  const double dt = started ? result.time - last_time : 0.0;
  const TimedPoints points = scan_points(scan, c.min_range, c.max_range);
  result.input_points = points.points.size();
  const PreparedScan prepared = prepare(points, dt, prediction, reference_offset);
  if (points.points.size() < c.min_points) {
    return reject(result, prepared, OdometryOutcome::kTooFewPoints,
                  "too few points: " + std::to_string(points.points.size()) + " returns within " +
                      std::to_string(c.min_range) + "-" + std::to_string(c.max_range) + " m (" +
                      std::to_string(scan.points.size()) + " in the scan), need " + std::to_string(c.min_points),
                  cpu0);
  }
  result.registered_points = prepared.source.size();
  SE3 T_estimated = prepared.T_predicted;
  if (!has_reference()) {
    initialise_map(result);
  } else {
    std::string why;
    if (!(paper() ? register_to_keyframe(prepared, result, why) : register_to_map(prepared, result, why))) {
      lost = true;
      return reject(result, prepared, OdometryOutcome::kFailed, "registration failed: " + why, cpu0);
    }
    T_estimated = result.T_world_body;
  }
  accept(result, prepared, T_estimated, cpu0);
  return result;
}

Odometry::Odometry(const OdometryConfig& config, const SE3& T_body_lidar, const SE3& T_world_body0) {
  check(config);
  impl_ = std::make_unique<Impl>(config, T_body_lidar, T_world_body0);
}

Odometry::~Odometry() = default;
Odometry::Odometry(Odometry&&) noexcept = default;
Odometry& Odometry::operator=(Odometry&&) noexcept = default;

Time Odometry::reference_time(const LidarScan& scan) const {
  return scan.time + impl_->config.reference_fraction * sweep_span(scan).value_or(impl_->span);
}

Time Odometry::sweep_end(const LidarScan& scan) const { return scan.time + sweep_span(scan).value_or(impl_->span); }

std::vector<Eigen::Vector3d> Odometry::map_points() const { return impl_->map.points(); }
const OdometryConfig& Odometry::config() const { return impl_->config; }

OdometryResult Odometry::process(const LidarScan& scan, const std::optional<SE3>& predicted_T_world_body) {
  if (!predicted_T_world_body) return impl_->process(scan, nullptr);
  MotionPrediction prediction;
  prediction.T_world_body = *predicted_T_world_body;
  return impl_->process(scan, &prediction);
}

OdometryResult Odometry::process(const LidarScan& scan, const MotionPrediction& prediction) {
  return impl_->process(scan, &prediction);
}

const char* to_string(OdometryOutcome outcome) {
  switch (outcome) {
    case OdometryOutcome::kTracked:
      return "tracked";
    case OdometryOutcome::kMapInitialised:
      return "map initialised";
    case OdometryOutcome::kRelocalised:
      return "relocalised";
    case OdometryOutcome::kRelocalisedGlobal:
      return "relocalised globally";
    case OdometryOutcome::kTrackedByIcp:
      return "tracked by ICP alone";
    case OdometryOutcome::kTooFewPoints:
      return "too few points";
    case OdometryOutcome::kNotAfterPrevious:
      return "not after the previous scan";
    case OdometryOutcome::kFailed:
      return "failed";
  }
  return "?";
}

}  // namespace fednav::lidar
