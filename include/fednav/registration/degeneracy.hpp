#pragma once
/// @file
/// The degeneracy measure of a registration (Zhang, Kaess, Singh 2016, "On degeneracy of
/// optimization-based state estimation"): the eigen-decomposition of the normal-equation matrix,
/// and of its translation and rotation blocks apart, since they have different units.

#include <fednav/registration/registration_result.hpp>

#include <cstddef>
#include <string>

namespace fednav::registration {

/// Eigenvalues, condition numbers and weakest directions of H / count. count = 0 → all zero.
[[nodiscard]] Degeneracy analyse_degeneracy(const Matrix6d& H, std::size_t count);

/// Thresholds for calling a registration degenerate.
struct DegeneracyThresholds {
  /// Point-to-plane: the smallest eigenvalue of the normalised translation block is the mean of
  /// (n·v)² over correspondences along the weakest direction v, in [0, 1/3]. Below this → the
  /// motion along v is not observed (a corridor's axis, a plane's in-plane directions). Higher →
  /// stricter.
  double min_translation_eigenvalue = 2e-3;
  /// The rotation block is degenerate when λmin / λmax is below this (a rotation about a plane's
  /// normal or a cylinder's axis). Higher → stricter.
  double min_rotation_ratio = 1e-3;
};

/// The reason why `d` is degenerate under `thresholds`, or an empty string.
[[nodiscard]] std::string degeneracy_reason(const Degeneracy& d, const DegeneracyThresholds& thresholds);

}  // namespace fednav::registration
