#include <fednav/fusion/sub_filter.hpp>

#include <fednav/core/error.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include <string>

namespace fednav::fusion {

SubFilter::SubFilter(int n_ins, GaussMarkovStates local, const Eigen::MatrixXd& P_ins0, KalmanConfig config)
    : n_ins_(n_ins), local_(std::move(local)), config_(config) {
  if (P_ins0.rows() != n_ins || P_ins0.cols() != n_ins) {
    throw Error("sub-filter: the INS prior is " + std::to_string(P_ins0.rows()) + "x" + std::to_string(P_ins0.cols()) +
                ", expected " + std::to_string(n_ins) + " square");
  }
  const int n = n_ins + local_.size();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P.topLeftCorner(n_ins, n_ins) = P_ins0;
  const std::vector<double>& prior = local_.initial_sigma.empty() ? local_.sigma : local_.initial_sigma;
  for (int i = 0; i < local_.size(); ++i) P(n_ins + i, n_ins + i) = std::max(prior[i] * prior[i], 1e-12);
  filter_ = KalmanFilter(Eigen::VectorXd::Zero(n), P, config_);
}

CovarianceCheck SubFilter::predict(const Eigen::MatrixXd& Phi_ins, const Eigen::MatrixXd& Q_ins, double q_scale,
                                   double dt) {
  return predict(Phi_ins, Q_ins, q_scale, dt, LocalTransition{});
}

CovarianceCheck SubFilter::predict(const Eigen::MatrixXd& Phi_ins, const Eigen::MatrixXd& Q_ins, double q_scale,
                                   double dt, const LocalTransition& leading) {
  const int n = size();
  const int k = static_cast<int>(leading.Phi.rows());
  if (k > local_.size() || leading.Phi.cols() != k || leading.Q.rows() != k || leading.Q.cols() != k) {
    throw Error("sub-filter: the local transition block is " + std::to_string(leading.Phi.rows()) + "x" +
                std::to_string(leading.Phi.cols()) + " for " + std::to_string(local_.size()) + " local states");
  }
  Eigen::VectorXd phi_l;
  Eigen::VectorXd q_l;
  local_.discretize(dt, phi_l, q_l);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  Phi.topLeftCorner(n_ins_, n_ins_) = Phi_ins;
  Q.topLeftCorner(n_ins_, n_ins_) = q_scale * Q_ins;
  // local states are not shared: no β split
  Phi.block(n_ins_, n_ins_, k, k) = leading.Phi;
  Q.block(n_ins_, n_ins_, k, k) = leading.Q;
  for (int i = k; i < local_.size(); ++i) {
    Phi(n_ins_ + i, n_ins_ + i) = phi_l[i];
    Q(n_ins_ + i, n_ins_ + i) = q_l[i];
  }
  return filter_.predict(Phi, Q);
}

Innovation SubFilter::innovation(const LinearMeasurement& meas) const {
  return filter_.innovation(meas.z, meas.H, meas.R);
}

UpdateResult SubFilter::update(const LinearMeasurement& meas, double gate) {
  return filter_.update(meas.z, meas.H, meas.R, gate);
}

void SubFilter::shift_common(const Eigen::VectorXd& dx) { filter_.x().head(n_ins_) -= dx; }

void SubFilter::add_local_covariance(int first_local, const Eigen::MatrixXd& dP) {
  const int k = static_cast<int>(dP.rows());
  if (first_local < 0 || first_local + k > size() - n_ins_ || dP.cols() != k) {
    throw Error("sub-filter: local covariance block out of range");
  }
  if (!dP.allFinite()) return;
  Eigen::MatrixXd P = filter_.P();
  P.block(n_ins_ + first_local, n_ins_ + first_local, k, k) += 0.5 * (dP + dP.transpose());
  filter_.set(filter_.x(), P);
}

void SubFilter::shift_local(int first_local, const Eigen::VectorXd& dx) {
  const int k = static_cast<int>(dx.size());
  if (first_local < 0 || first_local + k > size() - n_ins_) throw Error("sub-filter: local state block out of range");
  if (dx.allFinite()) filter_.x().segment(n_ins_ + first_local, k) -= dx;
}

void SubFilter::restart_local(int first_local, const Eigen::VectorXd& sigma) {
  const int k = static_cast<int>(sigma.size());
  if (first_local < 0 || first_local + k > size() - n_ins_) throw Error("sub-filter: local state block out of range");
  Eigen::VectorXd x = filter_.x();
  Eigen::MatrixXd P = filter_.P();
  const int i = n_ins_ + first_local;
  x.segment(i, k).setZero();
  P.middleRows(i, k).setZero();
  P.middleCols(i, k).setZero();
  P.block(i, i, k, k).diagonal() = sigma.array().square().matrix();
  filter_.set(x, P);
}

void SubFilter::reset_common(const Eigen::VectorXd& x_c, const Eigen::MatrixXd& P_c, double inflation,
                             bool split_local) {
  const int nl = size() - n_ins_;
  Eigen::VectorXd x = filter_.x();
  Eigen::MatrixXd P = filter_.P();
  if (nl > 0) {
    const Eigen::MatrixXd P_cc = P.topLeftCorner(n_ins_, n_ins_);
    const Eigen::MatrixXd P_lc = P.bottomLeftCorner(nl, n_ins_);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(P_cc);
    const Eigen::MatrixXd G = ldlt.solve(P_lc.transpose()).transpose();  // P_lc P_cc⁻¹
    x.tail(nl) += G * (x_c - x.head(n_ins_));
    const double s = split_local ? inflation : 1.0;  // inflation of the explained local part
    const Eigen::MatrixXd P_lc_new = std::sqrt(inflation * s) * G * P_c;
    P.bottomRightCorner(nl, nl) += G * (s * P_c - P_cc) * G.transpose();
    P.bottomLeftCorner(nl, n_ins_) = P_lc_new;
    P.topRightCorner(n_ins_, nl) = P_lc_new.transpose();
  }
  x.head(n_ins_) = x_c;
  P.topLeftCorner(n_ins_, n_ins_) = inflation * P_c;
  if (x.allFinite() && P.allFinite()) filter_.set(x, P);
}

void SubFilter::resynchronise_common(const Eigen::VectorXd& x_c, const Eigen::MatrixXd& P_c, double inflation) {
  const int nl = size() - n_ins_;
  Eigen::VectorXd x = filter_.x();
  Eigen::MatrixXd P = filter_.P();
  x.head(n_ins_) = x_c;
  P.topLeftCorner(n_ins_, n_ins_) = inflation * P_c;
  // The local states keep their own correlation with the common errors while the new common
  // block can carry it (the joint stays positive definite); otherwise, the common block being far
  // more certain than this filter's own, the correlation is dropped.
  if (nl > 0 && Eigen::LLT<Eigen::MatrixXd>(P).info() != Eigen::Success) {
    P.bottomLeftCorner(nl, n_ins_).setZero();
    P.topRightCorner(n_ins_, nl).setZero();
  }
  if (x.allFinite() && P.allFinite()) filter_.set(x, P);
}

}  // namespace fednav::fusion
