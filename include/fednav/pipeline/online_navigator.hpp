#pragma once
/// @file
/// The navigator as a robot runs it from power-on (what `fednav_node` wraps): measurements arrive
/// from separate drivers, each stream in order but the streams interleaved by transport; it waits
/// for the robot's still start, aligns on it, and then runs the streaming Navigator on the same
/// measurements in the same order as `fednav run` does on the recording, so that both give the
/// same poses.
///
///   arrivals ─► tie order: measurements at the same stamp are put in the recording's order (IMU,
///               LiDAR, camera) once a stamp `tie_window` newer has arrived
///            ─► before the start: buffered; the first still interval, once motion has ended it,
///               gives the static alignment (ins::align_static on the IMU so far); the heading and
///               position at the start come from the start references (add_start_reference: ground
///               truth, a map localisation) at that instant, as `fednav run` takes them from the
///               ground truth, else from `start_position` / `start_yaw`; the buffer then goes in as
///               `fednav run` feeds it (IMU after the still window's end, every scan and image)
///            ─► the Navigator (reorder buffer of max_latency, outputs after every IMU sample)
///
/// In a federation over processes a sub-filter starts from the main filter's reset instead of an
/// alignment of its own (add(const fusion::FusionReset&)).

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/ins/alignment.hpp>
#include <fednav/pipeline/navigator.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

namespace fednav::pipeline {

/// Settings of an online navigator.
struct OnlineNavigatorConfig {
  /// The navigator (sensors used, filters, max_latency). The IMU is required: the start is a
  /// static alignment.
  NavigatorConfig navigator;
  /// The still-start detection (its gravity is the IMU's |g|).
  ins::StillDetectorConfig still;
  /// m, position of the body at the start in the navigation frame (ENU), without start references.
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();
  /// rad, heading (Z-Y-X yaw, counter-clockwise from East) at the start; roll and pitch come from
  /// the levelling.
  double start_yaw = 0.0;
  /// s of stamps a measurement is held so that one at the same stamp arriving on another stream
  /// can be put before it (≥ 0; 0 holds only the newest stamp). Adds as much to the latency.
  double tie_window = 0.01;
  /// s of IMU data between two looks for the still start (> 0).
  double align_check_period = 0.5;
  /// s of IMU data a federation's main filter holds after its start until every sub-filter has sent
  /// its first solution (> 0): the sub-filters start from the main filter's first reset and then
  /// work off the data they held, and the main filter takes their solutions in time order with its
  /// own backlog, as one process would, instead of running that backlog on the IMU alone.
  double federation_start_wait = 5.0;
};

/// Where an online navigator stands.
enum class OnlinePhase {
  kWaitingForStill,  ///< buffering until the first still interval has ended
  kRunning,          ///< aligned; the navigator runs
};

/// The navigator from power-on. Not thread-safe: one caller at a time.
class OnlineNavigator {
 public:
  /// Throws fednav::Error when the configuration is inconsistent (as Navigator, or without the IMU).
  OnlineNavigator(const OnlineNavigatorConfig& config, const SensorRig& rig);
  ~OnlineNavigator();
  OnlineNavigator(const OnlineNavigator&) = delete;
  OnlineNavigator& operator=(const OnlineNavigator&) = delete;

  /// Takes one measurement. Refused at once: a non-finite time, a sensor the configuration does
  /// not use. After the start the Navigator's own refusals (too late, bad data) are reported
  /// through set_refusal, as they happen when the measurement leaves the tie order.
  AddResult add(const ImuSample& sample);
  AddResult add(LidarScan scan);
  AddResult add(CameraFrame frame);
  /// A pose of the body from an external reference, before the start (time-ordered; later ones are
  /// ignored). The start takes its heading and position interpolated at the alignment's end, or
  /// the first reference's when that instant is outside their span.
  void add_start_reference(const NavState& reference);
  /// The federation over processes (fusion/federation.hpp, Navigator::add). A sub-filter
  /// (navigator.filter.role kSubFilter) does not align: it starts from the first reset that
  /// follows its first IMU sample, at the main filter's state, and goes on as after an alignment;
  /// a start from a later reset than the main filter's first (a sub-filter started again) drops
  /// the scans and images older than the reset. A main filter takes solutions once running.
  /// Refused (kUnusedSensor) in another role; kTooLate for a solution before the start.
  AddResult add(const fusion::LocalSolution& solution);
  AddResult add(const fusion::FusionReset& reset);
  /// The messages to send since the last call (Navigator::take_fusion_resets, take_local_solutions).
  [[nodiscard]] std::vector<fusion::FusionReset> take_fusion_resets();
  [[nodiscard]] std::vector<fusion::LocalSolution> take_local_solutions();
  /// Releases everything held and processes it (end of a recording, or all sensors silent).
  void flush();

  /// Called after every output step of the navigator.
  void set_output(std::function<void(const NavigatorOutput&)> callback);
  /// Called when the navigator refuses a released measurement.
  void set_refusal(std::function<void(Sensor, const AddResult&)> callback);

  [[nodiscard]] OnlinePhase phase() const;
  /// The navigator once running, else null.
  [[nodiscard]] const Navigator* navigator() const;
  /// The start (the static alignment's end) once running.
  [[nodiscard]] std::optional<ins::InsState> start() const;
  /// A line for logs and diagnostics: the phase and what it waits for.
  [[nodiscard]] std::string status() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::pipeline
