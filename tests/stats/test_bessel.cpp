#include "garrt/stats/bessel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

struct OracleRow {
  int p;
  double kappa, log_i, log_c, a_p;
};

const std::vector<OracleRow>& oracle() {
  static const std::vector<OracleRow> rows = {
#include "stats/bessel_oracle.inc"
  };
  return rows;
}

double rel_err(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

constexpr double kTol = 1e-12;

TEST(Bessel, LogBesselIMatchesMpmath) {
  ASSERT_GE(oracle().size(), 30u);
  for (const auto& r : oracle()) {
    const double nu = 0.5 * r.p - 1.0;
    EXPECT_LE(rel_err(garrt::stats::log_bessel_i(nu, r.kappa), r.log_i), kTol) << "nu=" << nu << " x=" << r.kappa;
  }
}

TEST(Bessel, LogVmfNormalizerMatchesMpmath) {
  for (const auto& r : oracle()) {
    EXPECT_LE(rel_err(garrt::stats::log_vmf_normalizer(r.p, r.kappa), r.log_c), kTol) << "p=" << r.p << " k=" << r.kappa;
  }
}

TEST(Bessel, MeanResultantLengthMatchesMpmath) {
  for (const auto& r : oracle()) {
    EXPECT_LE(rel_err(garrt::stats::mean_resultant_length(r.p, r.kappa), r.a_p), kTol) << "p=" << r.p << " k=" << r.kappa;
  }
}

TEST(Bessel, ContinuousAcrossTheSeriesSwitch) {
  // The two series meet at x = max(30, nu^2): the value just below and above must agree.
  for (double nu : {0.0, 1.0, 4.0, 6.0, 10.0}) {
    const double x0 = std::max(30.0, nu * nu);
    const double lo = garrt::stats::log_bessel_i(nu, std::nextafter(x0, 0.0));
    const double hi = garrt::stats::log_bessel_i(nu, x0);
    EXPECT_NEAR(lo, hi, 1e-13 * std::fabs(hi)) << nu;
  }
}

TEST(Bessel, EdgeValues) {
  using garrt::stats::log_bessel_i;
  EXPECT_EQ(log_bessel_i(0.0, 0.0), 0.0);
  EXPECT_EQ(log_bessel_i(1.0, 0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(log_bessel_i(1.0, 1e300)));
  EXPECT_TRUE(std::isfinite(log_bessel_i(1.0, 1e-300)));
  // log C_p(0) = −log |S^{p−1}|: 2π for p = 2, 4π for p = 3, 2π² for p = 4.
  EXPECT_NEAR(garrt::stats::log_vmf_normalizer(2, 0.0), -std::log(2 * M_PI), 1e-15);
  EXPECT_NEAR(garrt::stats::log_vmf_normalizer(3, 0.0), -std::log(4 * M_PI), 1e-15);
  EXPECT_NEAR(garrt::stats::log_vmf_normalizer(4, 0.0), -std::log(2 * M_PI * M_PI), 1e-15);
  EXPECT_EQ(garrt::stats::mean_resultant_length(4, 0.0), 0.0);
  EXPECT_EQ(garrt::stats::mean_resultant_length(4, std::numeric_limits<double>::infinity()), 1.0);
}

TEST(Bessel, RejectsBadArguments) {
  EXPECT_THROW(garrt::stats::log_bessel_i(-1.0, 1.0), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::log_bessel_i(1.0, -1.0), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::log_bessel_i(1.0, std::nan("")), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::log_vmf_normalizer(1, 1.0), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::log_vmf_normalizer(4, -1.0), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::inverse_mean_resultant_length(4, 1.5), garrt::InvalidArgument);
}

TEST(Bessel, InverseMeanResultantLengthRoundTrips) {
  // κ = A_p⁻¹(r) is ill-conditioned as r → 1 (relative condition number ≈ 1/(1−r) · (1−r)/... ≈ κ·ε):
  // the tolerance is the round-off of r itself propagated through dκ/dr = 1/A_p'(κ).
  for (int p : {2, 3, 4, 5, 10}) {
    for (double kappa : {1e-6, 0.01, 0.3, 1.0, 5.0, 50.0, 200.0, 713.0, 1e4, 1e6}) {
      const double r = garrt::stats::mean_resultant_length(p, kappa);
      const double back = garrt::stats::inverse_mean_resultant_length(p, r);
      const double slope = std::max(1.0 - r * r - (p - 1.0) * r / kappa, 0.5 * (p - 1.0) / (kappa * kappa));
      const double tol = 1e-12 * kappa + 4.0 * std::numeric_limits<double>::epsilon() * r / slope;
      EXPECT_NEAR(back, kappa, tol) << "p=" << p << " kappa=" << kappa;
    }
  }
  EXPECT_EQ(garrt::stats::inverse_mean_resultant_length(4, 0.0), 0.0);
  EXPECT_TRUE(std::isinf(garrt::stats::inverse_mean_resultant_length(4, 1.0)));
}

}  // namespace
