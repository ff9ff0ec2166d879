#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/sim/plan.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fednav::sim {

namespace {
RoutePiece line_piece(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  RoutePiece p;
  p.start = a;
  p.end = b;
  return p;
}
}  // namespace

double RoutePiece::length() const { return is_arc ? radius * std::abs(sweep) : (end - start).norm(); }

Route Route::polyline(const std::vector<Eigen::Vector2d>& waypoints, double corner_radius) {
  if (waypoints.size() < 2) throw Error("route: needs at least 2 waypoints");
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    if ((waypoints[i] - waypoints[i - 1]).norm() < 1e-3) {
      throw Error("route: waypoints " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
    }
  }
  Route route;
  Eigen::Vector2d cursor = waypoints.front();
  for (std::size_t i = 1; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d a = waypoints[i - 1], b = waypoints[i], c = waypoints[i + 1];
    const Eigen::Vector2d d1 = (b - a).normalized(), d2 = (c - b).normalized();
    const double turn = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));  // signed, (−π, π]
    if (std::abs(turn) < 1e-6) continue;
    if (std::abs(turn) > std::numbers::pi - 1e-3)
      throw Error("route: waypoint " + std::to_string(i) + " reverses the path");
    // Tangent length of the rounding arc; at most 45 % of each adjacent segment.
    const double limit = 0.45 * std::min((b - a).norm(), (c - b).norm());
    const double r = std::min(corner_radius, limit / std::tan(std::abs(turn) / 2));
    const double tangent = r * std::tan(std::abs(turn) / 2);
    const Eigen::Vector2d p1 = b - tangent * d1, p2 = b + tangent * d2;
    if ((p1 - cursor).norm() > 1e-9) route.pieces_.push_back(line_piece(cursor, p1));
    const Eigen::Vector2d normal = turn > 0 ? Eigen::Vector2d(-d1.y(), d1.x()) : Eigen::Vector2d(d1.y(), -d1.x());
    RoutePiece arc{true, p1, p2, p1 + r * normal, r, 0.0, turn};
    arc.start_angle = std::atan2(p1.y() - arc.center.y(), p1.x() - arc.center.x());
    route.pieces_.push_back(arc);
    cursor = p2;
  }
  route.pieces_.push_back(line_piece(cursor, waypoints.back()));
  for (const auto& p : route.pieces_) route.length_ += p.length();
  return route;
}

Route Route::circle(const Eigen::Vector2d& center, double radius, double start_angle, double laps) {
  if (!(radius > 0.0) || !(laps > 0.0)) throw Error("route: a circle needs a positive radius and number of laps");
  Route route;
  const Eigen::Vector2d start = center + radius * Eigen::Vector2d(std::cos(start_angle), std::sin(start_angle));
  const double sweep = 2.0 * std::numbers::pi * laps;
  const Eigen::Vector2d end =
      center + radius * Eigen::Vector2d(std::cos(start_angle + sweep), std::sin(start_angle + sweep));
  route.pieces_.push_back({true, start, end, center, radius, start_angle, sweep});
  route.length_ = route.pieces_.front().length();
  return route;
}

std::size_t Route::piece_at(double& s) const {
  s = std::clamp(s, 0.0, length_);
  for (std::size_t i = 0; i + 1 < pieces_.size(); ++i) {
    if (s <= pieces_[i].length()) return i;
    s -= pieces_[i].length();
  }
  s = std::min(s, pieces_.back().length());
  return pieces_.size() - 1;
}

Eigen::Vector2d Route::position(double s) const {
  const RoutePiece& p = pieces_[piece_at(s)];
  if (!p.is_arc) return p.start + (p.end - p.start) * (s / std::max(p.length(), 1e-12));
  const double a = p.start_angle + std::copysign(s / p.radius, p.sweep);
  return p.center + p.radius * Eigen::Vector2d(std::cos(a), std::sin(a));
}

double Route::heading(double s) const {
  const RoutePiece& p = pieces_[piece_at(s)];
  if (!p.is_arc) return std::atan2(p.end.y() - p.start.y(), p.end.x() - p.start.x());
  const double a = p.start_angle + std::copysign(s / p.radius, p.sweep);
  return a + std::copysign(std::numbers::pi / 2, p.sweep);
}

double Route::curvature(double s) const {
  const RoutePiece& p = pieces_[piece_at(s)];
  return p.is_arc ? 1.0 / p.radius : 0.0;
}

std::vector<Eigen::Vector3d> drive_route(const Route& route, const MotionLimits& limits, double dt) {
  // Speed profile on a fine arc-length grid: the limit from speed, yaw rate and lateral
  // acceleration, then forward (accelerate) and backward (brake) passes.
  const double ds = 0.005;
  const auto n = static_cast<std::size_t>(std::ceil(route.length() / ds));
  std::vector<double> v(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    const double kappa = route.curvature(std::min(k * ds, route.length()));
    double limit = limits.cruise_speed;
    if (kappa > 0) limit = std::min({limit, limits.max_yaw_rate / kappa, std::sqrt(limits.max_acceleration / kappa)});
    v[k] = limit;
  }
  v.front() = v.back() = 0.0;
  for (std::size_t k = 1; k <= n; ++k)
    v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2 * limits.max_acceleration * ds));
  for (std::size_t k = n; k-- > 0;)
    v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2 * limits.max_acceleration * ds));
  // Time at each grid point (trapezoid rule), then samples every dt by interpolation.
  std::vector<double> t(n + 1, 0.0);
  for (std::size_t k = 1; k <= n; ++k) t[k] = t[k - 1] + 2 * ds / std::max(v[k - 1] + v[k], 1e-9);
  std::vector<Eigen::Vector3d> samples;
  double yaw_previous = route.heading(0.0);
  std::size_t k = 0;
  for (double time = 0.0;; time += dt) {
    while (k + 1 < n && t[k + 1] < time) ++k;
    const double f = std::clamp((time - t[k]) / std::max(t[k + 1] - t[k], 1e-12), 0.0, 1.0);
    const double s = std::min((k + f) * ds, route.length());
    const double yaw = yaw_previous + wrap_angle(route.heading(s) - yaw_previous);
    yaw_previous = yaw;
    const Eigen::Vector2d p = route.position(s);
    samples.emplace_back(p.x(), p.y(), yaw);
    if (time >= t[n]) break;
  }
  return samples;
}

}  // namespace fednav::sim
