#include <fednav/core/error.hpp>
#include <fednav/eval/alignment.hpp>

#include <Eigen/SVD>

#include <cmath>

#include <vector>

namespace fednav::eval {

std::string to_string(Alignment alignment) {
  switch (alignment) {
    case Alignment::none:
      return "none";
    case Alignment::se3:
      return "se3";
    case Alignment::sim3:
      return "sim3";
  }
  return "none";
}

Alignment parse_alignment(const std::string& text) {
  if (text == "none") return Alignment::none;
  if (text == "se3") return Alignment::se3;
  if (text == "sim3") return Alignment::sim3;
  throw Error("alignment '" + text + "' is not one of none, se3, sim3");
}

AlignmentResult umeyama(std::span<const Eigen::Vector3d> est, std::span<const Eigen::Vector3d> ref, bool with_scale) {
  if (est.size() != ref.size()) throw Error("alignment: the point sets differ in size");
  if (est.size() < 3) {
    throw Error("alignment: needs at least 3 matched poses, got " + std::to_string(est.size()));
  }
  const auto n = static_cast<double>(est.size());
  // Means (eq. 34, 35).
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_ref = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    mean_est += est[i];
    mean_ref += ref[i];
  }
  mean_est /= n;
  mean_ref /= n;
  // Variance of the estimate (eq. 36) and cross-covariance (eq. 38).
  double variance_est = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d de = est[i] - mean_est;
    variance_est += de.squaredNorm();
    covariance += (ref[i] - mean_ref) * de.transpose();
  }
  variance_est /= n;
  covariance /= n;
  if (!covariance.allFinite() || !std::isfinite(variance_est)) {
    throw Error("alignment: the matched positions are too large for a finite covariance");
  }

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  // Rank ≥ 2 is needed (m − 1 in the paper); relative to the largest singular value so that the
  // test does not depend on the units of the positions.
  if (!(d(0) > 0.0) || !(d(1) > 1e-12 * d(0))) {
    throw Error(
        "alignment: degenerate point set (the matched positions are collinear or coincide), "
        "Umeyama alignment is not possible");
  }
  // S (eq. 43): a reflection is turned into the nearest rotation.
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // eq. 40

  AlignmentResult result;
  result.scale = with_scale ? d.dot(s) / variance_est : 1.0;  // eq. 42
  result.T_ref_est.linear() = R;
  result.T_ref_est.translation() = mean_ref - result.scale * (R * mean_est);  // eq. 41
  result.count = est.size();
  return result;
}

AlignmentResult align(PosePairs& pairs, Alignment alignment) {
  if (alignment == Alignment::none) return {};
  std::vector<Eigen::Vector3d> est(pairs.size());
  std::vector<Eigen::Vector3d> ref(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    est[i] = pairs.est[i].translation();
    ref[i] = pairs.ref[i].translation();
  }
  const AlignmentResult result = umeyama(est, ref, alignment == Alignment::sim3);
  for (Eigen::Isometry3d& pose : pairs.est) {
    pose.translation() *= result.scale;
    pose = result.T_ref_est * pose;
  }
  return result;
}

}  // namespace fednav::eval
