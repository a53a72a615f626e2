#include "garrt/stats/adaptive_rejection.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "stat_test_util.hpp"

namespace {

using garrt::stats::AdaptiveRejectionOptions;
using garrt::stats::AdaptiveRejectionSampler;
using garrt::stats::LogDensityPoint;

template <class S>
std::vector<double> draw(S& s, int n, std::uint64_t seed) {
  garrt::stats::Engine g(seed);
  std::vector<double> xs(n);
  for (double& x : xs) x = s.sample(g);
  return xs;
}

TEST(AdaptiveRejection, NormalOnTheLine) {
  auto h = [](double x) { return LogDensityPoint{-0.5 * (x - 3.0) * (x - 3.0) / 4.0, -(x - 3.0) / 4.0}; };
  // Both starting points on the same side of the mode: the sampler must step out by itself.
  AdaptiveRejectionSampler s(h, {10.0, 11.0});
  const auto xs = draw(s, 100000, 1);
  const boost::math::normal_distribution<> ref(3.0, 2.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
  EXPECT_LE(s.evaluations(), 1000);  // the hull adapts: 99 % of draws are accepted by the squeeze alone
}

TEST(AdaptiveRejection, GammaOnTheHalfLine) {
  // Gamma(3, 1): h = 2 log x − x on (0, ∞).
  auto h = [](double x) { return LogDensityPoint{2.0 * std::log(x) - x, 2.0 / x - 1.0}; };
  AdaptiveRejectionOptions opt;
  opt.lower = 0.0;
  AdaptiveRejectionSampler s(h, {1.0, 4.0}, opt);
  const auto xs = draw(s, 100000, 2);
  const boost::math::gamma_distribution<> ref(3.0, 1.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
}

TEST(AdaptiveRejection, BetaOnTheUnitInterval) {
  auto h = [](double x) { return LogDensityPoint{std::log(x) + 4.0 * std::log1p(-x), 1.0 / x - 4.0 / (1.0 - x)}; };
  AdaptiveRejectionOptions opt;
  opt.lower = 0.0;
  opt.upper = 1.0;
  AdaptiveRejectionSampler s(h, {0.1, 0.5}, opt);
  const auto xs = draw(s, 100000, 3);
  const boost::math::beta_distribution<> ref(2.0, 5.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
}

TEST(AdaptiveRejection, ExtremeScaleOfLogDensity) {
  // A narrow normal far from zero with a huge offset: h = 1e5 − (x − 1e4)²/(2·1e-6).
  auto h = [](double x) {
    const double d = x - 1e4;
    return LogDensityPoint{1e5 - 0.5 * d * d / 1e-6, -d / 1e-6};
  };
  AdaptiveRejectionSampler s(h, {1e4 - 1e-3, 1e4 + 1e-3});
  const auto xs = draw(s, 50000, 4);
  const boost::math::normal_distribution<> ref(1e4, 1e-3);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
}

TEST(AdaptiveRejection, DetectsNonConcavity) {
  // The Cauchy density is not log-concave (h = −log(1 + x²) is convex for |x| > 1) and its tails
  // are heavier than any exponential hull: the sampler must say so rather than return garbage.
  auto h = [](double x) { return LogDensityPoint{-std::log1p(x * x), -2.0 * x / (1.0 + x * x)}; };
  AdaptiveRejectionSampler s(h, {-1.0, 1.0});
  garrt::stats::Engine g(5);
  EXPECT_THROW(
      {
        for (int i = 0; i < 10000; ++i) s.sample(g);
      },
      garrt::NumericalError);
}

TEST(AdaptiveRejection, RejectsBadSetup) {
  auto h = [](double x) { return LogDensityPoint{-x * x, -2 * x}; };
  EXPECT_THROW(AdaptiveRejectionSampler(h, {}), garrt::InvalidArgument);
  AdaptiveRejectionOptions opt;
  opt.lower = 0.0;
  EXPECT_THROW(AdaptiveRejectionSampler(h, {-1.0}, opt), garrt::InvalidArgument);
  // An improper density (h increasing forever) has no right-hand tangent with h' < 0: found
  // numerically, so a NumericalError, not a bad parameter.
  auto up = [](double x) { return LogDensityPoint{x, 1.0}; };
  EXPECT_THROW(AdaptiveRejectionSampler(up, {0.0}), garrt::NumericalError);
}

TEST(AdaptiveRejection, NonFiniteLogDensityIsANumericalError) {
  auto nan_slope = [](double x) { return LogDensityPoint{-0.5 * x * x, std::nan("")}; };
  EXPECT_THROW(AdaptiveRejectionSampler(nan_slope, {-1.0, 1.0}), garrt::NumericalError);
  // ... and a numerical failure is never reported as misuse.
  try {
    AdaptiveRejectionSampler s(nan_slope, {-1.0, 1.0});
    FAIL() << "no exception";
  } catch (const garrt::InvalidArgument&) {
    FAIL() << "InvalidArgument for a numerical failure";
  } catch (const garrt::NumericalError&) {
  }
}

}  // namespace
