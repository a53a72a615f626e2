#include "garrt/stats/random.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "stat_test_util.hpp"

namespace {

using garrt::stats::Engine;

TEST(Random, Uniform01IsInUnitIntervalAndUniform) {
  Engine g(1);
  std::vector<double> xs(200000);
  for (double& x : xs) {
    x = garrt::stats::uniform01(g);
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [](double p) { return p; }, 50));
  EXPECT_TRUE(garrt::testing::mean_matches(xs, 0.5, std::sqrt(1.0 / 12.0)));
}

TEST(Random, OpenUniformNeverZero) {
  Engine g(2);
  for (int i = 0; i < 100000; ++i) {
    const double u = garrt::stats::uniform_open01(g);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Random, Works32BitEngines) {
  std::mt19937 g(3);
  std::vector<double> xs(100000);
  for (double& x : xs) x = garrt::stats::uniform01(g);
  EXPECT_TRUE(garrt::testing::mean_matches(xs, 0.5, std::sqrt(1.0 / 12.0)));
}

TEST(Random, UniformIndexIsUnbiased) {
  Engine g(4);
  std::vector<double> counts(7, 0.0);
  for (int i = 0; i < 100000; ++i) {
    const auto k = garrt::stats::uniform_index(g, 7);
    ASSERT_LT(k, 7u);
    counts[k] += 1.0;
  }
  EXPECT_TRUE(garrt::testing::matches_probabilities(counts, std::vector<double>(7, 1.0 / 7.0)));
}

TEST(Random, StandardNormalMoments) {
  Engine g(5);
  std::vector<double> xs(200000);
  for (double& x : xs) x = garrt::stats::standard_normal(g);
  EXPECT_TRUE(garrt::testing::mean_matches(xs, 0.0, 1.0));
  EXPECT_TRUE(garrt::testing::variance_matches(xs, 0.0, 1.0, 3.0));
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [](double p) {
    return boost::math::quantile(boost::math::normal_distribution<>(0.0, 1.0), p);
  }));
}

TEST(Random, StreamsAreDistinctAndRepeatable) {
  Engine a = garrt::stats::make_engine(42, 0), b = garrt::stats::make_engine(42, 1), c = garrt::stats::make_engine(42, 0);
  Engine d = garrt::stats::make_engine(43, 0);
  const auto x = a(), y = b(), z = c(), w = d();
  EXPECT_EQ(x, z);
  EXPECT_NE(x, y);
  EXPECT_NE(x, w);
}

TEST(Random, ExponentialMean) {
  Engine g(6);
  std::vector<double> xs(100000);
  for (double& x : xs) x = garrt::stats::standard_exponential(g);
  EXPECT_TRUE(garrt::testing::mean_matches(xs, 1.0, 1.0));
}

}  // namespace
