#include <fednav/registration/rigid_fit.hpp>

#include <Eigen/SVD>

namespace fednav::registration {

std::optional<SE3> fit_rigid(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                             const std::vector<double>& weights) {
  const std::size_t n = source.size();
  if (n < 3 || target.size() != n || (!weights.empty() && weights.size() != n)) return std::nullopt;
  const auto weight = [&](std::size_t i) { return weights.empty() ? 1.0 : weights[i]; };

  double total = 0.0;
  Eigen::Vector3d mean_source = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_target = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    total += weight(i);
    mean_source += weight(i) * source[i];
    mean_target += weight(i) * target[i];
  }
  if (!(total > 0.0)) return std::nullopt;
  mean_source /= total;
  mean_target /= total;

  // Cross-covariance Σ w (q − q̄)(p − p̄)ᵀ; R = U diag(1, 1, det(U Vᵀ)) Vᵀ (Umeyama eq. 39–40).
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    cross += weight(i) * (target[i] - mean_target) * (source[i] - mean_source).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sigma = svd.singularValues();
  if (!(sigma(0) > 0.0) || sigma(1) < 1e-12 * sigma(0)) return std::nullopt;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  if (!R.allFinite()) return std::nullopt;
  const SO3 rotation(R);
  return SE3(rotation, mean_target - rotation * mean_source);
}

}  // namespace fednav::registration
