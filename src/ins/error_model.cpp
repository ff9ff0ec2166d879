#include <fednav/core/error.hpp>
#include <fednav/ins/error_model.hpp>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <string>

namespace fednav::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;

// Diagonal of the continuous noise density Q_c from the IMU's figures (ImuNoise units squared).
MatrixXd noise_density(const ImuNoise& n) {
  MatrixXd Qc = MatrixXd::Zero(noise::kSize, noise::kSize);
  Qc.block<3, 3>(noise::kAccel, noise::kAccel).diagonal().setConstant(n.accel_noise_density * n.accel_noise_density);
  Qc.block<3, 3>(noise::kGyro, noise::kGyro).diagonal().setConstant(n.gyro_noise_density * n.gyro_noise_density);
  Qc.block<3, 3>(noise::kAccBias, noise::kAccBias)
      .diagonal()
      .setConstant(n.accel_bias_random_walk * n.accel_bias_random_walk);
  Qc.block<3, 3>(noise::kGyroBias, noise::kGyroBias)
      .diagonal()
      .setConstant(n.gyro_bias_random_walk * n.gyro_bias_random_walk);
  return Qc;
}

// −1/τ for a Gauss–Markov bias, 0 for a random walk.
double decay(double tau) { return tau > 0.0 ? -1.0 / tau : 0.0; }

ErrorStateModel make_15(const Matrix3d& C, const Eigen::Vector3d& f_nav, const Eigen::Vector3d& w_ie,
                        const ImuNoise& n) {
  using namespace err15;
  ErrorStateModel m;
  m.kind = ErrorModelKind::k15;
  m.F = MatrixXd::Zero(kSize, kSize);
  m.G = MatrixXd::Zero(kSize, noise::kSize);
  m.F.block<3, 3>(kPos, kVel) = Matrix3d::Identity();  // δṗ = δv
  m.F.block<3, 3>(kVel, kVel) = -2.0 * hat(w_ie);      // Coriolis
  m.F.block<3, 3>(kVel, kAtt) = hat(f_nav);            // f^n × φ
  m.F.block<3, 3>(kVel, kAccBias) = C;                 // C ∇
  m.F.block<3, 3>(kAtt, kAtt) = -hat(w_ie);            // −ω_ie × φ
  m.F.block<3, 3>(kAtt, kGyroBias) = -C;               // −C ε
  m.F.block<3, 3>(kAccBias, kAccBias).diagonal().setConstant(decay(n.accel_bias_correlation_time));
  m.F.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(decay(n.gyro_bias_correlation_time));
  m.G.block<3, 3>(kVel, noise::kAccel) = C;
  m.G.block<3, 3>(kAtt, noise::kGyro) = -C;
  m.G.block<3, 3>(kAccBias, noise::kAccBias) = Matrix3d::Identity();
  m.G.block<3, 3>(kGyroBias, noise::kGyroBias) = Matrix3d::Identity();
  m.Qc = noise_density(n);
  return m;
}

// Eq. 8: the horizontal rows of the 15-state model with nav-frame biases.
ErrorStateModel make_12(const Matrix3d& C, const Eigen::Vector3d& f_nav, const Eigen::Vector3d& w_ie,
                        const ImuNoise& n) {
  using namespace err12;
  ErrorStateModel m;
  m.kind = ErrorModelKind::k12;
  m.F = MatrixXd::Zero(kSize, kSize);
  m.G = MatrixXd::Zero(kSize, noise::kSize);
  m.F(kPosE, kVelE) = 1.0;
  m.F(kPosN, kVelN) = 1.0;
  m.F.block<2, 2>(kVelE, kVelE) = (-2.0 * hat(w_ie)).topLeftCorner<2, 2>();
  m.F.block<2, 3>(kVelE, kPhiE) = hat(f_nav).topRows<2>();
  m.F(kVelE, kAccBiasE) = 1.0;
  m.F(kVelN, kAccBiasN) = 1.0;
  m.F.block<3, 3>(kPhiE, kPhiE) = -hat(w_ie);
  m.F.block<3, 3>(kPhiE, kGyroBiasE) = -Matrix3d::Identity();
  m.F.block<2, 2>(kAccBiasE, kAccBiasE).diagonal().setConstant(decay(n.accel_bias_correlation_time));
  m.F.block<3, 3>(kGyroBiasE, kGyroBiasE).diagonal().setConstant(decay(n.gyro_bias_correlation_time));
  m.G.block<2, 3>(kVelE, noise::kAccel) = C.topRows<2>();
  m.G.block<3, 3>(kPhiE, noise::kGyro) = -C;
  m.G.block<2, 3>(kAccBiasE, noise::kAccBias) = C.topRows<2>();  // body-axis bias noise seen in nav axes
  m.G.block<3, 3>(kGyroBiasE, noise::kGyroBias) = C;
  m.Qc = noise_density(n);
  return m;
}

void check_dt(double dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    throw Error("error model: discretisation interval must be finite and non-negative, got " + std::to_string(dt));
  }
}

// Φ = Σ (FΔt)^k / k!, Q_d = Σ_{k≥1} M_k Δt^k / k! with M_1 = Q, M_{k+1} = F M_k + M_k Fᵀ: the Taylor
// series of Van Loan's block exponential, term by term, until the terms fall below 1e-17 of the
// sums (with ‖FΔt‖₁ ≤ 1 they fall at least as 1/k!).
template <int N>
void van_loan_series(const MatrixXd& F, const MatrixXd& Q, double dt, DiscreteErrorModel& out) {
  using Mat = Eigen::Matrix<double, N, N>;
  const Mat Fdt = F * dt;
  const Eigen::Index n = F.rows();
  Mat Phi = Mat::Identity(n, n) + Fdt;
  Mat phi_term = Fdt;
  Mat M = Q * dt;  // M_k Δt^k / k!
  Mat Qd = M;
  for (int k = 2; k <= 30; ++k) {
    phi_term = (phi_term * Fdt / static_cast<double>(k)).eval();
    const Mat X = Fdt * M / static_cast<double>(k);
    M = X + X.transpose();
    Phi += phi_term;
    Qd += M;
    if (phi_term.cwiseAbs().maxCoeff() <= 1e-17 * Phi.cwiseAbs().maxCoeff() &&
        M.cwiseAbs().maxCoeff() <= 1e-17 * Qd.cwiseAbs().maxCoeff()) {
      break;
    }
  }
  out.Phi = Phi;
  out.Qd = 0.5 * (Qd + Qd.transpose());
}

}  // namespace

int error_state_size(ErrorModelKind kind) { return kind == ErrorModelKind::k12 ? err12::kSize : err15::kSize; }

ErrorStateModel make_error_model(ErrorModelKind kind, const InsState& ins, const ImuSample& imu, const ImuNoise& noise,
                                 const NavFrameConfig& frame) {
  const Matrix3d C = ins.R_nav_body.matrix();
  const Eigen::Vector3d f_nav = C * (imu.specific_force - ins.accel_bias);
  const Eigen::Vector3d w_ie = earth_rate_nav(frame);
  return kind == ErrorModelKind::k12 ? make_12(C, f_nav, w_ie, noise) : make_15(C, f_nav, w_ie, noise);
}

DiscreteErrorModel discretize_van_loan(const ErrorStateModel& model, double dt) {
  check_dt(dt);
  const Eigen::Index n = model.F.rows();
  const MatrixXd Q = model.G * model.Qc * model.G.transpose();
  DiscreteErrorModel d;
  if ((model.F * dt).cwiseAbs().colwise().sum().maxCoeff() <= 1.0) {
    // The IMU-rate case: the Taylor series of Van Loan's block exponential, on fixed-size matrices.
    if (n == err15::kSize) {
      van_loan_series<err15::kSize>(model.F, Q, dt, d);
    } else if (n == err12::kSize) {
      van_loan_series<err12::kSize>(model.F, Q, dt, d);
    } else {
      van_loan_series<Eigen::Dynamic>(model.F, Q, dt, d);
    }
    return d;
  }
  // Van Loan (1978): exp([[−F, Q], [0, Fᵀ]] Δt) = [[·, Φ⁻¹ Q_d], [0, Φᵀ]].
  MatrixXd A = MatrixXd::Zero(2 * n, 2 * n);
  A.topLeftCorner(n, n) = -model.F * dt;
  A.topRightCorner(n, n) = Q * dt;
  A.bottomRightCorner(n, n) = model.F.transpose() * dt;
  const MatrixXd B = A.exp();
  d.Phi = B.bottomRightCorner(n, n).transpose();
  const MatrixXd Qd = d.Phi * B.topRightCorner(n, n);
  d.Qd = 0.5 * (Qd + Qd.transpose());
  return d;
}

DiscreteErrorModel discretize_first_order(const ErrorStateModel& model, double dt) {
  check_dt(dt);
  const Eigen::Index n = model.F.rows();
  DiscreteErrorModel d;
  d.Phi = MatrixXd::Identity(n, n) + model.F * dt;
  d.Qd = model.G * model.Qc * model.G.transpose() * dt;
  return d;
}

ErrorCorrection correction_from_error_state(ErrorModelKind kind, const Eigen::VectorXd& dx, const InsState& ins) {
  const int n = error_state_size(kind);
  if (dx.size() != n) {
    throw Error("error model: correction vector has " + std::to_string(dx.size()) + " entries, the model has " +
                std::to_string(n));
  }
  if (!dx.allFinite()) throw Error("error model: correction vector is not finite");
  ErrorCorrection c;
  if (kind == ErrorModelKind::k15) {
    using namespace err15;
    c.delta_p_nav = dx.segment<3>(kPos);
    c.delta_v_nav = dx.segment<3>(kVel);
    c.phi_nav = dx.segment<3>(kAtt);
    c.accel_bias_body = dx.segment<3>(kAccBias);
    c.gyro_bias_body = dx.segment<3>(kGyroBias);
    return c;
  }
  using namespace err12;
  const Matrix3d Ct = ins.R_nav_body.matrix().transpose();
  c.delta_p_nav = Eigen::Vector3d(dx(kPosE), dx(kPosN), 0.0);
  c.delta_v_nav = Eigen::Vector3d(dx(kVelE), dx(kVelN), 0.0);
  c.phi_nav = dx.segment<3>(kPhiE);
  c.accel_bias_body = Ct * Eigen::Vector3d(dx(kAccBiasE), dx(kAccBiasN), 0.0);
  c.gyro_bias_body = Ct * dx.segment<3>(kGyroBiasE);
  return c;
}

Eigen::Matrix<double, 15, 1> error_state_between(const InsState& ins, const InsState& truth) {
  using namespace err15;
  Eigen::Matrix<double, 15, 1> dx;
  dx.segment<3>(kPos) = ins.p_nav - truth.p_nav;
  dx.segment<3>(kVel) = ins.v_nav - truth.v_nav;
  dx.segment<3>(kAtt) = (truth.R_nav_body * ins.R_nav_body.inverse()).log();
  dx.segment<3>(kAccBias) = truth.accel_bias - ins.accel_bias;
  dx.segment<3>(kGyroBias) = truth.gyro_bias - ins.gyro_bias;
  return dx;
}

Eigen::VectorXd error_state_between(ErrorModelKind kind, const InsState& ins, const InsState& truth) {
  const Eigen::Matrix<double, 15, 1> e = error_state_between(ins, truth);
  if (kind == ErrorModelKind::k15) return e;
  const Matrix3d C = ins.R_nav_body.matrix();
  const Eigen::Vector3d accel_nav = C * e.segment<3>(err15::kAccBias);
  const Eigen::Vector3d gyro_nav = C * e.segment<3>(err15::kGyroBias);
  Eigen::VectorXd dx(err12::kSize);
  dx << e.segment<2>(err15::kPos), e.segment<2>(err15::kVel), e.segment<3>(err15::kAtt), accel_nav.head<2>(), gyro_nav;
  return dx;
}

}  // namespace fednav::ins
