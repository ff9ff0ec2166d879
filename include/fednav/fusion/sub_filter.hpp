#pragma once
/// @file
/// A filter over [X_INS; X_local]: the INS error states (the common states every filter of the
/// federation shares, columns 0..n_ins−1) followed by the filter's own Gauss–Markov states. Sub-
/// filter 1 has the LiDAR errors as local states, sub-filter 2 the scale errors, the centralised
/// EKF both.

#include <fednav/fusion/kalman_filter.hpp>
#include <fednav/fusion/measurements.hpp>

#include <Eigen/Core>

namespace fednav::fusion {

/// An error-state filter with a common INS block and a local block.
class SubFilter {
 public:
  /// `P_ins0`: n_ins × n_ins prior of the INS errors; the local states start at zero with their
  /// stationary (or prior) variance.
  SubFilter(int n_ins, GaussMarkovStates local, const Eigen::MatrixXd& P_ins0, KalmanConfig config = {});

  /// Propagates over dt: the INS block with Φ_ins and `q_scale` · Q_ins (the information-sharing
  /// factor 1/β of the federated filter, 1 otherwise), the local block exactly.
  CovarianceCheck predict(const Eigen::MatrixXd& Phi_ins, const Eigen::MatrixXd& Q_ins, double q_scale, double dt);
  /// As above, but the first leading.Phi.rows() local states are propagated by the given block
  /// (e.g. the distance-driven LiDAR errors, lidar_error_transition) instead of their Gauss–Markov
  /// diagonal; the other local states as before.
  CovarianceCheck predict(const Eigen::MatrixXd& Phi_ins, const Eigen::MatrixXd& Q_ins, double q_scale, double dt,
                          const LocalTransition& leading);

  /// The innovation of a measurement without updating.
  [[nodiscard]] Innovation innovation(const LinearMeasurement& meas) const;
  /// Joseph-form update, refused when NIS > gate (gate ≤ 0: no gating).
  UpdateResult update(const LinearMeasurement& meas, double gate);

  /// x and P of the common (INS) block.
  [[nodiscard]] Eigen::VectorXd common_x() const { return filter_.x().head(n_ins_); }
  [[nodiscard]] Eigen::MatrixXd common_P() const { return filter_.P().topLeftCorner(n_ins_, n_ins_); }

  /// After the INS has been corrected by `dx`: the common estimate moves by −dx (x_c ← x_c − dx).
  void shift_common(const Eigen::VectorXd& dx);
  /// Replaces the common block by the fused (x_c, P_c) and then inflates it by `inflation` s
  /// (the fusion reset P_i = β_i⁻¹ P_g has s = 1/β_i). The local states take the fused
  /// information through their regression on the common ones, G = P_lc P_cc⁻¹:
  ///   x_l ← x_l + G (x_c' − x_c),  conditional covariance P_ll|c = P_ll − G P_cc Gᵀ kept.
  /// `split_local` (the consistent split): the part of the local states explained by the common
  /// ones is inflated with them, P_cc ← s P_c, P_lc ← s G P_c, P_ll ← P_ll|c + s G P_c Gᵀ.
  /// Otherwise only the common rows are: P_cc ← s P_c, P_lc ← √s G P_c, P_ll ← P_ll|c + G P_c Gᵀ
  /// (keeps the local marginals; over-confident when a local state is strongly correlated with the
  /// common ones, see docs/fusion.md).
  void reset_common(const Eigen::VectorXd& x_c, const Eigen::MatrixXd& P_c, double inflation = 1.0,
                    bool split_local = true);
  /// Resynchronises an excluded sub-filter to a solution it took no part in (the fused estimate
  /// of the other sub-filters): the common block becomes (x_c, s P_c); the local states, errors of
  /// this filter's own sensor, are not informed by that solution, so they keep their mean, their
  /// covariance and their correlation with the common errors (P_lc); the correlation is dropped
  /// (P_lc ← 0) when the new common block cannot carry it (the joint would not be positive
  /// definite). Their regression on the old common block (reset_common) would instead move them
  /// by the other sensors' drift and inflate them with that solution's covariance: a LiDAR filter
  /// resynchronised to a VO-only solution (position σ 1 m) came back unable to place itself.
  void resynchronise_common(const Eigen::VectorXd& x_c, const Eigen::MatrixXd& P_c, double inflation = 1.0);

  /// Adds the PSD matrix dP to the covariance of the local states first_local .. first_local +
  /// dP.rows() − 1 (0 = the first local state), e.g. a LiDAR error that may slide.
  void add_local_covariance(int first_local, const Eigen::MatrixXd& dP);
  /// Moves the local states first_local .. first_local + dx.size() − 1 by −dx (their mean only: the
  /// caller takes dx out of the sensor's output instead, e.g. a LiDAR offset held constant).
  void shift_local(int first_local, const Eigen::VectorXd& dx);
  /// Restarts the local states first_local .. first_local + sigma.size() − 1: mean 0, variance
  /// sigma², uncorrelated with every other state (what the filter knew of them is dropped).
  void restart_local(int first_local, const Eigen::VectorXd& sigma);

  [[nodiscard]] int n_ins() const { return n_ins_; }
  [[nodiscard]] int size() const { return filter_.size(); }
  /// Column of the first local state.
  [[nodiscard]] int local_offset() const { return n_ins_; }
  [[nodiscard]] const KalmanFilter& filter() const { return filter_; }

 private:
  int n_ins_;
  GaussMarkovStates local_;
  KalmanConfig config_;
  KalmanFilter filter_;
};

}  // namespace fednav::fusion
