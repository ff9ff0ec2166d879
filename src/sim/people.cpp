#include <fednav/core/error.hpp>
#include <fednav/sim/people.hpp>
#include <fednav/sim/random.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace fednav::sim {
namespace {

// Distance (m) from p to a convex counter-clockwise polygon; 0 inside.
double distance_to(const Footprint& f, const Eigen::Vector2d& p) {
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = f.corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = f.corners[i], e = f.corners[(i + 1) % n] - a, q = p - a;
    if (e.x() * q.y() - e.y() * q.x() < 0.0) inside = false;
    const double s = std::clamp(q.dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - s * e).norm());
  }
  return inside ? 0.0 : best;
}

// True when a person walking from a to b stays clear of every obstacle and of the floor's edge.
bool walk_is_free(const World& world, const PeopleConfig& c, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double margin = c.radius + c.clearance;
  const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.1));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
    if ((p.array() < world.floor_min.array() + margin).any() || (p.array() > world.floor_max.array() - margin).any())
      return false;
    for (const Footprint& f : world.footprints) {
      if (f.z_max > 0.1 && distance_to(f, p) < margin) return false;
    }
  }
  return true;
}

}  // namespace

People::People(const World& world, const PeopleConfig& config, std::uint64_t seed) : config_(config) {
  if (!config.enabled) return;
  if (config.count < 0 || !(config.radius > 0.0) || !(config.height > 0.0) || !(config.speed > 0.0) ||
      !(config.min_walk > 0.0) || config.max_walk < config.min_walk)
    throw Error("people: count >= 0, positive radius, height, speed and min_walk <= max_walk required");
  Rng rng(seed, 505);
  const Eigen::Vector2d size = world.floor_max - world.floor_min;
  for (int person = 0; person < config.count; ++person) {
    bool found = false;
    for (int attempt = 0; attempt < 2000 && !found; ++attempt) {
      const Eigen::Vector2d a = world.floor_min + Eigen::Vector2d(rng.uniform(), rng.uniform()).cwiseProduct(size);
      const double heading = 2.0 * std::numbers::pi * rng.uniform();
      const double length = config.min_walk + (config.max_walk - config.min_walk) * rng.uniform();
      const Eigen::Vector2d b = a + length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      if (!walk_is_free(world, config, a, b)) continue;
      walks_.push_back({a, b, 2.0 * length * rng.uniform()});
      found = true;
    }
    if (!found)
      throw Error(fmt::format("people: world '{}' has no free straight walk of {} m for person {}", world.name,
                              config.min_walk, person));
  }
}

std::vector<Eigen::Vector2d> People::positions(Time t) const {
  std::vector<Eigen::Vector2d> out;
  for (const Walk& w : walks_) {
    // To and fro: a triangle wave of the distance walked.
    const double length = (w.to - w.from).norm();
    const double s = std::fmod(w.phase + config_.speed * t, 2.0 * length);
    out.push_back(w.from + (w.to - w.from) * ((s <= length ? s : 2.0 * length - s) / length));
  }
  return out;
}

std::optional<PersonHit> People::intersect(const std::vector<Eigen::Vector2d>& at, const Eigen::Vector3d& origin,
                                           const Eigen::Vector3d& direction, double max_range) const {
  std::optional<PersonHit> best;
  const double r2 = config_.radius * config_.radius;
  const double a = direction.head<2>().squaredNorm();
  if (a < 1e-12) return best;  // a vertical ray meets the side of no cylinder
  for (std::size_t i = 0; i < at.size(); ++i) {
    // |q + s d|² = r² in the horizontal plane, q the origin relative to the axis.
    const Eigen::Vector2d q = origin.head<2>() - at[i];
    const double c = q.squaredNorm() - r2;
    if (c <= 0.0) continue;  // starts inside
    const double b = q.dot(direction.head<2>());
    const double disc = b * b - a * c;
    if (b >= 0.0 || disc < 0.0) continue;
    const double s = (-b - std::sqrt(disc)) / a;
    const double z = origin.z() + s * direction.z();
    if (s > max_range || z < 0.0 || z > config_.height || (best && s >= best->distance)) continue;
    const Eigen::Vector2d n = (q + s * direction.head<2>()) / config_.radius;
    best = PersonHit{s, Eigen::Vector3d(n.x(), n.y(), 0.0), static_cast<int>(i)};
  }
  return best;
}

}  // namespace fednav::sim
