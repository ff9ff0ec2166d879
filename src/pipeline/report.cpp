#include <fednav/pipeline/report.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

// A canvas with a world-to-pixel map that keeps the aspect ratio.
struct Canvas {
  io::Image8 image;
  double min_x = 0, min_y = 0, scale = 1;
  int margin = 20;
  [[nodiscard]] Eigen::Vector2i pixel(const Eigen::Vector3d& p) const {
    return {margin + static_cast<int>(std::lround((p.x() - min_x) * scale)),
            image.height - 1 - margin - static_cast<int>(std::lround((p.y() - min_y) * scale))};
  }
  void put(int x, int y, const std::array<std::uint8_t, 3>& c) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    auto* px = &image.pixels[3 * (static_cast<std::size_t>(y) * image.width + x)];
    std::copy(c.begin(), c.end(), px);
  }
  void line(Eigen::Vector2i a, const Eigen::Vector2i& b, const std::array<std::uint8_t, 3>& c, int width = 1) {
    const int steps = std::max({std::abs(b.x() - a.x()), std::abs(b.y() - a.y()), 1});
    for (int s = 0; s <= steps; ++s) {
      const int x = a.x() + (b.x() - a.x()) * s / steps, y = a.y() + (b.y() - a.y()) * s / steps;
      for (int dx = -(width / 2); dx <= width / 2; ++dx)
        for (int dy = -(width / 2); dy <= width / 2; ++dy) put(x + dx, y + dy, c);
    }
  }
  void disc(const Eigen::Vector2i& c, int r, const std::array<std::uint8_t, 3>& colour, bool square) {
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy)
        if (square || dx * dx + dy * dy <= r * r) put(c.x() + dx, c.y() + dy, colour);
  }
};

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

std::string method_colour_name(Method method) {
  switch (method) {
    case Method::kIns:
      return "grey";
    case Method::kLidar:
      return "blue";
    case Method::kLidarPaper:
      return "navy";
    case Method::kVisual:
      return "orange";
    case Method::kVisualOrb:
      return "yellow";
    case Method::kLidarIns:
      return "cyan";
    case Method::kFederated:
      return "red";
    case Method::kFederatedPaper:
      return "dark red";
    case Method::kFederatedClassic:
      return "purple";
    case Method::kFederatedAdaptive:
      return "brown";
    case Method::kCentralized:
      return "green";
    case Method::kOdometryIns:
      return "dark grey";
    case Method::kOdometryGnssIns:
      return "pink";
  }
  return "black";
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

io::Image8 plot_trajectories(const std::vector<NavState>& groundtruth, const RunResult& result,
                             const std::vector<Method>& methods, int size) {
  Canvas canvas;
  canvas.image.width = size;
  canvas.image.height = size;
  canvas.image.channels = 3;
  canvas.image.pixels.assign(static_cast<std::size_t>(size) * size * 3, 255);
  double lo_x = std::numeric_limits<double>::max(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const NavState& s : groundtruth) {
    const Eigen::Vector3d p = s.T_world_body.translation();
    lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x()), lo_y = std::min(lo_y, p.y()),
    hi_y = std::max(hi_y, p.y());
  }
  if (groundtruth.empty()) lo_x = lo_y = -1, hi_x = hi_y = 1;
  const double pad = 2.0;  // m around the ground truth; estimates beyond it are clipped
  canvas.min_x = lo_x - pad;
  canvas.min_y = lo_y - pad;
  canvas.scale = (size - 2 * canvas.margin) / std::max(hi_x - lo_x + 2 * pad, hi_y - lo_y + 2 * pad);
  const std::array<std::uint8_t, 3> grid{225, 225, 225};
  for (double x = std::floor(canvas.min_x); x < canvas.min_x + size / canvas.scale; x += 1.0)
    canvas.line(canvas.pixel({x, canvas.min_y - 50, 0}), canvas.pixel({x, canvas.min_y + 50 + size / canvas.scale, 0}),
                grid);
  for (double y = std::floor(canvas.min_y); y < canvas.min_y + size / canvas.scale; y += 1.0)
    canvas.line(canvas.pixel({canvas.min_x - 50, y, 0}), canvas.pixel({canvas.min_x + 50 + size / canvas.scale, y, 0}),
                grid);
  for (Method method : methods) {
    const MethodRun* m = find(result, method);
    if (!m || !m->ran) continue;
    const auto& poses = m->trajectory.poses();
    for (std::size_t i = 1; i < poses.size(); ++i)
      canvas.line(canvas.pixel(poses[i - 1].translation()), canvas.pixel(poses[i].translation()), method_colour(method),
                  2);
  }
  for (std::size_t i = 1; i < groundtruth.size(); ++i)
    canvas.line(canvas.pixel(groundtruth[i - 1].T_world_body.translation()),
                canvas.pixel(groundtruth[i].T_world_body.translation()), {0, 0, 0}, 1);
  if (!groundtruth.empty()) {
    canvas.disc(canvas.pixel(groundtruth.front().T_world_body.translation()), 7, {0, 180, 0}, false);
    canvas.disc(canvas.pixel(groundtruth.back().T_world_body.translation()), 5, {0, 0, 220}, true);
  }
  return canvas.image;
}

}  // namespace fednav::pipeline
