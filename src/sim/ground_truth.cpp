#include <fednav/core/euler.hpp>
#include <fednav/sim/ground_truth.hpp>

#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {

constexpr int kDegree = 5;

std::vector<Eigen::Vector3d> control_points(const Route& route, const GroundTruthConfig& c) {
  const std::vector<Eigen::Vector3d> drive = drive_route(route, c.limits, c.knot_spacing);
  // p + 1 equal control points give an exactly still stretch; add p to the standstill count.
  const auto hold = static_cast<std::size_t>(std::ceil(c.standstill / c.knot_spacing)) + kDegree;
  std::vector<Eigen::Vector3d> points(hold, drive.front());
  points.insert(points.end(), drive.begin(), drive.end());
  points.insert(points.end(), hold, drive.back());
  return points;
}

// Floor unevenness: roll and pitch (rad) as smooth functions of x, y, and their gradients.
struct Tilt {
  double roll, pitch;
  Eigen::Vector2d droll, dpitch;
};

Tilt floor_tilt(double x, double y, double amplitude) {
  const double kx1 = 2 * std::numbers::pi / 4.1, ky1 = 2 * std::numbers::pi / 3.7;
  const double kx2 = 2 * std::numbers::pi / 3.3, ky2 = 2 * std::numbers::pi / 4.7;
  Tilt t{};
  t.roll = amplitude * std::sin(kx1 * x + 0.3) * std::cos(ky1 * y);
  t.droll = amplitude * Eigen::Vector2d(kx1 * std::cos(kx1 * x + 0.3) * std::cos(ky1 * y),
                                        -ky1 * std::sin(kx1 * x + 0.3) * std::sin(ky1 * y));
  t.pitch = amplitude * std::cos(kx2 * x) * std::sin(ky2 * y + 1.1);
  t.dpitch = amplitude * Eigen::Vector2d(-kx2 * std::sin(kx2 * x) * std::sin(ky2 * y + 1.1),
                                         ky2 * std::cos(kx2 * x) * std::cos(ky2 * y + 1.1));
  return t;
}

}  // namespace

GroundTruth::GroundTruth(const Route& route, const GroundTruthConfig& config)
    : spline_(kDegree, config.knot_spacing, 0.0, control_points(route, config)), config_(config) {}

NavState GroundTruth::at(Time t) const {
  const Eigen::Vector3d s = spline_.evaluate(t, 0);
  const Eigen::Vector3d ds = spline_.evaluate(t, 1);
  const Eigen::Vector3d dds = spline_.evaluate(t, 2);
  const Tilt tilt = floor_tilt(s.x(), s.y(), config_.unevenness_deg * std::numbers::pi / 180.0);
  const double roll = tilt.roll, pitch = tilt.pitch, yaw = s.z();
  const double droll = tilt.droll.dot(ds.head<2>());
  const double dpitch = tilt.dpitch.dot(ds.head<2>());
  const double dyaw = ds.z();

  NavState state;
  state.time = t;
  state.T_world_body = SE3(from_euler_zyx({yaw, pitch, roll}), Eigen::Vector3d(s.x(), s.y(), config_.body_height));
  state.v_world = Eigen::Vector3d(ds.x(), ds.y(), 0.0);
  state.acceleration_world = Eigen::Vector3d(dds.x(), dds.y(), 0.0);
  const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch), cp = std::cos(pitch);
  state.angular_velocity_body =
      Eigen::Vector3d(droll - dyaw * sp, dpitch * cr + dyaw * cp * sr, dyaw * cp * cr - dpitch * sr);
  return state;
}

}  // namespace fednav::sim
