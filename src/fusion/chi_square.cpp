#include <fednav/fusion/chi_square.hpp>

#include <fednav/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace fednav::fusion {
namespace {

// Regularised lower incomplete gamma P(a, x) by its series  e^{-x} x^a / Γ(a+1) Σ x^n / ((a+1)…(a+n)).
double gamma_p_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Regularised upper incomplete gamma Q(a, x) by its continued fraction (modified Lentz).
double gamma_q_continued_fraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  if (x < a + 1.0) return gamma_p_series(a, x);
  return 1.0 - gamma_q_continued_fraction(a, x);
}

void check_dof(double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw Error("chi-square: degrees of freedom must be positive and finite, got " + std::to_string(dof));
  }
}

}  // namespace

double chi_square_cdf(double x, double dof) {
  check_dof(dof);
  if (std::isnan(x)) throw Error("chi-square: x is NaN");
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return gamma_p(0.5 * dof, 0.5 * x);
}

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw Error("normal quantile: p must be in (0, 1), got " + std::to_string(p));
  // Acklam's coefficients.
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
                          -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x = 0.0;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Φ(x) − p.
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double chi_square_quantile_wilson_hilferty(double p, double dof) {
  check_dof(dof);
  const double z = normal_quantile(p);
  const double h = 2.0 / (9.0 * dof);
  const double cube = 1.0 - h + z * std::sqrt(h);
  return dof * std::max(cube, 1e-3) * std::max(cube, 1e-3) * std::max(cube, 1e-3);
}

double chi_square_quantile(double p, double dof) {
  check_dof(dof);
  if (!(p > 0.0 && p < 1.0)) throw Error("chi-square quantile: p must be in (0, 1), got " + std::to_string(p));
  // Bracket the root, then Newton steps that fall back to bisection when they leave the bracket.
  double lo = 0.0;
  double hi = std::max(1.0, chi_square_quantile_wilson_hilferty(p, dof));
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  double x = std::clamp(chi_square_quantile_wilson_hilferty(p, dof), lo, hi);
  const double a = 0.5 * dof;
  for (int i = 0; i < 200; ++i) {
    const double f = chi_square_cdf(x, dof) - p;
    if (f < 0.0)
      lo = x;
    else
      hi = x;
    // density of χ²(dof) at x
    const double pdf =
        x > 0.0 ? std::exp((a - 1.0) * std::log(x) - 0.5 * x - a * std::numbers::ln2 - std::lgamma(a)) : 0.0;
    double next = pdf > 0.0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-12 * std::max(1.0, x)) return next;
    x = next;
  }
  return x;
}

}  // namespace fednav::fusion
