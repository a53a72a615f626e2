#include "garrt/stats/slice.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/gamma.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "garrt/stats/gamma.hpp"
#include "stat_test_util.hpp"

namespace {

using garrt::stats::SliceOptions;

// Stationarity: start each of n independent chains from an exact draw of the target and take one
// slice update. If the kernel leaves the target invariant the results are an exact iid sample.
TEST(Slice, LeavesTheNormalInvariant) {
  auto log_f = [](double x) { return -0.5 * x * x; };
  garrt::stats::Engine g(1);
  std::vector<double> xs(100000);
  SliceOptions opt;
  opt.width = 0.5;  // small w: exercises stepping out
  for (double& x : xs) x = garrt::stats::slice_sample(log_f, garrt::stats::standard_normal(g), g, opt);
  const boost::math::normal_distribution<> ref(0.0, 1.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
}

TEST(Slice, LeavesABoundedGammaInvariantWithWideIntervals) {
  // Gamma(0.7, 1) on (0, ∞): unbounded density at 0, wide w: exercises clipping and shrinkage.
  auto log_f = [](double x) { return x > 0 ? -0.3 * std::log(x) - x : -std::numeric_limits<double>::infinity(); };
  const garrt::stats::Gamma target(0.7, 1.0);
  garrt::stats::Engine g(2);
  SliceOptions opt;
  opt.width = 10.0;
  opt.lower = 0.0;
  std::vector<double> xs(100000);
  for (double& x : xs) x = garrt::stats::slice_sample(log_f, target.sample(g), g, opt);
  const boost::math::gamma_distribution<> ref(0.7, 1.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }));
}

TEST(Slice, ConvergesFromAFarStart) {
  // 20,000 chains started at x = 30 on N(0, 1), 40 updates each.
  auto log_f = [](double x) { return -0.5 * x * x; };
  garrt::stats::Engine g(3);
  std::vector<double> xs(20000);
  for (double& x : xs) {
    double y = 30.0;
    for (int i = 0; i < 40; ++i) y = garrt::stats::slice_sample(log_f, y, g);
    x = y;
  }
  const boost::math::normal_distribution<> ref(0.0, 1.0);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [&](double p) { return boost::math::quantile(ref, p); }, 10));
}

TEST(Slice, RejectsAStartOutsideTheSupport) {
  auto log_f = [](double x) { return x > 0 ? -x : -std::numeric_limits<double>::infinity(); };
  garrt::stats::Engine g(4);
  EXPECT_THROW(garrt::stats::slice_sample(log_f, -1.0, g), garrt::NumericalError);
}

TEST(Slice, BadWidthIsInvalidArgument) {
  auto log_f = [](double x) { return -0.5 * x * x; };
  garrt::stats::Engine g(4);
  garrt::stats::SliceOptions o;
  o.width = 0.0;
  EXPECT_THROW(garrt::stats::slice_sample(log_f, 0.0, g, o), garrt::InvalidArgument);
}

TEST(Slice, ShrinkageThatDoesNotTerminateIsANumericalError) {
  // A log_f that is finite at the first call (x0) only, as a non-deterministic one can be: every
  // later point is rejected, even x0 itself once the interval has shrunk onto it.
  int calls = 0;
  auto vanishing = [&calls](double) { return calls++ == 0 ? 0.0 : -std::numeric_limits<double>::infinity(); };
  garrt::stats::Engine g(4);
  EXPECT_THROW(garrt::stats::slice_sample(vanishing, 0.25, g), garrt::NumericalError);
}

}  // namespace
