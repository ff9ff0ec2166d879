#pragma once
// A small textured room rendered by the simulator, with a camera moving on a known path: the
// ground truth for the odometry tests. Each sequence is rendered once per test binary.

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/sim/camera_renderer.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <functional>
#include <memory>
#include <vector>

namespace fednav::vision::test {

// A 6 m x 4 m room with posters and brick walls, a concrete floor and some boxes.
inline const char* kRoom = R"(
name: vo_room
materials:
  - {name: poster, texture: poster, albedo: 0.6, reflectivity: 0.6}
  - {name: brick, texture: brick, albedo: 0.5, reflectivity: 0.6}
  - {name: floor, texture: concrete, albedo: 0.5, reflectivity: 0.5}
  - {name: wood, texture: wood, albedo: 0.5, reflectivity: 0.5}
floor: {min: [-1, -1], max: [7, 5], material: floor}
ceiling: {height: 3.0, material: brick}
objects:
  - {type: wall, from: [-1, -0.5], to: [7, -0.5], thickness: 1.0, material: poster}
  - {type: wall, from: [-1, 4.5], to: [7, 4.5], thickness: 1.0, material: brick}
  - {type: wall, from: [-0.5, 0], to: [-0.5, 4], thickness: 1.0, material: brick}
  - {type: wall, from: [6.5, 0], to: [6.5, 4], thickness: 1.0, material: poster}
  - {type: box, center: [5.0, 1.2, 0.5], size: [0.6, 0.6, 1.0], material: wood}
  - {type: box, center: [4.6, 3.0, 0.4], size: [0.5, 0.8, 0.8], material: wood}
)";

// Camera looking along +x (camera z = world x, camera x = −world y, camera y = −world z).
inline SE3 looking_along_x(const Eigen::Vector3d& position, double yaw) {
  const Eigen::Matrix3d R_world_cam = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  return SE3(SO3::rot_z(yaw) * SO3(R_world_cam), position);
}

// The room and a ray caster over it, for the renderer and for true depths.
inline const sim::World& room_world() {
  static const sim::World world = sim::parse_world(kRoom, "vo_room");
  return world;
}
inline const sim::RayCaster& room_caster() {
  static const std::unique_ptr<sim::RayCaster> caster = sim::make_ray_caster(room_world());
  return *caster;
}

struct RenderedSequence {
  PinholeCamera camera;
  std::vector<CameraFrame> frames;
  std::vector<SE3> T_world_cam;  // ground truth per frame
};

// Renders `count` frames at 30 Hz along `path` (time → T_world_camera).
inline RenderedSequence render_sequence(int count, const std::function<SE3(Time)>& path) {
  static const sim::TextureBank textures(room_world(), 7);
  sim::SensorSuite suite = sim::default_sensor_suite();
  // A global shutter without motion blur, as the odometries model: with the simulator's defaults
  // (rolling shutter, blur along the motion) no pose of theirs fits a frame exactly, and these
  // tests compare with the truth to millimetres. Noise, vignetting, auto-exposure and the image
  // processing's smoothing stay.
  suite.camera.line_delay = 0.0;
  suite.render.motion_blur = false;
  sim::CameraRenderer renderer(room_world(), room_caster(), textures, suite.camera, suite.render, 3);
  RenderedSequence seq;
  const io::CameraInfo& c = suite.camera;
  seq.camera = {c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.distortion};
  for (int i = 0; i < count; ++i) {
    const Time t = i / 30.0;
    seq.frames.push_back(renderer.render(t, path));
    seq.T_world_cam.push_back(path(t));
  }
  return seq;
}

// Forward along +x at 0.4 m/s with a slow sway sideways and a gentle yaw: the motion a ground
// robot makes, enough parallax for the monocular initialisation.
inline SE3 moving_path(Time t) {
  return looking_along_x({0.5 + 0.4 * t, 2.0 + 0.15 * std::sin(1.5 * t), 1.2}, 0.08 * std::sin(0.8 * t));
}

inline const RenderedSequence& moving_sequence() {
  static const RenderedSequence seq = render_sequence(90, moving_path);
  return seq;
}

}  // namespace fednav::vision::test
