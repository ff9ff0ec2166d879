#pragma once
/// @file
/// A Kalman filter over an error state of run-time size: prediction with the discrete transition
/// Φ and process noise Q_d, measurement update in Joseph form, symmetrisation and a positive-
/// definiteness check after every step (repaired and reported, never NaN), NIS and χ² gating.

#include <Eigen/Core>

namespace fednav::fusion {

/// What a covariance check found and did.
struct CovarianceCheck {
  bool repaired = false;        ///< true when eigenvalues were lifted to the floor
  bool rejected = false;        ///< true when the new covariance was not finite and the old one was kept
  double min_eigenvalue = 0.0;  ///< smallest eigenvalue before repair (computed only when P failed Cholesky)
};

/// Symmetrises `P`; when it fails a Cholesky test (or a variance is below `floor`), lifts its
/// eigenvalues below `floor` (≥ 0) to `floor`. `P` must be finite.
[[nodiscard]] CovarianceCheck make_positive_definite(Eigen::MatrixXd& P, double floor);

/// The innovation of one measurement and its statistics.
struct Innovation {
  Eigen::VectorXd residual;  ///< ν = z − H x
  Eigen::MatrixXd S;         ///< H P Hᵀ + R
  double nis = 0.0;          ///< νᵀ S⁻¹ ν
  bool valid = false;        ///< false when S is not positive definite or ν is not finite
};

/// The outcome of one update.
struct UpdateResult {
  Innovation innovation;       ///< computed before the update
  bool applied = false;        ///< the state and covariance were changed
  bool gated_out = false;      ///< rejected by the χ² gate
  CovarianceCheck covariance;  ///< check of the posterior covariance
};

/// Settings of the filter's numerical safeguards.
struct KalmanConfig {
  double variance_floor = 1e-14;  ///< smallest eigenvalue allowed in P (units²); higher → more regularised
};

/// x̂ and P of an error state, with Φ/Q_d prediction and Joseph-form updates.
class KalmanFilter {
 public:
  KalmanFilter() = default;
  /// Starts from x0, P0 (square, same size, finite; P0 is symmetrised and made PD).
  KalmanFilter(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0, KalmanConfig config = {});

  /// x ← Φ x, P ← Φ P Φᵀ + Q_d. A non-finite result keeps the previous state and is reported.
  CovarianceCheck predict(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Qd);

  /// ν, S and NIS of measurement z = H x + v, v ~ N(0, R), without changing the filter.
  [[nodiscard]] Innovation innovation(const Eigen::VectorXd& z, const Eigen::MatrixXd& H,
                                      const Eigen::MatrixXd& R) const;

  /// Joseph-form update with z = H x + v. When `gate` > 0 the update is refused if NIS > gate
  /// (the χ² quantile of the caller's choice). An invalid innovation is refused too.
  UpdateResult update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, double gate = 0.0);

  [[nodiscard]] int size() const { return static_cast<int>(x_.size()); }
  [[nodiscard]] const Eigen::VectorXd& x() const { return x_; }
  [[nodiscard]] const Eigen::MatrixXd& P() const { return P_; }
  /// Replaces the state (sizes must match; P is symmetrised and made PD).
  void set(const Eigen::VectorXd& x, const Eigen::MatrixXd& P);
  Eigen::VectorXd& x() { return x_; }

 private:
  KalmanConfig config_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
};

}  // namespace fednav::fusion
