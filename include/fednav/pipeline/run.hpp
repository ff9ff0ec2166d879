#pragma once
/// @file
/// `fednav run`: every requested method on one dataset (docs/design.md, "Command line").
/// Each method is a configuration of the streaming navigator (navigator.hpp) with its own front
/// ends, so what it reports is what a robot would have computed live; the dataset is read once
/// and every measurement is handed to each navigator in time order. The methods share the start
/// (static alignment). Methods whose sensors the dataset lacks are skipped with a note. Without
/// ground truth every trajectory is still produced, with no error figures.

#include <fednav/core/trajectory.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/pipeline/methods.hpp>
#include <fednav/pipeline/metrics.hpp>
#include <fednav/pipeline/navigator.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fednav::pipeline {

/// Settings of a run.
struct RunConfig {
  std::vector<Method> methods = all_methods();
  /// The settings every method starts from; each method then chooses its sensors, pose source,
  /// VO and main-filter mode (method_config).
  NavigatorConfig navigator;
  /// Main-filter mode of the "federated" and "federated-paper" methods: the paper's hybrid filter with its weights read
  /// as minimum-variance matrix weights ("hybrid", fusion/main_filter.hpp); "paper-wls" is eqs. 18–19 as printed, which
  /// diverges on the office paths (docs/fusion.md).
  std::string federated_mode = "hybrid";
  double output_rate = 20.0;   ///< Hz of the recorded trajectories (at most)
  double metrics_rate = 10.0;  ///< Hz of the error evaluation
};

/// The sensors' mountings and the camera's intrinsics of a dataset, as the navigator takes them.
[[nodiscard]] SensorRig sensor_rig(const io::Dataset& dataset);

/// The sensors a dataset has.
struct AvailableSensors {
  bool imu = false;
  bool lidar = false;
  bool camera = false;
  bool odometry = false;  ///< wheel odometry (Dataset::odometry())
  bool gnss = false;      ///< GNSS fixes (Dataset::gnss())
};

/// What a dataset has, as method_config takes it.
[[nodiscard]] AvailableSensors available_sensors(const io::Dataset& dataset);

/// The IMU's rate, gravity and noise figures (of a sensors.yaml) in the filter's settings; a figure
/// that is 0 (not given) leaves the default.
void apply_imu_info(const io::ImuInfo& imu, fusion::NavigatorConfig& config);

/// The navigator configuration of one method on a dataset with the given sensors: which sensors
/// it takes, which pose it reports, which VO and main-filter mode. Nothing when the dataset lacks
/// what the method needs; `why` then says what.
[[nodiscard]] std::optional<NavigatorConfig> method_config(Method method, const RunConfig& config,
                                                           const AvailableSensors& have, std::string& why);
/// As above for a dataset without wheel odometry and GNSS.
[[nodiscard]] std::optional<NavigatorConfig> method_config(Method method, const RunConfig& config, bool have_imu,
                                                           bool have_lidar, bool have_camera, std::string& why);

/// What one method produced.
struct MethodRun {
  Method method = Method::kIns;
  bool ran = false;                      ///< false: skipped, see `note`
  std::string note;                      ///< why skipped, or remarks (scale, exclusions, ...)
  Trajectory trajectory;                 ///< body poses in the navigation frame
  std::optional<MethodMetrics> metrics;  ///< with ground truth
  double seconds = 0.0;                  ///< CPU time of the method (front ends included, file reading not)
  double realtime_factor = 0.0;          ///< recording length / seconds
  NavigatorStats stats;                  ///< the navigator's counters
};

/// The result of a run.
struct RunResult {
  std::string dataset;             ///< the folder
  std::vector<MethodRun> methods;  ///< in the requested order
  std::vector<std::string> notes;  ///< about the dataset (missing files, absent sensors, alignment)
  double duration = 0.0;           ///< s of recording: the IMU's span, else the longest of the scans' or images'
  /// The settings the run was given (before the dataset's IMU figures): OUT/config.yaml and the
  /// "config" entry of metrics.json.
  RunConfig config;
};

/// Stage names and fractions for a progress display.
using StageProgress = std::function<void(const std::string& stage, double fraction)>;

/// Runs the methods on `dataset`. Throws fednav::Error when the dataset cannot be aligned (no IMU,
/// no still start); a method that fails is reported in its note, the others go on.
[[nodiscard]] RunResult run(const io::Dataset& dataset, const RunConfig& config = {},
                            const StageProgress& progress = nullptr);

/// The metrics object of docs/design.md: {"dataset", "methods": {name: {"mean", "p95", ...} or
/// {"skipped": note}}, "notes": [...], "config": the settings}. Serialised JSON text.
[[nodiscard]] std::string metrics_json(const RunResult& result);

/// Writes OUT/<method>.tum for every method that ran, OUT/metrics.json and OUT/config.yaml (the
/// settings, readable by read_run_config). Throws FileError.
void write_run(const RunResult& result, const std::string& out_dir);

}  // namespace fednav::pipeline
