#pragma once
/// @file
/// Euler-angle errors from a misalignment (the attitude rows of eq. 13, derived for fednav's
/// conventions). Euler angles are intrinsic Z-Y-X (yaw ψ, pitch θ, roll γ; core/euler.hpp); the
/// INS misalignment φ (nav axes) satisfies R_ins = (I − [φ×]) R_true (ins/error_model.hpp).
///
/// For a rotation R = Rz(ψ) Ry(θ) Rx(γ) perturbed on the left, R' = exp([ε×]) R, the angular
/// displacement is ε = e_z δψ + Rz(ψ) e_y δθ + Rz(ψ) Ry(θ) e_x δγ; inverting that 3x3 map gives
///     δψ = ε_z + tanθ (cosψ ε_E + sinψ ε_N)
///     δθ = −sinψ ε_E + cosψ ε_N
///     δγ = (cosψ ε_E + sinψ ε_N) / cosθ
/// and with the DCM elements C_ij = R(i, j) (cosθ cosψ = C11, cosθ sinψ = C21, sinθ = −C31):
///     δψ = −C31 (C11 ε_E + C21 ε_N) / (C11² + C21²) + ε_U
///     δθ = (−C21 ε_E + C11 ε_N) / √(C11² + C21²)
///     δγ = (C11 ε_E + C21 ε_N) / (C11² + C21²)
/// The paper's eq. 13 has this structure with the second column (its body y axis points forward)
/// and its heading sign. The INS has ε = −φ, so Euler(R_ins) − Euler(R_true) ≈ −J φ.

#include <fednav/core/so3.hpp>

#include <Eigen/Core>

namespace fednav::fusion {

/// (yaw, pitch, roll) of R as a vector, rad.
[[nodiscard]] Eigen::Vector3d euler_zyx_vector(const SO3& R);

/// J = ∂(yaw, pitch, roll)/∂ε for R' = exp(ε) R (left, nav-frame perturbation). Singular at
/// pitch = ±90°: cosθ is clamped to 1e-6 there.
[[nodiscard]] Eigen::Matrix3d J_euler_wrt_left_rotation(const SO3& R);

/// The attitude rows of eq. 13: ∂(Euler(R_ins) − Euler(R_true))/∂φ = −J(R_ins).
[[nodiscard]] Eigen::Matrix3d J_euler_error_wrt_misalignment(const SO3& R_nav_body);

}  // namespace fednav::fusion
