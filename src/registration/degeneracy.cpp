#include <fednav/registration/degeneracy.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <sstream>

namespace fednav::registration {
namespace {

double condition(const Eigen::Vector3d& ascending) {
  if (!(ascending(0) > 0.0)) return std::numeric_limits<double>::infinity();
  return ascending(2) / ascending(0);
}

}  // namespace

Degeneracy analyse_degeneracy(const Matrix6d& H, std::size_t count) {
  Degeneracy d;
  if (count == 0 || !H.allFinite()) return d;
  const Matrix6d A = H / static_cast<double>(count);
  Eigen::SelfAdjointEigenSolver<Matrix6d> full(A, Eigen::EigenvaluesOnly);
  d.eigenvalues = full.eigenvalues();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> trans;
  trans.computeDirect(A.topLeftCorner<3, 3>());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot;
  rot.computeDirect(A.bottomRightCorner<3, 3>());
  d.translation_eigenvalues = trans.eigenvalues().cwiseMax(0.0);
  d.rotation_eigenvalues = rot.eigenvalues().cwiseMax(0.0);
  d.translation_condition = condition(d.translation_eigenvalues);
  d.rotation_condition = condition(d.rotation_eigenvalues);
  d.weakest_translation = trans.eigenvectors().col(0);
  d.weakest_rotation = rot.eigenvectors().col(0);
  return d;
}

std::string degeneracy_reason(const Degeneracy& d, const DegeneracyThresholds& t) {
  std::ostringstream out;
  if (d.translation_eigenvalues(0) < t.min_translation_eigenvalue) {
    out << "degenerate: translation along (" << d.weakest_translation.transpose() << ") is not constrained (eigenvalue "
        << d.translation_eigenvalues(0) << " < " << t.min_translation_eigenvalue << ")";
  } else if (!(d.rotation_eigenvalues(2) > 0.0) ||
             d.rotation_eigenvalues(0) < t.min_rotation_ratio * d.rotation_eigenvalues(2)) {
    out << "degenerate: rotation about (" << d.weakest_rotation.transpose() << ") is not constrained (eigenvalue ratio "
        << d.rotation_eigenvalues(0) / d.rotation_eigenvalues(2) << " < " << t.min_rotation_ratio << ")";
  }
  return out.str();
}

}  // namespace fednav::registration
