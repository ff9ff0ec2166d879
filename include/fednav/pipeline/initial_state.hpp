#pragma once
/// @file
/// Where every method starts: the robot stands still at a known pose (docs/design.md: errors are
/// measured with no alignment because the start is known). Static alignment levels the INS and
/// estimates the gyro bias on the first still interval; the heading and position come from the
/// ground truth's first pose when the dataset has one (the known start), otherwise from the
/// magnetometer (heading) and the origin. A dataset without an IMU starts at its first scan or image.
///
/// A recording that starts moving has no still window (a robot's log cut from a longer run). The
/// fallback rule, in order (StartOptions::moving_start):
///   1. the IMU reports its own orientation (an AHRS, Dataset::imu_orientation()): the attitude at
///      the first IMU sample is that orientation, so the navigation frame is the AHRS's reference
///      frame (z up, its heading reference); gyro bias 0;
///   2. otherwise roll and pitch from the mean specific force over the first `levelling_window`
///      s (the robot's own acceleration tilts this by about |a|/g), yaw 0 (it defines the frame);
///      gyro bias 0.
/// With ground truth, its yaw and position at the start replace these, as for a static start.
/// In both the velocity is the wheel odometry's at the start when the dataset has one (its
/// mounting from Dataset::sensors().odometry), else 0; the start is then flagged `moving`, and
/// `fednav run` widens the prior of the INS errors (moving_start_uncertainty).

#include <fednav/core/nav_state.hpp>
#include <fednav/core/time.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/ins/alignment.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/io/dataset.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fednav::pipeline {

/// How the start was found.
enum class StartKind {
  kStaticAlignment,  ///< levelled on a still window, gyro bias estimated there
  kImuOrientation,   ///< no still window: the IMU's own orientation at the first sample (rule 1)
  kMovingLevelling,  ///< no still window, no orientation: roll, pitch from the mean specific force (rule 2)
  kNoImu,            ///< no IMU: the ground truth's pose or the origin
};

/// What to do when the IMU data has no still window.
enum class MovingStart {
  kFallback,  ///< the rule above
  kRefuse,    ///< throw, as static alignment does
};

/// Settings of the start.
struct StartOptions {
  ins::StillDetectorConfig still;  ///< the still detector of static alignment
  MovingStart moving_start = MovingStart::kFallback;
  double levelling_window = 1.0;  ///< s of specific force averaged by rule 2 (> 0)
  /// s of IMU data, from the first sample, searched for the still window: the start of a recording,
  /// read without holding the rest of it.
  double still_search = 300.0;
};

/// The start of every method.
struct InitialState {
  ins::InsState state;             ///< at the end of the still window (v = 0), or at the first IMU sample
  ins::TimeInterval still_window;  ///< the interval the levelling used (empty for a moving start)
  std::string heading_source;      ///< "groundtruth", "magnetometer", "imu orientation" or "none (yaw 0)"
  std::string position_source;     ///< "groundtruth" or "origin"
  StartKind kind = StartKind::kStaticAlignment;
  std::string note;  ///< why a moving start was taken, what it used
};

/// Aligns on the dataset's IMU (its first StartOptions::still_search seconds). Without an IMU, the start is the ground
/// truth's pose (else the origin, yaw 0) just before the first scan or image. Throws fednav::Error (naming the dataset
/// folder) when it has no sensor data at all, or an IMU without a still interval and
/// MovingStart::kRefuse.
[[nodiscard]] InitialState initial_state(const io::Dataset& dataset, const StartOptions& options = {});

/// The prior of the INS errors for a start that was not levelled on a still window: the gyro bias
/// is unknown (σ 0.01 rad/s, a MEMS gyro's turn-on bias), the tilt as good as the AHRS says
/// (σ 0.035 rad, 2°) or as the robot's acceleration allows (σ 0.05 rad), the heading as the AHRS
/// (0.035 rad) or known by definition (yaw 0 defines the frame: 0.02 rad), the velocity σ
/// 0.1 m/s (from the odometry) or 0.5 m/s; `base` gives the rest.
[[nodiscard]] fusion::InitialUncertainty moving_start_uncertainty(const InitialState& start, bool velocity_known,
                                                                  const fusion::InitialUncertainty& base);

/// The state at `t` interpolated between the two of `states` (time-ordered) around it: pose on SE(3),
/// velocity linearly; nothing outside their span.
[[nodiscard]] std::optional<NavState> state_at(const std::vector<NavState>& states, Time t);

/// Interpolated ground-truth pose at `t` (nothing outside its span or without ground truth). Holds the
/// dataset's ground truth in memory (Dataset::groundtruth()), for tools and tests.
[[nodiscard]] std::optional<NavState> groundtruth_at(const io::Dataset& dataset, Time t);

}  // namespace fednav::pipeline
