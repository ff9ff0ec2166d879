#pragma once
// Internal to the direct odometry: DSO's sliding window of keyframes (Engel et al. 2018, §3.2 and
// §4.2). The poses, affine brightness parameters and the inverse depths of the active points of
// 2–7 keyframes are optimised jointly on the photometric energy (eq. 4–5: pattern residuals, Huber
// weights, DSO's gradient-dependent weight c²/(c² + |∇I|²)) by Levenberg–Marquardt, the depths
// eliminated by the Schur complement (eq. 16). A keyframe that leaves the window is marginalised
// into a Gaussian prior on the others (eq. 17). A keyframe's pose is linearised where it first
// enters the prior (first-estimate Jacobians, DSO §3.2): from then on the geometric Jacobians of all
// its residuals are evaluated there, so that residuals and prior agree on what the energy cannot
// see (the gauge, the scale) — with Jacobians at the current state instead, the window walks along
// the scale (keyframe poses jumping by several frames' motion on the simulated office).
//
// Variables per keyframe: T_kf_world with the left increment exp(ξ)·T, ξ = [ρ; φ], and (a, b);
// a point of host h seen in target t: r = I_t(π(T_th · ray/d)) − e^(a_t − a_h)(I_h − b_h) − b_t.
// Active points: the mature points of every keyframe but the newest (whose points are still being
// filtered), without those carried over from an older keyframe still in the window (the same 3-D
// point twice would count twice).

#include "vision/photometric.hpp"

#include <fednav/vision/direct_odometry.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace fednav::vision::detail {

/// Outcome of one optimisation.
struct WindowResult {
  double energy_before = 0.0;  ///< total energy (residuals and prior) at the start
  double energy_after = 0.0;   ///< and at the end
  int points = 0;              ///< active points
  int iterations = 0;          ///< accepted steps
};

class PhotometricWindow {
 public:
  PhotometricWindow(const DirectWindowConfig& config, const DirectDepthConfig& depth);

  /// Empties the window and its prior.
  void clear();
  /// Adds the newest keyframe (its pose and brightness set). The first keyframe of an empty window
  /// is held by a prior of DirectWindowConfig::first_pose_prior (the gauge: pose and brightness).
  /// `R_prev_new` (optional): its rotation since the previous newest keyframe (the gyro), held with
  /// weight `rotation_weight` as the tracker holds each frame's (DirectTrackingConfig::
  /// rotation_prior_sigma: without it the window trades yaw for sideways translation again).
  void add(std::shared_ptr<Keyframe> kf, const std::optional<SO3>& R_prev_new = std::nullopt,
           double rotation_weight = 0.0);
  /// `iterations` LM steps from the current state; poses, brightness and depths are updated in place.
  WindowResult optimise(int iterations);
  /// DSO's choice of the keyframes to leave (§4.2 "Keyframe marginalization"): those with too few
  /// points in the newest keyframe's view or a large brightness change, then, while the window is
  /// larger than max_keyframes, the one maximising the distance score (keeps keyframes spread out,
  /// denser near the newest). The newest two always stay.
  void marginalise_old();
  /// Marginalises keyframe `index`: the residuals of other keyframes' points into it are dropped
  /// (DSO), its own points and then the keyframe are eliminated into the prior.
  void marginalise(std::size_t index);
  /// The residuals of other keyframes' points into keyframe `index` are no longer used.
  void drop_residuals_into(std::size_t index);

  /// Energy at the current state: Huber residual energy plus the prior's.
  [[nodiscard]] double energy() const;
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  [[nodiscard]] const Keyframe& frame(std::size_t i) const { return *frames_[i].kf; }
  [[nodiscard]] Keyframe& frame(std::size_t i) { return *frames_[i].kf; }

 private:
  struct Frame {
    std::shared_ptr<Keyframe> kf;
    SE3 T_kf_world0;  // linearisation point (first estimate), once in_prior
    Affine brightness0;
    bool in_prior = false;  // the prior involves the keyframe: its linearisation point is fixed
    bool receives = true;   // other keyframes' points have residuals in it
  };
  // w ‖log(R_a R_b⁻¹ R_ab⁻¹)‖² on the rotations R_i of T_kf_world of keyframes a and b.
  struct RotationPrior {
    const Keyframe* a = nullptr;
    const Keyframe* b = nullptr;
    SO3 R_ab;
    double weight = 0.0;
  };
  struct ActivePoint {
    std::size_t host = 0;
    KeyframePoint* point = nullptr;
  };
  struct Linearisation;

  [[nodiscard]] std::vector<ActivePoint> active_points(bool only_host, std::size_t host) const;
  [[nodiscard]] Linearisation linearise(const std::vector<ActivePoint>& points, bool jacobians) const;
  // The prior's gradient and energy at the current state (δ from the linearisation point).
  [[nodiscard]] Eigen::VectorXd prior_delta() const;
  [[nodiscard]] double prior_energy(const Eigen::VectorXd& delta) const;
  void apply_step(const Eigen::VectorXd& dx);
  [[nodiscard]] std::vector<std::size_t> frames_to_leave() const;
  [[nodiscard]] std::size_t index_of(const Keyframe* kf) const;
  // Where the keyframe's geometric Jacobians are evaluated: its first estimate once in the prior.
  [[nodiscard]] SE3 linearisation_pose(std::size_t i) const;
  // Adds the rotation priors (all, or those on keyframe `only`) to H and b; returns their energy.
  double add_rotation_priors(Eigen::MatrixXd* H, Eigen::VectorXd* b, const Keyframe* only = nullptr) const;

  DirectWindowConfig config_;
  DirectDepthConfig depth_;
  std::vector<Frame> frames_;
  Eigen::MatrixXd prior_H_;  // 8 per keyframe: ξ (6), a, b
  Eigen::VectorXd prior_b_;
  std::vector<RotationPrior> rotation_priors_;
};

}  // namespace fednav::vision::detail
