#include <fednav/core/error.hpp>
#include <fednav/fusion/chi_square.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fednav::fusion {
namespace {

TEST(ChiSquare, QuantileMatchesClosedFormsForOneAndTwoDof) {
  for (double p : {0.01, 0.05, 0.5, 0.9, 0.95, 0.99, 0.999, 0.9999}) {
    // dof 2: exponential with mean 2, x = −2 ln(1 − p)
    EXPECT_NEAR(chi_square_quantile(p, 2), -2.0 * std::log(1.0 - p), 1e-9 * (1.0 - 2.0 * std::log(1.0 - p)));
    // dof 1: the square of a normal quantile, x = Φ⁻¹((1 + p)/2)²
    const double z = normal_quantile(0.5 * (1.0 + p));
    EXPECT_NEAR(chi_square_quantile(p, 1), z * z, 1e-8 * (1.0 + z * z)) << p;
  }
}

TEST(ChiSquare, QuantileMatchesTableValues) {
  // Standard statistical tables (e.g. NIST/SEMATECH e-Handbook, Table 1.3.6.7.4).
  EXPECT_NEAR(chi_square_quantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.95, 7), 14.067, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.99, 7), 18.475, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.05, 10), 3.940, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.999, 20), 45.315, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.975, 100), 129.561, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.025, 100), 74.222, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.95, 9), 16.919, 1e-3);
}

TEST(ChiSquare, CdfInvertsQuantileForManyDof) {
  for (int dof = 1; dof <= 200; dof += (dof < 20 ? 1 : 17)) {
    for (double p : {1e-4, 0.025, 0.5, 0.975, 0.9999}) {
      EXPECT_NEAR(chi_square_cdf(chi_square_quantile(p, dof), dof), p, 1e-10) << dof << " " << p;
    }
  }
}

TEST(ChiSquare, WilsonHilfertyIsCloseForLargeDof) {
  EXPECT_NEAR(chi_square_quantile_wilson_hilferty(0.95, 50) / chi_square_quantile(0.95, 50), 1.0, 1e-3);
}

TEST(ChiSquare, RejectsInvalidArguments) {
  EXPECT_THROW((void)chi_square_quantile(1.0, 3), Error);
  EXPECT_THROW((void)chi_square_quantile(0.5, 0), Error);
  EXPECT_THROW((void)chi_square_cdf(std::nan(""), 3), Error);
  EXPECT_EQ(chi_square_cdf(-1.0, 3), 0.0);
}

}  // namespace
}  // namespace fednav::fusion
