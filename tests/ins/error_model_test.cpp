#include "analytic_motion.hpp"

#include <fednav/core/error.hpp>
#include <fednav/ins/error_model.hpp>
#include <fednav/ins/strapdown.hpp>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <array>
#include <cmath>

namespace fednav::ins {
namespace {

using Vector15d = Eigen::Matrix<double, 15, 1>;

// The INS state that is wrong by δx (15-state convention) relative to `truth`.
InsState perturb(const InsState& truth, const Vector15d& dx) {
  InsState s = truth;
  s.p_nav += dx.segment<3>(err15::kPos);
  s.v_nav += dx.segment<3>(err15::kVel);
  s.R_nav_body = SO3::exp(-dx.segment<3>(err15::kAtt)) * truth.R_nav_body;  // R_ins = (I − [φ×]) R_true
  s.accel_bias = truth.accel_bias - dx.segment<3>(err15::kAccBias);         // ∇ = b − b̂
  s.gyro_bias = truth.gyro_bias - dx.segment<3>(err15::kGyroBias);
  return s;
}

Vector15d typical_error() {
  Vector15d dx;
  dx << 0.1, -0.05, 0.02, 0.02, 0.01, -0.01, 2e-3, -1e-3, 3e-3, 0.01, -0.02, 0.015, 1e-4, -2e-4, 1.5e-4;
  return dx;
}

double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

TEST(ErrorModel, Phi15PredictsHowAnInjectedErrorPropagatesInTheNonlinearIns) {
  const auto motion = test::smooth_motion();
  const double t0 = 2.0;
  const double T = 0.005;
  const Vector15d dx0 = typical_error();
  NavFrameConfig frame;
  frame.earth_rotation = true;
  frame.latitude_rad = 0.9;
  StrapdownConfig config;
  config.frame = frame;
  Strapdown nominal(config, motion.state(t0));
  Strapdown wrong(config, perturb(motion.state(t0), dx0));
  nominal.propagate(motion.imu(t0));
  wrong.propagate(motion.imu(t0));
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(15, 15);
  for (int k = 1; k <= 1000; ++k) {  // 5 s
    const ErrorStateModel m =
        make_error_model(ErrorModelKind::k15, nominal.state(), *nominal.last_sample(), ImuNoise{}, frame);
    Phi = discretize_van_loan(m, T).Phi * Phi;
    const ImuSample s = motion.imu(t0 + k * T);
    nominal.propagate(s);
    wrong.propagate(s);
  }
  const Vector15d actual = error_state_between(wrong.state(), nominal.state());
  const Vector15d predicted = Phi * dx0;
  EXPECT_GT(actual.segment<3>(err15::kPos).norm(), 0.3);  // the error grew: the check is not trivial
  for (int block : {err15::kPos, err15::kVel, err15::kAtt, err15::kAccBias, err15::kGyroBias}) {
    EXPECT_LT(relative(predicted.segment<3>(block), actual.segment<3>(block)), 0.01) << "block " << block;
  }
}

TEST(ErrorModel, Phi12PredictsTheHorizontalChannelOfAGroundRobot) {
  // Translation only, at a fixed small tilt, so that the nav-frame biases of eq. 8 are constant.
  test::AnalyticMotion motion;
  motion.position = {test::Wave{2.0, 0.5, 0.0, 0.3, 0.0}, test::Wave{1.5, 0.4, 1.0, 0.1, 0.0}, test::Wave{}};
  motion.yaw = test::Wave{0, 0, 0, 0, 0.7};
  motion.pitch = test::Wave{0, 0, 0, 0, 0.03};
  motion.roll = test::Wave{0, 0, 0, 0, -0.02};
  const double t0 = 1.0;
  const double T = 0.005;
  Eigen::VectorXd dx0(12);
  dx0 << 0.1, -0.05, 0.02, 0.01, 2e-3, -1e-3, 3e-3, 0.01, -0.02, 1e-4, -2e-4, 1.5e-4;
  const InsState truth = motion.state(t0);
  const Eigen::Matrix3d Ct = truth.R_nav_body.matrix().transpose();
  Vector15d dx15 = Vector15d::Zero();
  dx15.segment<2>(err15::kPos) = dx0.segment<2>(err12::kPosE);
  dx15.segment<2>(err15::kVel) = dx0.segment<2>(err12::kVelE);
  dx15.segment<3>(err15::kAtt) = dx0.segment<3>(err12::kPhiE);
  dx15.segment<3>(err15::kAccBias) = Ct * Eigen::Vector3d(dx0(err12::kAccBiasE), dx0(err12::kAccBiasN), 0.0);
  dx15.segment<3>(err15::kGyroBias) = Ct * dx0.segment<3>(err12::kGyroBiasE);
  StrapdownConfig config;
  config.hold_vertical = true;
  Strapdown nominal(config, truth);
  Strapdown wrong(config, perturb(truth, dx15));
  nominal.propagate(motion.imu(t0));
  wrong.propagate(motion.imu(t0));
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(12, 12);
  for (int k = 1; k <= 1000; ++k) {
    const ErrorStateModel m =
        make_error_model(ErrorModelKind::k12, nominal.state(), *nominal.last_sample(), ImuNoise{});
    Phi = discretize_van_loan(m, T).Phi * Phi;
    const ImuSample s = motion.imu(t0 + k * T);
    nominal.propagate(s);
    wrong.propagate(s);
  }
  const Vector15d e = error_state_between(wrong.state(), nominal.state());
  const Eigen::VectorXd predicted = Phi * dx0;
  EXPECT_LT(relative(predicted.segment<2>(err12::kPosE), e.segment<2>(err15::kPos)), 0.01);
  EXPECT_LT(relative(predicted.segment<2>(err12::kVelE), e.segment<2>(err15::kVel)), 0.01);
  EXPECT_LT(relative(predicted.segment<3>(err12::kPhiE), e.segment<3>(err15::kAtt)), 0.01);
}

TEST(ErrorModel, F15MatchesFiniteDifferencesOfTheMechanisation) {
  const auto motion = test::smooth_motion();
  const double t = 4.0;
  const double dt = 1e-4;
  NavFrameConfig frame;
  frame.earth_rotation = true;
  frame.latitude_rad = 0.5;
  StrapdownConfig config;
  config.frame = frame;
  config.nominal_period = dt;
  InsState base = motion.state(t);
  base.accel_bias = Eigen::Vector3d(0.02, -0.01, 0.03);
  base.gyro_bias = Eigen::Vector3d(1e-3, 2e-3, -1e-3);
  auto step = [&](const InsState& start) {
    Strapdown ins(config, start);
    ins.propagate(motion.imu(t));
    ins.propagate(motion.imu(t + dt));
    return ins.state();
  };
  const InsState after = step(base);
  Eigen::MatrixXd J(15, 15);
  const double h = 1e-6;
  for (int i = 0; i < 15; ++i) {
    const Vector15d e = Vector15d::Unit(i) * h;
    J.col(i) =
        (error_state_between(step(perturb(base, e)), after) - error_state_between(step(perturb(base, -e)), after)) /
        (2.0 * h);
  }
  const Eigen::MatrixXd F_fd = (J - Eigen::MatrixXd::Identity(15, 15)) / dt;
  const ErrorStateModel m = make_error_model(ErrorModelKind::k15, base, motion.imu(t), ImuNoise{}, frame);
  EXPECT_LT((F_fd - m.F).cwiseAbs().maxCoeff(), 2e-3) << "F_fd:\n" << F_fd << "\nF:\n" << m.F;
}

TEST(ErrorModel, TwelveStateIsTheHorizontalSubModelOfFifteenStateWhenBodyIsNav) {
  InsState ins;  // R = I: body and nav axes coincide, so nav- and body-frame biases are the same
  ImuSample imu;
  imu.specific_force = Eigen::Vector3d(0.3, -0.4, 9.7);
  NavFrameConfig frame;
  frame.earth_rotation = true;
  frame.latitude_rad = 0.8;
  ImuNoise noise;
  noise.gyro_bias_correlation_time = 300.0;
  const auto m12 = make_error_model(ErrorModelKind::k12, ins, imu, noise, frame);
  const auto m15 = make_error_model(ErrorModelKind::k15, ins, imu, noise, frame);
  const std::array<int, 12> map = {0, 1, 3, 4, 6, 7, 8, 9, 10, 12, 13, 14};
  for (int r = 0; r < 12; ++r) {
    for (int c = 0; c < 12; ++c) {
      EXPECT_EQ(m12.F(r, c), m15.F(map[static_cast<std::size_t>(r)], map[static_cast<std::size_t>(c)]))
          << r << "," << c;
    }
    for (int c = 0; c < noise::kSize; ++c) {
      EXPECT_EQ(m12.G(r, c), m15.G(map[static_cast<std::size_t>(r)], c)) << r << "," << c;
    }
  }
  EXPECT_EQ(m12.F.rows(), err12::kSize);
  EXPECT_EQ(error_state_size(ErrorModelKind::k12), 12);
  EXPECT_EQ(error_state_size(ErrorModelKind::k15), 15);
}

TEST(ErrorModel, DiscreteNoiseIsSymmetricPositiveSemidefinite) {
  const auto motion = test::smooth_motion();
  for (ErrorModelKind kind : {ErrorModelKind::k12, ErrorModelKind::k15}) {
    for (double t : {0.0, 3.3, 7.1}) {
      const auto m = make_error_model(kind, motion.state(t), motion.imu(t), ImuNoise{});
      for (double dt : {0.005, 0.1, 1.0}) {
        const auto d = discretize_van_loan(m, dt);
        EXPECT_EQ((d.Qd - d.Qd.transpose()).cwiseAbs().maxCoeff(), 0.0);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.Qd);
        EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
        EXPECT_GT(eig.eigenvalues().maxCoeff(), 0.0);
      }
    }
  }
}

TEST(ErrorModel, VanLoanMatchesFirstOrderForSmallDtAndTheAnalyticWhiteNoiseIntegral) {
  const auto motion = test::smooth_motion();
  const auto m = make_error_model(ErrorModelKind::k15, motion.state(1.0), motion.imu(1.0), ImuNoise{});
  double previous = 0.0;
  for (double dt : {1e-2, 1e-3, 1e-4}) {
    const auto vl = discretize_van_loan(m, dt);
    const auto fo = discretize_first_order(m, dt);
    const double rel = (vl.Qd - fo.Qd).norm() / fo.Qd.norm();
    EXPECT_LT(rel, 0.5 * dt * 1e3) << dt;  // shrinks in proportion to dt
    if (previous > 0.0) {
      EXPECT_LT(rel, 0.2 * previous);
    }
    previous = rel;
    EXPECT_LT((vl.Phi - fo.Phi).cwiseAbs().maxCoeff(), 100.0 * dt * dt);
  }
  // In free fall (f = 0) and without accelerometer bias noise the position/velocity block is
  // σ_a² [dt³/3, dt²/2; dt²/2, dt] exactly.
  ImuSample free_fall;
  ImuNoise noise;
  noise.accel_bias_random_walk = 0.0;
  const auto d = discretize_van_loan(make_error_model(ErrorModelKind::k15, InsState{}, free_fall, noise), 0.5);
  const double q = noise.accel_noise_density * noise.accel_noise_density;
  EXPECT_NEAR(d.Qd(0, 0), q * 0.125 / 3.0, 1e-12 * q);
  EXPECT_NEAR(d.Qd(0, 3), q * 0.125, 1e-12 * q);
  EXPECT_NEAR(d.Qd(3, 3), q * 0.5, 1e-12 * q);
  EXPECT_NEAR(d.Qd(err15::kGyroBias, err15::kGyroBias), noise.gyro_bias_random_walk * noise.gyro_bias_random_walk * 0.5,
              1e-15);
}

TEST(ErrorModel, SeriesEvaluationEqualsTheBlockExponential) {
  const auto motion = test::smooth_motion();
  NavFrameConfig frame;
  frame.earth_rotation = true;
  ImuNoise noise;
  noise.gyro_bias_correlation_time = 50.0;
  const auto m = make_error_model(ErrorModelKind::k15, motion.state(2.0), motion.imu(2.0), noise, frame);
  for (double dt : {0.005, 0.05}) {  // ‖FΔt‖₁ ≤ 1: the series path
    const Eigen::Index n = m.F.rows();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A.topLeftCorner(n, n) = -m.F * dt;
    A.topRightCorner(n, n) = m.G * m.Qc * m.G.transpose() * dt;
    A.bottomRightCorner(n, n) = m.F.transpose() * dt;
    const Eigen::MatrixXd B = A.exp();
    const Eigen::MatrixXd Phi = B.bottomRightCorner(n, n).transpose();
    const Eigen::MatrixXd Qd = Phi * B.topRightCorner(n, n);
    const auto d = discretize_van_loan(m, dt);
    EXPECT_LT((d.Phi - Phi).cwiseAbs().maxCoeff(), 1e-12) << dt;
    EXPECT_LT((d.Qd - 0.5 * (Qd + Qd.transpose())).cwiseAbs().maxCoeff(), 1e-10 * Qd.cwiseAbs().maxCoeff()) << dt;
  }
}

TEST(ErrorModel, GaussMarkovBiasDecays) {
  ImuNoise noise;
  noise.accel_bias_correlation_time = 100.0;
  const auto d = discretize_van_loan(make_error_model(ErrorModelKind::k15, InsState{}, ImuSample{}, noise), 10.0);
  EXPECT_NEAR(d.Phi(err15::kAccBias, err15::kAccBias), std::exp(-0.1), 1e-12);
  // Stationary variance σ² τ / 2 · (1 − e^{−2Δt/τ}).
  const double s2 = noise.accel_bias_random_walk * noise.accel_bias_random_walk;
  EXPECT_NEAR(d.Qd(err15::kAccBias, err15::kAccBias), s2 * 50.0 * (1.0 - std::exp(-0.2)), 1e-12 * s2);
  EXPECT_THROW((void)discretize_van_loan(make_error_model(ErrorModelKind::k15, InsState{}, ImuSample{}, noise), -1.0),
               Error);
}

TEST(ErrorModel, TwelveStateCorrectionRotatesNavBiasesIntoBodyAxes) {
  InsState ins;
  ins.R_nav_body = SO3::exp(Eigen::Vector3d(0.1, -0.2, 1.3));
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(12);
  dx(err12::kPosE) = 0.5;
  dx(err12::kVelN) = -0.1;
  dx(err12::kAccBiasE) = 0.02;
  dx(err12::kAccBiasN) = -0.01;
  dx(err12::kGyroBiasU) = 1e-3;
  const ErrorCorrection c = correction_from_error_state(ErrorModelKind::k12, dx, ins);
  EXPECT_EQ(c.delta_p_nav, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(c.delta_v_nav, Eigen::Vector3d(0, -0.1, 0));
  EXPECT_LT((ins.R_nav_body * c.accel_bias_body - Eigen::Vector3d(0.02, -0.01, 0)).norm(), 1e-15);
  EXPECT_LT((ins.R_nav_body * c.gyro_bias_body - Eigen::Vector3d(0, 0, 1e-3)).norm(), 1e-15);
  EXPECT_THROW((void)correction_from_error_state(ErrorModelKind::k15, dx, ins), Error);
}

}  // namespace
}  // namespace fednav::ins
