#pragma once
/// @file
/// Where the INS error states sit in a filter's state vector, for either error model of
/// ins/error_model.hpp: the INS block comes first (columns 0..n_ins−1, the "common states" the
/// main filter fuses), the filter's own states follow.

#include <fednav/ins/error_model.hpp>

#include <vector>

namespace fednav::fusion {

/// Indices of the INS error states that the measurements touch.
struct InsLayout {
  ins::ErrorModelKind kind = ins::ErrorModelKind::k15;
  int size = 15;              ///< number of INS error states (12 or 15)
  std::vector<int> position;  ///< δp indices: E, N (k12) or E, N, U (k15)
  std::vector<int> velocity;  ///< δv indices, as position
  int attitude = 6;           ///< index of φ_E (φ_N, φ_U follow)
  /// Number of navigation axes measured: 2 (k12, horizontal) or 3 (k15).
  [[nodiscard]] int axes() const { return static_cast<int>(position.size()); }
};

/// The layout of a kind of error model.
[[nodiscard]] InsLayout make_ins_layout(ins::ErrorModelKind kind);

}  // namespace fednav::fusion
