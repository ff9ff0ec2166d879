#include <fednav/lidar/scan_to_scan.hpp>

#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/lidar/scan_points.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

namespace fednav::lidar {
namespace {

void check(const ScanToScanConfig& c) {
  auto fail = [](const std::string& what) { throw Error("lidar::ScanToScan: " + what); };
  if (!(c.keyframe_distance >= 0.0) || !(c.keyframe_angle >= 0.0)) fail("keyframe thresholds must be >= 0");
  if (!(c.max_correction > 0.0) || !(c.max_correction_angle > 0.0)) fail("max_correction bounds must be positive");
  if (!(c.registration.voxel_size >= 0.0)) fail("registration.voxel_size must be >= 0");
  if (c.registration.normal_neighbors < 3) fail("registration.normal_neighbors must be >= 3 (point-to-plane ICP)");
}

cloud::PointCloud as_cloud(std::vector<Eigen::Vector3d> points) {
  cloud::PointCloud c;
  c.points = std::move(points);
  return c;
}

// The map from ξ, the registration's left perturbation in the keyframe's frame
// (T_keyframe_scan ← exp(ξ) T_keyframe_scan), to [δp; δφ], the scan-to-map odometry's perturbation
// in world axes about the body position t (scan_to_map.hpp): the world's left perturbation is
// Ad(T_world_keyframe) ξ = [ρ; φ], and exp([ρ; φ]) moves the body position by ρ + φ × t.
Matrix6d keyframe_to_world(const SE3& T_world_keyframe, const Eigen::Vector3d& t) {
  Matrix6d M = Matrix6d::Identity();
  M.topRightCorner<3, 3>() = -hat(t);
  return M * T_world_keyframe.adjoint();
}

}  // namespace

registration::PipelineConfig default_scan_to_scan_registration() {
  registration::PipelineConfig c;
  c.keypoints.voxel_size = 0.15;
  c.fine_icp.fail_on_degenerate = false;
  return c;
}

struct ScanToScan::Impl {
  // The reference scan with what the Fig. 2 pipeline needs of a target, made once.
  struct Keyframe {
    SE3 T_world_body;
    features::Keypoints keypoints;
    features::Keypoints dense;       // the pipeline's dense retry (none when off)
    registration::IcpTarget target;  // k-d tree and normals of its points
  };

  ScanToScanConfig config;
  registration::DegeneracyThresholds degeneracy;
  std::optional<Keyframe> keyframe;

  [[nodiscard]] features::Keypoints keypoints(const std::vector<Eigen::Vector3d>& points) const {
    return features::detect_voxel_sift(as_cloud(points), config.registration.keypoints);
  }
  [[nodiscard]] bool within_bounds(const SE3& correction, const SE3& T_keyframe_predicted, double search) const;
  [[nodiscard]] registration::RegistrationResult keypoint_stages(const std::vector<Eigen::Vector3d>& moved,
                                                                 const SE3& T_keyframe_predicted, double search) const;
  [[nodiscard]] registration::RegistrationResult register_moved(const std::vector<Eigen::Vector3d>& moved,
                                                                const SE3& T_keyframe_predicted, double search,
                                                                ScanToScanStage& stage) const;
  [[nodiscard]] ScanToMapResult in_world(const registration::RegistrationResult& r, const SE3& T_keyframe_predicted,
                                         const SE3& T_world_predicted) const;
};

// The correction moves the predicted body by at most max(max_correction, search) and turns it by
// at most max_correction_angle.
bool ScanToScan::Impl::within_bounds(const SE3& correction, const SE3& T_keyframe_predicted, double search) const {
  const SE3 corrected = correction * T_keyframe_predicted;
  const double shift = (corrected.translation() - T_keyframe_predicted.translation()).norm();
  return shift <= std::max(config.max_correction, search) &&
         correction.rotation().angle() <= config.max_correction_angle;
}

// Step 2 on the scan moved to the prediction: the correction T_keyframe ← moved scan by the
// keypoint stages, then by the dense retry; not converged (the reasons in failure_reason) when
// neither gives one within the bounds.
registration::RegistrationResult ScanToScan::Impl::keypoint_stages(const std::vector<Eigen::Vector3d>& moved,
                                                                   const SE3& T_keyframe_predicted,
                                                                   double search) const {
  const registration::PipelineConfig& c = config.registration;
  std::string why;
  const auto judged = [&](registration::RegistrationResult r, const char* what) {
    if (r.converged && !within_bounds(r.T_target_source, T_keyframe_predicted, search)) {
      r.converged = false;
      r.failure_reason = "the correction exceeds the bounds";
    }
    if (!r.converged) why += (why.empty() ? "" : "; ") + std::string(what) + r.failure_reason;
    return r;
  };
  registration::RegistrationResult r =
      judged(registration::register_keypoints(keypoints(moved), keyframe->keypoints, moved, keyframe->target, c), "");
  if (!r.converged && c.dense_retry_spacing > 0.0) {
    r = judged(registration::register_keypoints(registration::dense_retry_keypoints(as_cloud(moved), c),
                                                keyframe->dense, moved, keyframe->target, c),
               "on dense descriptors: ");
  }
  if (!r.converged) r.failure_reason = why;
  return r;
}

// Steps 2–3: the keypoint stages, else the fine ICP alone from the prediction, with the stage that
// gave the correction (kFailed: the reasons in failure_reason).
registration::RegistrationResult ScanToScan::Impl::register_moved(const std::vector<Eigen::Vector3d>& moved,
                                                                  const SE3& T_keyframe_predicted, double search,
                                                                  ScanToScanStage& stage) const {
  stage = ScanToScanStage::kKeypoints;
  registration::RegistrationResult r = keypoint_stages(moved, T_keyframe_predicted, search);
  if (r.converged || !config.icp_fallback) {
    if (!r.converged) stage = ScanToScanStage::kFailed;
    return r;
  }
  const std::string why = r.failure_reason;
  r = registration::icp(moved, keyframe->target, SE3(), config.registration.fine_icp);
  stage = r.converged ? ScanToScanStage::kFineIcp : ScanToScanStage::kFailed;
  if (!r.converged) r.failure_reason = why + "; fine ICP from the prediction: " + r.failure_reason;
  return r;
}

// Step 4: the result as the scan-to-map registration gives it, translation directions without
// information held at the prediction.
ScanToMapResult ScanToScan::Impl::in_world(const registration::RegistrationResult& r, const SE3& T_keyframe_predicted,
                                           const SE3& T_world_predicted) const {
  ScanToMapResult out;
  out.T_world_body = keyframe->T_world_body * r.T_target_source * T_keyframe_predicted;
  const Matrix6d G_inv = keyframe_to_world(keyframe->T_world_body, out.T_world_body.translation()).inverse();
  out.information = G_inv.transpose() * r.information * G_inv;
  const auto pairs = static_cast<double>(std::max<std::size_t>(r.num_inliers, 1));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.information.topLeftCorner<3, 3>() / pairs);
  Eigen::Vector3d t = out.T_world_body.translation();
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()(k) >= degeneracy.min_translation_eigenvalue) continue;
    const Eigen::Vector3d v = eig.eigenvectors().col(k);
    t += v * v.dot(T_world_predicted.translation() - t);
    out.held_directions.push_back(v);
  }
  out.T_world_body = SE3(out.T_world_body.rotation(), t);
  out.ok = out.converged = true;
  out.iterations = r.iterations;
  out.correspondences = out.planar = r.num_inliers;  // the fine ICP is point-to-plane
  out.fitness = r.fitness;
  out.weight_sum = pairs;
  out.residual_variance = r.residual_variance;
  out.degeneracy = registration::analyse_degeneracy(out.information, r.num_inliers);
  out.degeneracy_reason = registration::degeneracy_reason(out.degeneracy, degeneracy);
  return out;
}

ScanToScan::ScanToScan(const ScanToScanConfig& config, const registration::DegeneracyThresholds& degeneracy) {
  check(config);
  impl_ = std::make_unique<Impl>();
  impl_->config = config;
  impl_->degeneracy = degeneracy;
}

ScanToScan::~ScanToScan() = default;
ScanToScan::ScanToScan(ScanToScan&&) noexcept = default;
ScanToScan& ScanToScan::operator=(ScanToScan&&) noexcept = default;

std::vector<Eigen::Vector3d> ScanToScan::downsample(const std::vector<Eigen::Vector3d>& points_body) const {
  const double voxel = impl_->config.registration.voxel_size;
  if (voxel == 0.0) return points_body;
  return cloud::voxel_downsample(as_cloud(points_body), voxel).points;
}

bool ScanToScan::has_keyframe() const { return impl_->keyframe.has_value(); }

std::size_t ScanToScan::keyframe_size() const { return impl_->keyframe ? impl_->keyframe->target.size() : 0; }

ScanToScanResult ScanToScan::register_scan(const std::vector<Eigen::Vector3d>& points, const SE3& T_world_predicted,
                                           double search_distance) const {
  if (!impl_->keyframe) throw Error("lidar::ScanToScan: register_scan needs a keyframe");
  const SE3 T_keyframe_predicted = impl_->keyframe->T_world_body.inverse() * T_world_predicted;
  ScanToScanResult out;
  const registration::RegistrationResult r = impl_->register_moved(transformed(points, T_keyframe_predicted),
                                                                   T_keyframe_predicted, search_distance, out.stage);
  if (out.stage == ScanToScanStage::kFailed) {
    out.registration.T_world_body = T_world_predicted;
    out.registration.failure = r.failure_reason;
    return out;
  }
  out.registration = impl_->in_world(r, T_keyframe_predicted, T_world_predicted);
  return out;
}

bool ScanToScan::offer_keyframe(const std::vector<Eigen::Vector3d>& points, const SE3& T_world_body) {
  const ScanToScanConfig& c = impl_->config;
  if (impl_->keyframe) {
    const SE3 moved = impl_->keyframe->T_world_body.inverse() * T_world_body;
    if (moved.translation().norm() < c.keyframe_distance && moved.rotation().angle() < c.keyframe_angle) return false;
  }
  const cloud::PointCloud cloud = as_cloud(points);
  features::Keypoints dense;
  if (c.registration.dense_retry_spacing > 0.0) dense = registration::dense_retry_keypoints(cloud, c.registration);
  impl_->keyframe.emplace(Impl::Keyframe{T_world_body, impl_->keypoints(points), std::move(dense),
                                         registration::IcpTarget(cloud, c.registration.normal_neighbors)});
  return true;
}

}  // namespace fednav::lidar
