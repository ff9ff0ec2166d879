#pragma once
/// @file
/// The streaming navigator: what a robot runs. IMU samples, LiDAR scans and camera images go in as
/// they arrive, in any order within `max_latency`; after every IMU sample (or, without an IMU,
/// after every scan or frame) it gives the pose, velocity and covariance and each sensor's health,
/// computed from the data up to that instant only.
///
/// Inside, with the loop closed when the pose is fused:
///   IMU ─► strapdown INS ─► the fused state (fusion::FederatedNavigator)
///   scan ─► lidar::Odometry, de-skewed with the INS twist over the sweep and registered from the
///           fused prediction; after a gap or a failed check it re-localises in its local map with
///           a search as wide as the prediction's uncertainty (or, in the paper's mode,
///           lidar.mode = kPaper, registered to its keyframe scan by the Fig. 2 pipeline)
///           ─► LiDAR fix ─► sub-filter 1
///   image ─► VO tracked from the INS rotation since the previous image; each VO segment (between
///           initialisations) takes its metric scale from the fused path ─► velocity fix ─►
///           sub-filter 2
///   wheel odometry (nav_msgs/Odometry twist) ─► moved to the IMU with the mounting and the gyro
///           rate ─► body-velocity fix ─► sub-filter 3
///   GNSS fix (NavSatFix) ─► local ENU at the first fix ─► turned into the navigation frame once
///           the robot has moved gnss_alignment_distance ("GNSS frame" below) ─► sub-filter 4
///   IMU orientation (an AHRS's, when the messages carry one) ─► attitude fix of the common states
///
/// GNSS frame: the navigation frame is the INS's (the AHRS's reference, a magnetometer's north, or
/// yaw 0 at the start), not the receiver's ENU. The fixes are held back until both the fixes and
/// the INS have moved gnss_alignment_distance from the first fix; the yaw α₀ between the two frames
/// is then the 2D rotation that best maps the fixes' displacements onto the INS's over those held
/// fixes (least squares, weights |d|²), and p_nav = Rz(α₀) (p_enu − p_enu,0) + p_ins,0 (the INS's
/// antenna position at the first fix). The residual yaw and the first fix's error are states of
/// sub-filter 4 (fusion/measurements.hpp).
/// The sub-filters' χ² tests still refuse a fix that disagrees with the INS beyond their
/// covariance: a LiDAR pose that jumps is a fault, not a measurement.
///
/// Minimal use (examples/navigate.cpp is a complete program):
///
///     pipeline::Navigator nav(config, rig, start);
///     nav.set_output([](const pipeline::NavigatorOutput& out) { publish(out.state); });
///     for (auto& m : messages) nav.add(m);   // ImuSample, LidarScan or CameraFrame
///     nav.flush();                           // end of the recording

#include <fednav/core/nav_state.hpp>
#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/io/odometry_gnss.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/photometric_calibration.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace fednav::pipeline {

/// The sensors a navigator takes.
enum class Sensor { kImu = 0, kLidar = 1, kCamera = 2, kOdometry = 3, kGnss = 4 };
inline constexpr std::array<Sensor, 5> kAllSensors{Sensor::kImu, Sensor::kLidar, Sensor::kCamera, Sensor::kOdometry,
                                                   Sensor::kGnss};
/// The position of `sensor` in the per-sensor arrays (NavigatorOutput::health).
[[nodiscard]] constexpr std::size_t index(Sensor sensor) { return static_cast<std::size_t>(sensor); }
/// "imu", "lidar", "camera", "odometry", "gnss".
[[nodiscard]] const char* to_string(Sensor sensor);

/// Which pose the navigator reports.
enum class PoseSource {
  kFused,           ///< the corrected INS of the federated (or centralised) filter; needs the IMU
  kLidarOdometry,   ///< the LiDAR odometry alone
  kVisualOdometry,  ///< the VO alone, each segment scaled by the metric reference
};

/// Which visual odometry runs.
enum class VisualOdometryKind { kDirect, kOrb };

/// Which frame's pose the navigator reports.
enum class ReportedFrame {
  kBody,  ///< the body (IMU) frame
  /// the wheel odometry's child frame (base_link, SensorRig::T_body_odometry) when the rig gives
  /// it, the body frame otherwise: what a ROS robot calls its pose (REP 105)
  kWheelBase,
};

/// What the navigator does with an IMU's own orientation (add(const io::ImuOrientation&)).
enum class ImuOrientationUse {
  /// an attitude fix of the common states at up to imu_orientation_rate; the first message ties
  /// the AHRS's reference frame to the navigation frame by its yaw (R_nav_ref = Rz(ψ_ins − ψ_imu)),
  /// so a start from that same orientation (initial_state.hpp) has R_nav_ref = I
  kAiding,
  /// kAiding until the first GNSS fix arrives (with use_gnss). With position fixes the heading is
  /// observable from the motion, and an AHRS's magnetic heading (disturbed by steel, motors, the
  /// robot's own field) is a common-state measurement that fault detection cannot isolate: on
  /// the Husky bag it disagrees with the GNSS track by tens of metres (docs/fusion.md)
  kAidingWithoutGnss,
  kUnused,  ///< not used (refused as unused)
};

/// Settings of the visual front end around the VO.
struct VisualFrontEndConfig {
  /// m of metric path over which a VO segment's scale is fixed (> 0). Until then its poses use the
  /// running ratio of the paths so far and it gives no velocity fix.
  double min_scale_path = 0.5;
  /// Frames per velocity fix (≥ 1; 30 Hz camera, 3 → 10 Hz fixes).
  int velocity_span = 3;
  /// Give the VO the camera's rotation since the previous image from the IMU (the fused attitude
  /// when fusing, else the integrated gyro): the direct VO holds its rotation to it, which keeps
  /// its scale (vision/direct_odometry.hpp, rotation_prior_sigma).
  bool imu_rotation_prior = true;
  /// Correct each image by the camera's photometric calibration (SensorRig::photometric) and its
  /// exposure time (CameraFrame::exposure), when the recording gives them, before the VO
  /// (vision/photometric_calibration.hpp).
  bool photometric_calibration = true;
  /// Give each velocity fix the covariance propagated from the VO's pose covariances
  /// (FrameResult::covariance, the direct VO) through the span and the scale, plus the floor below;
  /// false, or a VO without one (ORB): sub-filter 2 uses filter.visual.velocity_noise. Off: on the
  /// simulated office (zigzag, seed 3, 140 s) it did not make the federated result better (mean /
  /// p95 0.0133 / 0.0195 m against 0.0135 / 0.0209 m, final and ATE slightly worse; with a 0.05 m/s
  /// floor 0.027 / 0.041 m), docs/fusion.md "Sub-filter 2's R".
  bool velocity_covariance = false;
  /// m/s, σ added in quadrature on each axis of a propagated velocity covariance: the errors the
  /// tracker's normal equations do not see (keyframe depths, the scale's wander), which are about
  /// the fixed σ of 0.15 m/s. ≥ 0.
  double velocity_sigma_floor = 0.15;
};

/// Everything the navigator needs to know; the defaults are what `fednav run` runs for the
/// "federated" method.
struct NavigatorConfig {
  bool use_imu = true;       ///< take IMU samples (others are refused as unused)
  bool use_lidar = true;     ///< take LiDAR scans
  bool use_camera = true;    ///< take camera images
  bool use_odometry = true;  ///< take wheel-odometry messages (sub-filter 3; a fused pose only)
  bool use_gnss = true;      ///< take GNSS fixes (sub-filter 4; a fused pose only)
  ImuOrientationUse imu_orientation = ImuOrientationUse::kAidingWithoutGnss;  ///< the IMU's own orientation, when given
  double imu_orientation_rate = 30.0;  ///< Hz, most attitude fixes per second (> 0)
  /// m the fixes and the INS must have moved from the first fix before the GNSS frame is tied
  /// (see "GNSS frame" above; > 0)
  double gnss_alignment_distance = 20.0;
  PoseSource output = PoseSource::kFused;
  ReportedFrame reported_frame = ReportedFrame::kWheelBase;  ///< body frame without an odometry mounting
  VisualOdometryKind visual_odometry = VisualOdometryKind::kDirect;
  /// The filters: main-filter mode, error models, fault detection. The pipeline's defaults: the
  /// hybrid main filter; the 15-state INS error model, whose accelerometer and gyro biases are in
  /// body axes (the paper's 12 states, eq. 8, hold them in navigation axes, where a body-fixed bias
  /// turns with the robot: after the zigzag's 90° corners the estimate is wrong by up to √2 times
  /// the bias, and a 10 s LiDAR gap right after a corner ended 0.9 m off instead of 0.4 m);
  /// sub-filter 2 modelled on the direct VO as measured on the simulated office
  /// (velocity errors of 0.07–0.15 m/s, median of 3-frame differences, so σ 0.15 m/s; a scale that
  /// wanders by tens of per cent over a minute, so Markov σ 0.3, τ 30 s); fixes accepted up to
  /// 60 ms from the INS time (a 3-frame velocity fix is stamped at its span's middle, 33 ms before
  /// it exists).
  fusion::NavigatorConfig filter = default_filter_config();
  lidar::OdometryConfig lidar;  ///< the LiDAR odometry
  vision::DirectConfig direct;  ///< the direct VO
  VisualFrontEndConfig visual;  ///< scale and velocity fixes of the VO
  /// Hz of the non-holonomic constraint (fusion::FederatedNavigator::add_nonholonomic): a wheeled
  /// ground robot does not slide sideways, which bounds the INS's drift while no sensor aids it
  /// (a LiDAR gap, a blind camera). 0 → off (hand-held sensors, drones). ≥ 0. Not applied while
  /// the wheel odometry runs (a message within silence_timeout): its fixes measure the sideways
  /// and vertical speeds (zero) in the wheel base's own axes, which need not be the IMU's.
  double nonholonomic_rate = 10.0;
  /// Feed the front ends with the fused prediction (scan guess and de-skew, re-localisation
  /// width). false: the LiDAR odometry runs on its constant-velocity model, as when alone.
  bool closed_loop = true;
  /// s a measurement may arrive after a later one and still be used; everything is processed
  /// this long after the newest time seen (≥ 0). Older data is refused with a reason.
  double max_latency = 0.1;
  /// Each sensor's messages arrive in stamp order (a ROS topic from one publisher), and a LiDAR's
  /// sweeps follow each other: a measurement is then processed as soon as every sensor in use has
  /// passed it (an IMU sample or image by its stamp, a scan by the end of its sweep), not
  /// max_latency after the newest, in the same order (a lower latency, the same result). Data
  /// older than its own sensor's last message is then refused; between sensors any order within
  /// max_latency still holds, and a sensor that has sent nothing yet, or is silent, holds the rest
  /// to max_latency.
  bool sensors_in_order = false;
  /// s without data after which a started sensor is reported silent (> 0).
  double silence_timeout = 0.5;
  /// s without a fix after which the GNSS is reported silent (> 0): receivers give 1–10 Hz.
  double gnss_silence_timeout = 2.5;
  /// Compute the state covariance for every output (NavigatorOutput::covariance).
  bool output_covariance = false;

  /// The filter settings described above.
  [[nodiscard]] static fusion::NavigatorConfig default_filter_config();
};

/// One member of the federation spread over processes (fusion/federation.hpp), from the
/// configuration `whole` of the one-process federated navigator: the main filter (kMainFilter:
/// the IMU alone and the common-state measurements, its sub-filters those `whole` uses), or the
/// sub-filter of `sensor` (kSubFilter: kLidar or kCamera, that sensor with its front end). Throws
/// fednav::Error for another role or sensor.
[[nodiscard]] NavigatorConfig federation_member(const NavigatorConfig& whole, fusion::FederationRole role,
                                                Sensor sensor = Sensor::kImu);

/// Where the sensors sit on the body and what the camera is.
struct SensorRig {
  std::optional<SE3> T_body_lidar;              ///< the LiDAR's mounting (none: no LiDAR)
  std::optional<SE3> T_body_camera;             ///< the camera's mounting (none: no camera)
  std::optional<vision::PinholeCamera> camera;  ///< its intrinsics
  /// Its response and vignette, when the recording gives them (exposure times come with each frame)
  std::optional<vision::PhotometricCalibration> photometric;
  /// The wheel odometry's child frame (base_link) in the body frame (none: the body frame itself)
  std::optional<SE3> T_body_odometry;
  std::optional<SE3> T_body_gnss;  ///< the GNSS antenna (none: at the body origin)
};

/// Where and when the navigator starts.
struct NavigatorStart {
  /// The INS after static alignment (attitude, gyro bias, position, time); its pose is also the
  /// start of the odometries. Without an IMU only pose and time are used.
  ins::InsState state;
};

/// The condition of one sensor's stream and front end.
enum class SensorState {
  kUnused,    ///< not in the configuration
  kWaiting,   ///< configured, nothing received yet
  kHealthy,   ///< data arriving and used
  kSilent,    ///< no data for longer than silence_timeout
  kLost,      ///< the front end could not use the latest data (registration failed, VO lost)
  kExcluded,  ///< fault detection keeps its sub-filter out of the fusion
};
/// "unused", "waiting", ...
[[nodiscard]] const char* to_string(SensorState state);

/// The health of one sensor.
struct SensorHealth {
  SensorState state = SensorState::kUnused;
  std::optional<Time> last_time;  ///< of the latest measurement taken
  std::size_t received = 0;       ///< measurements offered
  std::size_t refused = 0;        ///< refused (too late, unused sensor, bad data)
  std::string message;            ///< the latest front-end or filter remark
};

/// The navigator's answer after one step.
struct NavigatorOutput {
  Time time = 0.0;
  NavState state;  ///< pose and velocity of the body in the navigation frame
  /// Covariance of the INS errors (fusion::InsLayout order) when output_covariance and fused;
  /// else empty.
  Eigen::MatrixXd covariance;
  std::array<SensorHealth, kAllSensors.size()> health;  ///< by index(Sensor)
};

/// Why add() refused a measurement.
enum class AddOutcome {
  kAccepted,      ///< buffered
  kUnusedSensor,  ///< the configuration does not use this sensor
  kTooLate,       ///< older than the data already processed (beyond max_latency)
  kBadData,       ///< non-finite time or values, or an image that does not fit the camera
};

/// The answer of add().
struct AddResult {
  AddOutcome outcome = AddOutcome::kAccepted;
  std::string message;  ///< why not accepted
  [[nodiscard]] bool accepted() const { return outcome == AddOutcome::kAccepted; }
};

/// Counters and CPU time of a navigator.
struct NavigatorStats {
  std::size_t outputs = 0;
  std::size_t lidar_relocalisations = 0;  ///< scans registered by re-localisation
  std::size_t lidar_failures = 0;         ///< scans that could not be registered
  std::size_t lidar_icp_only = 0;         ///< paper mode: scans registered by the final ICP alone
  std::size_t visual_segments = 0;        ///< VO (re-)initialisations
  std::size_t visual_fixes = 0;           ///< velocity fixes given to the filter
  std::size_t visual_tracked = 0;         ///< frames the VO tracked
  std::size_t visual_frames = 0;          ///< frames the VO saw
  /// fixes kept out by fault detection, by sub-filter (fusion::index(fusion::SubFilterKind))
  std::array<std::size_t, fusion::kSubFilterCount> excluded_fixes{};
  std::size_t gnss_held = 0;             ///< GNSS fixes before the frame was tied (not fused)
  std::optional<double> gnss_frame_yaw;  ///< rad, α₀ of the GNSS frame once tied
  double seconds = 0.0;                  ///< thread CPU time spent inside add() and flush()
  std::vector<double> scan_seconds;      ///< CPU s of each scan (front end and filter update)
  std::vector<double> frame_seconds;     ///< CPU s of each image (front end and filter update)
};

/// The streaming navigator. Not thread-safe: one caller at a time.
class Navigator {
 public:
  /// Throws fednav::Error when the configuration is inconsistent (a fused pose without the IMU,
  /// a sensor without its rig entry, a setting out of range).
  Navigator(const NavigatorConfig& config, const SensorRig& rig, const NavigatorStart& start);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  /// Takes one measurement; what is due is processed at once (older than the newest time seen
  /// minus max_latency).
  AddResult add(const ImuSample& sample);
  AddResult add(LidarScan scan);
  AddResult add(CameraFrame frame);
  /// A wheel-odometry message: its twist (child-frame velocity) is used, its pose is not. Refused
  /// (kBadData) when the velocity is not finite.
  AddResult add(const io::OdometrySample& odometry);
  /// A GNSS fix (latitude, longitude, altitude, ENU covariance). Refused (kBadData) when not
  /// finite or the receiver had no fix.
  AddResult add(const io::GnssFix& fix);
  /// The IMU's own orientation (ImuOrientationUse). Refused (kBadData) when not finite.
  AddResult add(const io::ImuOrientation& orientation);
  /// The federation over processes (fusion/federation.hpp), with filter.role set:
  /// kMainFilter (the pipeline's own sensors all off but the IMU): a sub-filter's solution, fused
  /// at once at the INS time (or at the IMU sample of its time, still to come). kSubFilter (one
  /// sensor, no common-state constraints: nonholonomic_rate 0, imu_orientation kUnused): the main
  /// filter's reset, applied at the IMU sample of its time. Refused (kUnusedSensor) in another
  /// role, kBadData when the filter refuses it (its message says why).
  AddResult add(const fusion::LocalSolution& solution);
  AddResult add(const fusion::FusionReset& reset);
  /// The messages to send since the last call: the main filter's resets, a sub-filter's solutions.
  [[nodiscard]] std::vector<fusion::FusionReset> take_fusion_resets();
  [[nodiscard]] std::vector<fusion::LocalSolution> take_local_solutions();
  /// Processes everything still buffered (end of a recording).
  void flush();

  /// Called after every output step.
  void set_output(std::function<void(const NavigatorOutput&)> callback);

  /// The latest output.
  [[nodiscard]] const NavigatorOutput& latest() const;
  [[nodiscard]] const SensorHealth& health(Sensor sensor) const;
  [[nodiscard]] const NavigatorStats& stats() const;
  [[nodiscard]] const NavigatorConfig& config() const;
  /// The filter, when the pose is fused (for its counters and estimates); else null.
  [[nodiscard]] const fusion::FederatedNavigator* filter() const;
  /// The VO's metric scale of its current segment (metres per VO unit), when known.
  [[nodiscard]] std::optional<double> visual_scale() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::pipeline
