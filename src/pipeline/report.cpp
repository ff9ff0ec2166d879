#include <fednav/pipeline/report.hpp>

#include "pipeline/chart.hpp"

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>

namespace fednav::pipeline {
namespace {

// Tables 2 and 3 of the paper as printed (docs/paper.md §6): mean and 95th percentile, m.
struct Printed {
  double zigzag_mean, zigzag_p95, circle_mean, circle_p95;
};
const std::map<Method, Printed>& printed_values() {
  static const std::map<Method, Printed> values = {
      {Method::kVisual, {2.15, 4.89, 2.62, 5.11}},         {Method::kLidar, {0.43, 0.78, 0.48, 0.81}},
      {Method::kLidarPaper, {0.43, 0.78, 0.48, 0.81}},     {Method::kFederated, {0.21, 0.35, 0.23, 0.37}},
      {Method::kFederatedPaper, {0.21, 0.35, 0.23, 0.37}},
  };
  return values;
}

const MethodRun* find(const RunResult& result, Method method) {
  for (const MethodRun& m : result.methods)
    if (m.method == method) return &m;
  return nullptr;
}

std::string figure(const MethodRun* m, bool p95) {
  if (!m || !m->metrics) return "—";
  return fmt::format("{:.3f}", p95 ? m->metrics->horizontal.p95 : m->metrics->horizontal.mean);
}

// Ground truth thin and black, drawn over the estimates so that it stays visible where they agree;
// its start and end marks black too, so that no method's colour is mistaken for them.
const Rgb kTruth{0, 0, 0};

std::vector<Eigen::Vector2d> horizontal(const std::vector<SE3>& poses) {
  std::vector<Eigen::Vector2d> points(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) points[i] = poses[i].translation().head<2>();
  return points;
}
std::vector<Eigen::Vector2d> horizontal(const io::SampleSeries<NavState>& states) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(states.size());
  const auto reader = states.reader();
  while (const std::optional<NavState> state = reader->next())
    points.push_back(state->T_world_body.translation().head<2>());
  return points;
}

// The runs of `methods` that produced a trajectory, in the order of `methods`.
std::vector<const MethodRun*> drawn(const RunResult& result, const std::vector<Method>& methods) {
  std::vector<const MethodRun*> runs;
  for (Method method : methods)
    if (const MethodRun* m = find(result, method); m && m->ran && !m->trajectory.empty()) runs.push_back(m);
  return runs;
}

std::vector<LegendEntry> method_legend(const std::vector<const MethodRun*>& runs) {
  std::vector<LegendEntry> legend;
  for (const MethodRun* m : runs) legend.push_back({to_string(m->method), method_colour(m->method)});
  return legend;
}

// The top view frames the ground truth with a margin (estimates that leave it are clipped, so that a
// diverged method does not shrink the others); without ground truth it frames the estimates.
ChartSpec trajectory_spec(const std::vector<Eigen::Vector2d>& truth, const std::vector<const MethodRun*>& runs,
                          int size) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : truth) box.extend(p);
  if (truth.empty())
    for (const MethodRun* m : runs)
      for (const Eigen::Vector2d& p : horizontal(m->trajectory.poses())) box.extend(p);
  if (box.isEmpty()) box.extend(Eigen::Vector2d(0, 0));
  const double pad = 1.0 + 0.05 * box.sizes().maxCoeff();
  return {size,
          size,
          "Trajectories, top view",
          "x [m]",
          "y [m]",
          box.min().x() - pad,
          box.max().x() + pad,
          box.min().y() - pad,
          box.max().y() + pad,
          true};
}

// The methods of the figures: the paper's three and the centralised EKF (the optimal reference)
// when they ran, otherwise every method that ran.
std::vector<Method> figure_methods(const RunResult& result) {
  const std::vector<Method> paper = {Method::kVisual, Method::kLidar, Method::kFederated, Method::kCentralized};
  if (!drawn(result, paper).empty()) return paper;
  return all_methods();
}

}  // namespace

std::array<std::uint8_t, 3> method_colour(Method method) {
  switch (method) {
    case Method::kIns:
      return {160, 160, 160};
    case Method::kLidar:
      return {0, 110, 230};
    case Method::kLidarPaper:
      return {0, 40, 120};
    case Method::kVisual:
      return {230, 140, 0};
    case Method::kVisualOrb:
      return {200, 180, 0};
    case Method::kLidarIns:
      return {0, 170, 200};
    case Method::kFederated:
      return {220, 0, 0};
    case Method::kFederatedPaper:
      return {120, 0, 0};
    case Method::kFederatedClassic:
      return {170, 0, 170};
    case Method::kFederatedAdaptive:
      return {120, 60, 0};
    case Method::kCentralized:
      return {0, 160, 0};
    case Method::kOdometryIns:
      return {90, 90, 90};
    case Method::kOdometryGnssIns:
      return {230, 0, 120};
  }
  return {0, 0, 0};
}

std::string results_table(const std::vector<NamedRun>& runs) {
  std::string header = "| method |", rule = "|---|";
  for (const NamedRun& r : runs) {
    header += fmt::format(" {0} mean | {0} p95 |", r.path);
    rule += "---:|---:|";
  }
  header += " paper zigzag mean / p95 | paper circle mean / p95 |\n";
  rule += "---:|---:|\n";
  std::string rows;
  for (Method method : all_methods()) {
    bool any = false;
    for (const NamedRun& r : runs) any = any || (find(*r.result, method) && find(*r.result, method)->metrics);
    if (!any) continue;
    rows += fmt::format("| {} |", to_string(method));
    for (const NamedRun& r : runs) {
      const MethodRun* m = find(*r.result, method);
      rows += fmt::format(" {} | {} |", figure(m, false), figure(m, true));
    }
    const auto it = printed_values().find(method);
    if (it == printed_values().end()) {
      rows += " | |\n";
    } else {
      const Printed& p = it->second;
      rows += fmt::format(" {:.2f} / {:.2f} | {:.2f} / {:.2f} |\n", p.zigzag_mean, p.zigzag_p95, p.circle_mean,
                          p.circle_p95);
    }
  }
  return header + rule + rows;
}

std::string paper_table(const std::vector<NamedRun>& runs, FrontEnds front_ends) {
  const bool paper = front_ends == FrontEnds::kPaper;
  const std::pair<const char*, Method> rows[] = {
      {"VO alone", Method::kVisual},
      {"LiDAR alone", paper ? Method::kLidarPaper : Method::kLidar},
      {"federated filter", paper ? Method::kFederatedPaper : Method::kFederated},
  };
  std::string header = "| | method |", rule = "|---|---|";
  for (const NamedRun& r : runs) {
    header += fmt::format(" {0} mean | {0} p95 |", r.path);
    rule += "---:|---:|";
  }
  std::string text = header + " paper zigzag mean / p95 | paper circle mean / p95 |\n" + rule + "---:|---:|\n";
  for (const auto& [label, method] : rows) {
    text += fmt::format("| {} | {} |", label, to_string(method));
    for (const NamedRun& r : runs) {
      const MethodRun* m = find(*r.result, method);
      text += fmt::format(" {} | {} |", figure(m, false), figure(m, true));
    }
    const Printed& p = printed_values().at(method);
    text +=
        fmt::format(" {:.2f} / {:.2f} | {:.2f} / {:.2f} |\n", p.zigzag_mean, p.zigzag_p95, p.circle_mean, p.circle_p95);
  }
  return text;
}

Chart trajectory_chart(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                       const std::vector<Method>& methods, int size) {
  const std::vector<const MethodRun*> runs = drawn(result, methods);
  const std::vector<Eigen::Vector2d> truth = horizontal(groundtruth);
  std::vector<LegendEntry> legend = method_legend(runs);
  if (!truth.empty())
    legend.insert(legend.begin(),
                  {{"ground truth", kTruth}, {"start", kTruth, Marker::kRing}, {"end", kTruth, Marker::kSquare}});
  Chart chart(trajectory_spec(truth, runs, size), legend);
  for (const MethodRun* m : runs) chart.polyline(horizontal(m->trajectory.poses()), method_colour(m->method), 2);
  if (!truth.empty()) {
    chart.polyline(truth, kTruth, 1);
    chart.marker(truth.front(), Marker::kRing, kTruth);
    chart.marker(truth.back(), Marker::kSquare, kTruth);
  }
  return chart;
}

Chart error_chart(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                  const std::vector<Method>& methods, int width, int height) {
  std::vector<const MethodRun*> runs = drawn(result, methods);
  std::erase_if(runs, [](const MethodRun* m) { return !m->metrics; });
  const Time start = groundtruth.first_time();
  std::vector<std::vector<Eigen::Vector2d>> curves;
  double highest = 0.0;
  for (const MethodRun* m : runs) {
    curves.emplace_back();
    for (const auto& [t, e] : horizontal_errors(groundtruth, m->trajectory, result.config.metrics_rate)) {
      curves.back().emplace_back(t - start, e);
      highest = std::max(highest, e);
    }
  }
  const double span = groundtruth.empty() ? 1.0 : groundtruth.last_time() - start;
  // 5 % headroom keeps the highest curve off the frame's top edge.
  Chart chart({width, height, "Horizontal position error, no alignment", "time [s]", "error [m]", 0.0, span, 0.0,
               std::max(1.05 * highest, 0.01), false},
              method_legend(runs));
  for (std::size_t i = 0; i < runs.size(); ++i) chart.polyline(curves[i], method_colour(runs[i]->method), 2);
  return chart;
}

io::Image8 plot_trajectories(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                             const std::vector<Method>& methods, int size) {
  return trajectory_chart(groundtruth, result, methods, size).image();
}

io::Image8 plot_errors(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                       const std::vector<Method>& methods, int width, int height) {
  return error_chart(groundtruth, result, methods, width, height).image();
}

std::vector<std::string> write_figures(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                       const std::string& out_dir) {
  const std::vector<Method> methods = figure_methods(result);
  std::vector<std::string> written = {out_dir + "/trajectories.png"};
  io::write_png(written.back(), plot_trajectories(groundtruth, result, methods), false);
  const bool errors = std::any_of(result.methods.begin(), result.methods.end(),
                                  [](const MethodRun& m) { return m.metrics.has_value(); });
  if (errors && !groundtruth.empty()) {
    written.push_back(out_dir + "/errors.png");
    io::write_png(written.back(), plot_errors(groundtruth, result, methods), false);
  }
  return written;
}

}  // namespace fednav::pipeline
