#pragma once
/// @file
/// INS error-state models (docs/paper.md §5, the paper's eq. 8): continuous-time
///     δẋ = F δx + G w,   E[w(t) w(s)ᵀ] = Q_c δ(t − s),
/// linearised about the INS solution, and their discretisation Φ = exp(F Δt) with Q_d by Van Loan.
///
/// Conventions (written once here; fusion relies on them):
/// - every error is INS minus truth: δp = p_ins − p_true, δv = v_ins − v_true;
/// - misalignment φ (nav axes): R_ins = (I − [φ×]) R_true, i.e. R_true ≈ exp(φ) R_ins
///   (the phi-angle model; a positive φ_U means the INS heading lags the true heading);
/// - ∇ = f_ins − f_true and ε = ω_ins − ω_true: the residual accelerometer and gyro errors left
///   after the INS has compensated its bias estimates.
///
/// Dynamics in the flat ENU frame (nav_frame.hpp), f^n = R_ins f_ins, ω_ie the Earth rate (or 0):
///     δṗ = δv
///     δv̇ = f^n × φ − 2 ω_ie × δv + (accel error in nav) + C w_a
///     φ̇  = −ω_ie × φ − (gyro error in nav) − C w_g
///     ∇̇  = −∇/τ_a + w_ba,   ε̇ = −ε/τ_g + w_bg        (random walk when τ = 0)
///
/// Two kinds:
/// - k15: [δp(3), δv(3), φ(3), ∇(3), ε(3)], ∇ and ε in body axes, so (accel error in nav) = C ∇ and
///   (gyro error in nav) = C ε with C = R_ins.
/// - k12, the paper's eq. 8: [δp_E, δp_N, δv_E, δv_N, φ_E, φ_N, φ_U, ∇_E, ∇_N, ε_E, ε_N, ε_U]:
///   the horizontal channel only (vertical velocity error taken as zero: a ground robot, see
///   StrapdownConfig::hold_vertical), with ∇ and ε expressed in nav axes as in the paper (the
///   accelerometer's vertical error is not a state). The rows are the 15-state rows for those
///   states with the nav-frame bias blocks equal to I (δv) and −I (φ).
/// Noise w = [w_a(3), w_g(3), w_ba(3), w_bg(3)] in body axes, Q_c = diag(σ_a², σ_g², σ_ba², σ_bg²)
/// from ImuNoise (for k12 the bias noise is applied in nav axes, ε and ∇_EN components).

#include <fednav/core/sensor_data.hpp>
#include <fednav/ins/imu_noise.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/ins/nav_frame.hpp>
#include <fednav/ins/strapdown.hpp>

#include <Eigen/Core>

namespace fednav::ins {

/// Which error-state model.
enum class ErrorModelKind {
  k12,  ///< the paper's eq. 8, horizontal, nav-frame biases
  k15,  ///< full 3D, body-frame biases
};

/// State indices of the 15-state model.
namespace err15 {
inline constexpr int kPos = 0;        ///< δp_E, δp_N, δp_U
inline constexpr int kVel = 3;        ///< δv_E, δv_N, δv_U
inline constexpr int kAtt = 6;        ///< φ_E, φ_N, φ_U
inline constexpr int kAccBias = 9;    ///< ∇_x, ∇_y, ∇_z (body)
inline constexpr int kGyroBias = 12;  ///< ε_x, ε_y, ε_z (body)
inline constexpr int kSize = 15;
}  // namespace err15

/// State indices of the 12-state model (eq. 8).
namespace err12 {
inline constexpr int kPosE = 0;
inline constexpr int kPosN = 1;
inline constexpr int kVelE = 2;
inline constexpr int kVelN = 3;
inline constexpr int kPhiE = 4;
inline constexpr int kPhiN = 5;
inline constexpr int kPhiU = 6;
inline constexpr int kAccBiasE = 7;
inline constexpr int kAccBiasN = 8;
inline constexpr int kGyroBiasE = 9;
inline constexpr int kGyroBiasN = 10;
inline constexpr int kGyroBiasU = 11;
inline constexpr int kSize = 12;
}  // namespace err12

/// Noise indices (columns of G, rows/columns of Q_c), both kinds.
namespace noise {
inline constexpr int kAccel = 0;
inline constexpr int kGyro = 3;
inline constexpr int kAccBias = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kSize = 12;
}  // namespace noise

/// Number of states of a kind (12 or 15).
[[nodiscard]] int error_state_size(ErrorModelKind kind);

/// Continuous-time model at one instant.
struct ErrorStateModel {
  ErrorModelKind kind = ErrorModelKind::k15;
  Eigen::MatrixXd F;   ///< n × n
  Eigen::MatrixXd G;   ///< n × 12, noise input
  Eigen::MatrixXd Qc;  ///< 12 × 12, noise spectral density
};

/// Discrete-time model over one interval.
struct DiscreteErrorModel {
  Eigen::MatrixXd Phi;  ///< n × n, exp(F Δt)
  Eigen::MatrixXd Qd;   ///< n × n, ∫₀^Δt exp(Fs) G Q_c Gᵀ exp(Fᵀs) ds (symmetrised)
};

/// The model linearised about the INS solution `ins` with the raw IMU sample `imu` (compensated
/// here with the state's bias estimates).
[[nodiscard]] ErrorStateModel make_error_model(ErrorModelKind kind, const InsState& ins, const ImuSample& imu,
                                               const ImuNoise& noise, const NavFrameConfig& frame = {});

/// Φ and Q_d by Van Loan's method: the matrix exponential of [[−F, G Q_c Gᵀ], [0, Fᵀ]] Δt, evaluated
/// by its Taylor series term by term when ‖FΔt‖₁ ≤ 1 (to 1e-17 relative; the IMU-rate case) and by
/// Padé scaling and squaring of the 2n × 2n block otherwise. Throws fednav::Error on a negative or
/// non-finite Δt.
[[nodiscard]] DiscreteErrorModel discretize_van_loan(const ErrorStateModel& model, double dt);
/// The first-order approximation Φ ≈ I + FΔt, Q_d ≈ G Q_c Gᵀ Δt (cheaper, for small Δt).
[[nodiscard]] DiscreteErrorModel discretize_first_order(const ErrorStateModel& model, double dt);

/// Maps an estimated error-state vector of either kind to the correction the INS applies. For k12
/// the nav-frame biases are rotated into body axes with R_ins (the vertical accelerometer error
/// and the vertical δp, δv are zero).
[[nodiscard]] ErrorCorrection correction_from_error_state(ErrorModelKind kind, const Eigen::VectorXd& dx,
                                                          const InsState& ins);

/// The error state of `ins` relative to `truth` in the 15-state convention: δp, δv, the
/// misalignment φ = log(R_true R_insᵀ), and the residual sensor errors ∇ = truth.accel_bias −
/// ins.accel_bias, ε = truth.gyro_bias − ins.gyro_bias (the truth's biases are the sensor's real
/// ones). For tests and evaluation.
[[nodiscard]] Eigen::Matrix<double, 15, 1> error_state_between(const InsState& ins, const InsState& truth);
/// The same in the layout of `kind`: for k12 the horizontal components of δp and δv, and the bias
/// errors rotated into navigation axes with R_ins (the vertical accelerometer error dropped), the
/// inverse of correction_from_error_state: applying correction_from_error_state(kind, dx, ins) to
/// `ins` gives `truth` (its vertical channel aside for k12).
[[nodiscard]] Eigen::VectorXd error_state_between(ErrorModelKind kind, const InsState& ins, const InsState& truth);

}  // namespace fednav::ins
