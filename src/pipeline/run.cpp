#include <fednav/core/error.hpp>
#include <fednav/fusion/main_filter.hpp>
#include <fednav/io/trajectory_io.hpp>
#include <fednav/pipeline/filter_runs.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace fednav::pipeline {
namespace {

bool wants(const RunConfig& config, const std::function<bool(Method)>& predicate) {
  return std::any_of(config.methods.begin(), config.methods.end(), predicate);
}

fusion::MainFilterMode filter_mode(Method method, const RunConfig& config) {
  switch (method) {
    case Method::kFederated: return fusion::parse_main_filter_mode(config.federated_mode);
    case Method::kFederatedAdaptive: return fusion::MainFilterMode::kAdaptive;
    case Method::kCentralized: return fusion::MainFilterMode::kCentralized;
    default: return fusion::MainFilterMode::kClassic;  // classic, and lidar-ins (one sub-filter: β = 1)
  }
}

// The front ends' outputs, computed once.
struct FrontEnds {
  std::optional<LidarRun> lidar;
  std::optional<VisualRun> direct, orb;
  std::optional<FilterRun> free_ins;
};

Progress stage(const StageProgress& progress, const std::string& name) {
  if (!progress) return nullptr;
  return [progress, name](double f) { progress(name, f); };
}

FrontEnds run_front_ends(const io::Dataset& dataset, const RunConfig& config, const InitialState& init,
                         const StageProgress& progress, std::vector<std::string>& notes) {
  FrontEnds fe;
  const SE3 T_nav_body0(init.state.R_nav_body, init.state.p_nav);
  const bool have_lidar = dataset.sensors().lidar && !dataset.lidar_index().empty();
  const bool have_camera = dataset.sensors().camera && !dataset.camera_index().empty();
  if (!have_lidar) notes.push_back("no LiDAR scans: LiDAR methods skipped, filters run without sub-filter 1");
  if (!have_camera) notes.push_back("no camera frames: visual methods skipped, filters run without sub-filter 2");

  fe.free_ins = run_free_ins(dataset, init.state, config.output_rate);
  if (have_lidar && wants(config, [](Method m) { return needs_lidar(m) || is_filter(m); }))
    fe.lidar = run_lidar(dataset, config.lidar, T_nav_body0, stage(progress, "lidar odometry"));
  // The VO's metric reference: the LiDAR odometry, or the free INS over its first seconds.
  const Trajectory& reference = fe.lidar ? fe.lidar->trajectory : fe.free_ins->trajectory;
  if (have_camera && wants(config, [](Method m) { return m == Method::kVisual || is_filter(m); })) {
    auto vo = vision::make_direct_odometry(camera_model(dataset));
    fe.direct = run_visual(dataset, *vo, T_nav_body0, reference, config.visual, stage(progress, "direct VO"));
  }
  if (have_camera && wants(config, [](Method m) { return m == Method::kVisualOrb; })) {
    auto vo = vision::make_orb_odometry(camera_model(dataset));
    fe.orb = run_visual(dataset, *vo, T_nav_body0, reference, config.visual, stage(progress, "ORB VO"));
  }
  return fe;
}

std::string visual_note(const VisualRun& v) {
  return fmt::format("{} VO: {} of {} frames tracked, scale {} ({:.4g} m per unit), {} velocity fixes", v.method,
                     v.tracked, v.frames.size(), v.scale_known ? "from the reference" : "unknown", v.scale,
                     v.fixes.size());
}

MethodRun skipped(Method method, const std::string& why) {
  MethodRun r;
  r.method = method;
  r.note = "skipped: " + why;
  return r;
}

MethodRun run_method(Method method, const io::Dataset& dataset, const RunConfig& config, const InitialState& init,
                     const FrontEnds& fe) {
  MethodRun r;
  r.method = method;
  if (method == Method::kIns) {
    r.trajectory = fe.free_ins->trajectory;
    r.seconds = fe.free_ins->seconds;
    r.note = "free inertial from the static alignment, no aiding";
  } else if (method == Method::kLidar) {
    if (!fe.lidar) return skipped(method, "no LiDAR scans");
    r.trajectory = fe.lidar->trajectory;
    r.seconds = fe.lidar->seconds;
    r.note = fmt::format("{} of {} scans registered, {} flagged degenerate", fe.lidar->fixes.size(),
                         fe.lidar->results.size(), fe.lidar->degenerate);
  } else if (method == Method::kVisual || method == Method::kVisualOrb) {
    const auto& v = method == Method::kVisual ? fe.direct : fe.orb;
    if (!v) return skipped(method, "no camera frames");
    r.trajectory = v->trajectory;
    r.seconds = v->seconds;
    r.note = visual_note(*v);
  } else {
    const bool lidar = fe.lidar.has_value();
    const bool visual = fe.direct.has_value() && method != Method::kLidarIns;
    if (method == Method::kLidarIns && !lidar) return skipped(method, "no LiDAR scans");
    if (!lidar && !visual) return skipped(method, "no aiding sensor (LiDAR or camera)");
    fusion::NavigatorConfig nc = navigator_config(dataset, filter_mode(method, config));
    nc.use_lidar = lidar;
    nc.use_visual = visual;
    static const std::vector<fusion::LidarFix> no_lidar;
    static const std::vector<fusion::VisualFix> no_visual;
    const FilterRun f = run_navigator(dataset, nc, init.state, lidar ? fe.lidar->fixes : no_lidar,
                                      visual ? fe.direct->fixes : no_visual, config.output_rate);
    r.trajectory = f.trajectory;
    r.seconds = f.seconds + (lidar ? fe.lidar->seconds : 0.0) + (visual ? fe.direct->seconds : 0.0);
    r.note = fmt::format("mode {}; fixes used LiDAR {}/{}, VO {}/{}; excluded by fault detection LiDAR {}, VO {}",
                         fusion::to_string(nc.mode), f.stats.updates[0], f.stats.fixes[0], f.stats.updates[1],
                         f.stats.fixes[1], f.excluded_fixes[0], f.excluded_fixes[1]);
    if (visual) r.note += fmt::format("; scale error {:.3f}", f.scale_error);
  }
  r.ran = true;
  if (!dataset.groundtruth().empty() && r.trajectory.size() >= 3) {
    const bool sim3 = method == Method::kVisual || method == Method::kVisualOrb;
    try {
      r.metrics = compute_metrics(dataset.groundtruth(), r.trajectory, sim3, config.metrics_rate);
    } catch (const Error& e) {
      r.note += std::string("; no error figures: ") + e.what();
    }
  }
  return r;
}

nlohmann::json statistics_json(const eval::ErrorStatistics& s) {
  return {{"mean", s.mean}, {"p95", s.p95}, {"rmse", s.rmse}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max}, {"count", s.count}};
}

}  // namespace

RunResult run(const io::Dataset& dataset, const RunConfig& config, const StageProgress& progress) {
  if (config.methods.empty()) throw Error("run: no method requested");
  RunResult result;
  result.dataset = dataset.root();
  result.notes = dataset.notes();
  if (!dataset.imu().empty()) result.duration = dataset.imu().back().time - dataset.imu().front().time;
  const InitialState init = initial_state(dataset);
  result.notes.push_back(fmt::format("start at t = {:.3f} s after a still window of {:.1f} s; heading from {}, "
                                     "position from {}",
                                     init.state.time, init.still_window.duration(), init.heading_source,
                                     init.position_source));
  if (dataset.groundtruth().empty()) result.notes.push_back("no ground truth: trajectories only, no error figures");
  const FrontEnds fe = run_front_ends(dataset, config, init, progress, result.notes);
  for (std::size_t i = 0; i < config.methods.size(); ++i) {
    if (progress) progress("filters", static_cast<double>(i) / static_cast<double>(config.methods.size()));
    try {
      result.methods.push_back(run_method(config.methods[i], dataset, config, init, fe));
    } catch (const Error& e) {
      MethodRun failed;
      failed.method = config.methods[i];
      failed.note = std::string("failed: ") + e.what();
      result.methods.push_back(std::move(failed));
    }
  }
  if (progress) progress("filters", 1.0);
  return result;
}

std::string metrics_json(const RunResult& result) {
  nlohmann::json methods = nlohmann::json::object();
  for (const MethodRun& m : result.methods) {
    nlohmann::json j;
    j["ran"] = m.ran;
    j["note"] = m.note;
    j["seconds"] = m.seconds;
    j["poses"] = m.trajectory.size();
    if (m.metrics) {
      const MethodMetrics& x = *m.metrics;
      j["mean"] = x.horizontal.mean;
      j["p95"] = x.horizontal.p95;
      j["rmse"] = x.horizontal.rmse;
      j["max"] = x.horizontal.max;
      j["final"] = x.final_horizontal;
      j["coverage"] = x.coverage;
      j["horizontal"] = statistics_json(x.horizontal);
      j["ate_alignment"] = x.ate_alignment;
      j["ate"] = x.ate ? statistics_json(*x.ate) : nlohmann::json(nullptr);
      if (!x.ate_note.empty()) j["ate_note"] = x.ate_note;
    }
    methods[to_string(m.method)] = j;
  }
  const nlohmann::json out = {{"dataset", result.dataset}, {"duration", result.duration}, {"methods", methods},
                              {"notes", result.notes}, {"unit", "m, horizontal position error, no alignment"}};
  return out.dump(2);
}

void write_run(const RunResult& result, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the output folder: " + ec.message());
  for (const MethodRun& m : result.methods)
    if (m.ran && !m.trajectory.empty()) io::write_tum(out_dir + "/" + to_string(m.method) + ".tum", m.trajectory);
  const std::string path = out_dir + "/metrics.json";
  std::ofstream file(path);
  file << metrics_json(result) << "\n";
  if (!file) throw FileError(path, "cannot write");
}

}  // namespace fednav::pipeline
