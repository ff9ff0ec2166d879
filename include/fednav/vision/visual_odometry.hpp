#pragma once
/// @file
/// Monocular visual odometry: a direct sparse method in the manner of DSO (the paper's VO) and an
/// ORB feature-based baseline, behind one interface. Poses are up to an unknown scale; sub-filter 2
/// of the federated filter estimates that scale's error (docs/paper.md, eqs. 14–17).

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/core/time.hpp>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <optional>
#include <string>

namespace fednav::vision {

/// Pinhole camera with radial-tangential (OpenCV plumb-bob k1, k2, p1, p2) distortion. Camera
/// frame: z forward, x right, y down.
struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;         ///< px
  std::array<double, 4> distortion{0.0, 0.0, 0.0, 0.0};  ///< k1, k2, p1, p2
};

/// Where the odometry is with one frame.
enum class TrackingState {
  kInitialising,  ///< no map yet: the frame is a candidate for the monocular initialisation
  kTracking,      ///< T_world_cam is an estimate for this frame
  kLost,          ///< the frame could not be tracked (FrameResult::message says why)
};
[[nodiscard]] const char* to_string(TrackingState state);

/// The odometry's estimate after one frame.
struct FrameResult {
  Time time = 0.0;                                     ///< s, the frame's time
  TrackingState state = TrackingState::kInitialising;  ///< whether T_world_cam is an estimate
  bool initialized = false;                            ///< a map exists (monocular initialisation done)
  bool keyframe = false;                               ///< the frame became a keyframe
  SE3 T_world_cam;         ///< camera pose, world = camera frame of the first frame, up to scale
  int tracked_points = 0;  ///< points (direct) or features (ORB) used for the pose
  double residual = 0.0;   ///< photometric RMS (direct, grey levels) or reprojection RMS (ORB, px)
  std::string message;     ///< why, when lost ("too few features (12)"); empty otherwise
  double seconds = 0.0;    ///< CPU time of this frame
  /// 6x6 covariance of the pose's error ξ = [ρ; φ] in camera axes, T_true = T_world_cam · exp(ξ)
  /// (ρ in the map's units, φ rad), from the tracker's normal equations (direct VO, tracked frames
  /// against a keyframe, the keyframe taken as exact). All zero = not given (ORB, initialisation).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();

  [[nodiscard]] bool tracking_ok() const { return state == TrackingState::kTracking; }
  /// The state and, when lost, why: "tracking", "initialising", "lost: too few features (12)".
  [[nodiscard]] std::string status() const;
};

/// The common interface of both odometries.
class VisualOdometry {
 public:
  virtual ~VisualOdometry() = default;
  /// Tracks one 8-bit grey frame. `rotation_prior` (optional): R_prev_cur, the camera's rotation
  /// since the previous frame (e.g. from the gyroscope): a starting guess (ORB) or also a
  /// constraint on the rotation (direct, DirectTrackingConfig::rotation_prior_sigma).
  virtual FrameResult track(const CameraFrame& frame, const std::optional<SO3>& rotation_prior = std::nullopt) = 0;
  /// "direct" or "orb".
  [[nodiscard]] virtual const char* name() const = 0;
};

}  // namespace fednav::vision
