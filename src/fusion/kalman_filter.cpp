#include <fednav/fusion/kalman_filter.hpp>

#include <fednav/core/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <string>

namespace fednav::fusion {

CovarianceCheck make_positive_definite(Eigen::MatrixXd& P, double floor) {
  CovarianceCheck check;
  P = 0.5 * (P + P.transpose()).eval();
  // A Cholesky factorisation is the cheap test; the eigen-decomposition runs only when it fails.
  if (Eigen::LLT<Eigen::MatrixXd>(P).info() == Eigen::Success && P.diagonal().minCoeff() >= floor) {
    return check;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(P);
  const Eigen::VectorXd& values = eig.eigenvalues();
  check.min_eigenvalue = values.size() > 0 ? values.minCoeff() : 0.0;
  if (check.min_eigenvalue < floor) {
    const Eigen::VectorXd lifted = values.cwiseMax(floor);
    P = eig.eigenvectors() * lifted.asDiagonal() * eig.eigenvectors().transpose();
    P = 0.5 * (P + P.transpose()).eval();
    check.repaired = true;
  }
  return check;
}

KalmanFilter::KalmanFilter(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0, KalmanConfig config)
    : config_(config) {
  set(x0, P0);
}

void KalmanFilter::set(const Eigen::VectorXd& x, const Eigen::MatrixXd& P) {
  if (P.rows() != x.size() || P.cols() != x.size()) {
    throw Error("Kalman filter: covariance is " + std::to_string(P.rows()) + "x" + std::to_string(P.cols()) +
                " for a state of size " + std::to_string(x.size()));
  }
  if (!x.allFinite() || !P.allFinite()) throw Error("Kalman filter: state or covariance is not finite");
  x_ = x;
  P_ = P;
  (void)make_positive_definite(P_, config_.variance_floor);
}

CovarianceCheck KalmanFilter::predict(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Qd) {
  Eigen::VectorXd x = Phi * x_;
  Eigen::MatrixXd P = Phi * P_ * Phi.transpose() + Qd;
  if (!x.allFinite() || !P.allFinite()) {
    CovarianceCheck check;
    check.rejected = true;
    return check;
  }
  P = 0.5 * (P + P.transpose()).eval();
  x_ = std::move(x);
  P_ = std::move(P);
  return make_positive_definite(P_, config_.variance_floor);
}

Innovation KalmanFilter::innovation(const Eigen::VectorXd& z, const Eigen::MatrixXd& H,
                                    const Eigen::MatrixXd& R) const {
  Innovation in;
  in.residual = z - H * x_;
  in.S = H * P_ * H.transpose() + R;
  in.S = 0.5 * (in.S + in.S.transpose()).eval();
  if (!in.residual.allFinite() || !in.S.allFinite()) return in;
  Eigen::LLT<Eigen::MatrixXd> llt(in.S);
  if (llt.info() != Eigen::Success) return in;
  in.nis = in.residual.dot(llt.solve(in.residual));
  in.valid = std::isfinite(in.nis);
  return in;
}

UpdateResult KalmanFilter::update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                                  double gate) {
  UpdateResult result;
  result.innovation = innovation(z, H, R);
  if (!result.innovation.valid) return result;
  if (gate > 0.0 && result.innovation.nis > gate) {
    result.gated_out = true;
    return result;
  }
  // K = P Hᵀ S⁻¹ through the Cholesky factor of S (S symmetric, so K = (S⁻¹ H P)ᵀ).
  const Eigen::LLT<Eigen::MatrixXd> llt(result.innovation.S);
  const Eigen::MatrixXd K = llt.solve(H * P_).transpose();
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(size(), size()) - K * H;
  Eigen::VectorXd x = x_ + K * result.innovation.residual;
  Eigen::MatrixXd P = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  if (!x.allFinite() || !P.allFinite()) {
    result.covariance.rejected = true;
    return result;
  }
  result.covariance = make_positive_definite(P, config_.variance_floor);
  x_ = std::move(x);
  P_ = std::move(P);
  result.applied = true;
  return result;
}

}  // namespace fednav::fusion
