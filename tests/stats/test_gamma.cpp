#include "garrt/stats/gamma.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/gamma.hpp>
#include <vector>

#include "stat_test_util.hpp"
#include "stats/distribution_oracle.inc"

namespace {

using garrt::stats::Gamma;
using garrt::stats::InverseGamma;

TEST(Gamma, LogPdfMatchesScipy) {
  for (const auto& r : kGammaOracle) EXPECT_NEAR(Gamma(r[0], r[1]).log_pdf(r[2]), r[3], 1e-13 * (1 + std::fabs(r[3])));
  for (const auto& r : kInverseGammaOracle) {
    EXPECT_NEAR(InverseGamma(r[0], r[1]).log_pdf(r[2]), r[3], 1e-13 * (1 + std::fabs(r[3])));
  }
}

TEST(Gamma, SamplesMatchMomentsAndQuantiles) {
  std::uint64_t seed = 100;
  for (double shape : {0.3, 1.0, 2.5, 100.0}) {
    const Gamma dist(shape, 1.7);
    garrt::stats::Engine g(seed++);
    std::vector<double> xs(100000);
    for (double& x : xs) {
      x = dist.sample(g);
      ASSERT_GT(x, 0.0);
    }
    const double var = dist.variance();
    // Fourth central moment of Gamma(k, θ): 3k(k+2)θ⁴.
    const double mu4 = 3.0 * shape * (shape + 2.0) * std::pow(1.7, 4);
    EXPECT_TRUE(garrt::testing::mean_matches(xs, dist.mean(), std::sqrt(var))) << shape;
    EXPECT_TRUE(garrt::testing::variance_matches(xs, dist.mean(), var, mu4)) << shape;
    const boost::math::gamma_distribution<> ref(shape, 1.7);
    EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); })) << shape;
  }
}

TEST(Gamma, InverseGammaSamples) {
  const InverseGamma dist(4.0, 3.0);
  garrt::stats::Engine g(110);
  std::vector<double> xs(100000);
  for (double& x : xs) x = dist.sample(g);
  const double var = 9.0 / (9.0 * 2.0);  // b²/((a−1)²(a−2))
  EXPECT_TRUE(garrt::testing::mean_matches(xs, dist.mean(), std::sqrt(var)));
  const boost::math::gamma_distribution<> ref(4.0, 1.0 / 3.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return 1.0 / boost::math::quantile(ref, 1.0 - p); }));
}

TEST(Gamma, RejectsBadParameters) {
  EXPECT_THROW(Gamma(0.0, 1.0), garrt::InvalidArgument);
  EXPECT_THROW(Gamma(1.0, -1.0), garrt::InvalidArgument);
  EXPECT_THROW(InverseGamma(1.0, 0.0), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::chi_squared(-2.0), garrt::InvalidArgument);
  EXPECT_EQ(Gamma(2.0, 1.0).log_pdf(-1.0), -std::numeric_limits<double>::infinity());
}

}  // namespace
