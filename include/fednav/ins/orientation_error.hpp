#pragma once
/// @file
/// Orientation error split into heading and inclination, as the BROAD benchmark scores it (Laidig
/// et al., Data 2021, and dlaidig/broad `broad_utils.py`): the error rotation in the navigation frame
/// q_e = q_est · q_true⁻¹ is decomposed as a rotation about nav z (heading) and a rotation about a
/// horizontal axis (inclination). Angles in rad.

#include <fednav/core/so3.hpp>

#include <vector>

namespace fednav::ins {

/// The three angles of one error rotation (rad).
struct OrientationError {
  double total = 0.0;        ///< angle of q_e
  double heading = 0.0;      ///< 2 atan(|q_e.z / q_e.w|)
  double inclination = 0.0;  ///< 2 acos(√(q_e.w² + q_e.z²))
};

/// The error of `estimate` (R_nav_body) against `truth`.
[[nodiscard]] OrientationError orientation_error(const SO3& estimate, const SO3& truth);

/// Root mean square of each angle over a set of errors (zero for an empty set), rad.
[[nodiscard]] OrientationError rms(const std::vector<OrientationError>& errors);

}  // namespace fednav::ins
