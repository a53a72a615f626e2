#include "garrt/stats/special.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

TEST(Special, LogCoshIsExactAndNeverOverflows) {
  for (double x : {0.0, 1e-10, 0.5, -3.0, 20.0, 700.0}) EXPECT_NEAR(garrt::stats::log_cosh(x), std::log(std::cosh(x)), 1e-14 * (1 + std::fabs(x)));
  EXPECT_DOUBLE_EQ(garrt::stats::log_cosh(1e6), 1e6 - std::log(2.0));
  EXPECT_DOUBLE_EQ(garrt::stats::log_cosh(-1e6), 1e6 - std::log(2.0));
  EXPECT_EQ(garrt::stats::log_cosh(1e-200), 0.0);
}

TEST(Special, LogSumExp) {
  const std::vector<double> v = {1000.0, 1000.0, -std::numeric_limits<double>::infinity()};
  EXPECT_DOUBLE_EQ(garrt::stats::log_sum_exp(v.begin(), v.end()), 1000.0 + std::log(2.0));
  EXPECT_DOUBLE_EQ(garrt::stats::log_add_exp(-1000.0, -1000.0), -1000.0 + std::log(2.0));
  const std::vector<double> empty;
  EXPECT_EQ(garrt::stats::log_sum_exp(empty.begin(), empty.end()), -std::numeric_limits<double>::infinity());
}

TEST(Special, LogGammaAndLogistic) {
  EXPECT_NEAR(garrt::stats::log_gamma(0.5), 0.5 * std::log(M_PI), 1e-15);
  EXPECT_NEAR(garrt::stats::log_gamma(101.0), 363.73937555556349014, 1e-12);  // log(100!)
  EXPECT_DOUBLE_EQ(garrt::stats::logistic(0.0), 0.5);
  EXPECT_NEAR(garrt::stats::logistic(-30.0), std::exp(-30.0) / (1.0 + std::exp(-30.0)), 1e-28);
  EXPECT_EQ(garrt::stats::logistic(800.0), 1.0);
}

}  // namespace
