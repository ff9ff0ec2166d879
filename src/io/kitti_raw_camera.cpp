// Camera 00 (left grey) of a KITTI raw drive. `_sync` drives hold rectified images: intrinsics
// from P_rect_00, the image frame is cam0 rotated by R_rect_00. `_extract` drives hold raw images:
// K_00 and D_00 (k1 k2 p1 p2 k3; a non-zero k3 cannot be carried by CameraInfo and is refused).
#include <fednav/core/error.hpp>

#include "io/dataset_readers.hpp"
#include "io/kitti_calib.hpp"
#include "io/kitti_raw_parts.hpp"

#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace fednav::io::detail {

namespace {

bool is_extract(const fs::path& root) {
  const std::string name = root.filename().string();
  const std::string suffix = "_extract";
  return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Intrinsics of image_00 and T_cam0_image (the image's frame in the unrectified cam0 frame).
CameraInfo intrinsics(const KittiCalib& calib, bool rectified, SE3& T_cam0_image) {
  CameraInfo cam;
  if (rectified) {
    const std::vector<double> P = calib.numbers("P_rect_00", 12);
    cam.fx = P[0], cam.fy = P[5], cam.cx = P[2], cam.cy = P[6];
    T_cam0_image = calib.rotation_3x3("R_rect_00").inverse();
    return cam;
  }
  const std::vector<double> K = calib.numbers("K_00", 9);
  const std::vector<double> D = calib.numbers("D_00", 5);
  if (D[4] != 0.0) {
    throw FileError(calib.path(), "D_00: k3 = " + std::to_string(D[4]) +
                                      " is not zero; the radial-tangential model read here has k1 k2 p1 p2 only "
                                      "(use the rectified _sync drive)");
  }
  cam.fx = K[0], cam.fy = K[4], cam.cx = K[2], cam.cy = K[5];
  cam.distortion = {D[0], D[1], D[2], D[3]};
  T_cam0_image = SE3();
  return cam;
}

}  // namespace

void add_kitti_raw_camera(const fs::path& root, bool body_is_camera, const SE3& T_body_velo, DatasetContents& c) {
  c.camera = kitti_raw_index(root / "image_00", ".png", "timestamps.txt", c);
  if (c.camera.empty()) {
    c.notes.push_back(root.string() + ": no image_00/data/*.png: no camera");
    return;
  }
  const auto cam_calib = kitti_raw_calib(root, "calib_cam_to_cam.txt");
  const KittiCalib& calib = kitti_raw_require(cam_calib, root, "calib_cam_to_cam.txt", "image_00 needs its intrinsics");
  SE3 T_cam0_image;
  CameraInfo cam = intrinsics(calib, !is_extract(root), T_cam0_image);
  png_size(c.camera.front().filename, cam.width, cam.height);
  cam.rate_hz = median_rate_hz(c.camera, 10.0);
  if (!body_is_camera) {
    const auto velo_calib = kitti_raw_calib(root, "calib_velo_to_cam.txt");
    const SE3 T_cam0_velo = kitti_raw_require(velo_calib, root, "calib_velo_to_cam.txt", "the camera needs T_cam0_velo")
                                .transform_r_t("R", "T");
    cam.T_body_sensor = T_body_velo * T_cam0_velo.inverse() * T_cam0_image;
  }
  c.sensors.camera = cam;
}

}  // namespace fednav::io::detail
