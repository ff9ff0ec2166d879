#pragma once
/// @file
/// The χ² distribution, for innovation gating and consistency bounds (no boost::math): the CDF is
/// the regularised lower incomplete gamma function P(k/2, x/2), evaluated by its power series below
/// x < a + 1 and by its continued fraction above; the quantile inverts the CDF by safeguarded
/// Newton steps from the Wilson–Hilferty approximation.

namespace fednav::fusion {

/// P(X ≤ x) for X ~ χ²(dof); dof > 0 (real), x ≥ 0. Throws fednav::Error on dof ≤ 0 or a NaN.
[[nodiscard]] double chi_square_cdf(double x, double dof);

/// The p-quantile of χ²(dof): x with chi_square_cdf(x, dof) = p, p in (0, 1), to ~1e-10 relative.
/// Throws fednav::Error on p outside (0, 1) or dof ≤ 0.
[[nodiscard]] double chi_square_quantile(double p, double dof);

/// The Wilson–Hilferty approximation of the quantile (the starting point of the exact one).
[[nodiscard]] double chi_square_quantile_wilson_hilferty(double p, double dof);

/// The p-quantile of the standard normal distribution (Acklam's rational approximation refined by
/// one Halley step, ~1e-15 relative).
[[nodiscard]] double normal_quantile(double p);

}  // namespace fednav::fusion
