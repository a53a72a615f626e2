#include "garrt/dpmm/diagnostics.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "garrt/stats/random.hpp"

namespace {

std::vector<std::vector<double>> ar1(int chains, int n, double rho, double shift_last, std::uint64_t seed) {
  garrt::stats::Engine g(seed);
  std::vector<std::vector<double>> out(chains);
  for (int c = 0; c < chains; ++c) {
    double x = garrt::stats::standard_normal(g);
    for (int t = 0; t < n; ++t) {
      x = rho * x + std::sqrt(1 - rho * rho) * garrt::stats::standard_normal(g);
      out[c].push_back(x + (c == chains - 1 ? shift_last : 0.0));
    }
  }
  return out;
}

TEST(Diagnostics, RhatIsOneForMixedChainsAndLargeForStuckOnes) {
  EXPECT_LT(garrt::dpmm::split_rhat(ar1(4, 4000, 0.5, 0.0, 1)), 1.01);
  EXPECT_GT(garrt::dpmm::split_rhat(ar1(4, 4000, 0.5, 2.0, 2)), 1.1);
  // A trend within each chain is caught by the split.
  auto trend = ar1(4, 2000, 0.0, 0.0, 3);
  for (auto& c : trend)
    for (std::size_t t = 0; t < c.size(); ++t) c[t] += 3.0 * t / c.size();
  EXPECT_GT(garrt::dpmm::split_rhat(trend), 1.1);
  // A difference in scale only is caught by the folded version.
  auto scale = ar1(4, 4000, 0.0, 0.0, 4);
  for (double& v : scale[3]) v *= 3.0;
  EXPECT_GT(garrt::dpmm::split_rhat(scale), 1.05);
}

TEST(Diagnostics, ConstantAndDiscreteQuantities) {
  const std::vector<std::vector<double>> k3(4, std::vector<double>(100, 3.0));
  EXPECT_EQ(garrt::dpmm::split_rhat(k3), 1.0);
  EXPECT_EQ(garrt::dpmm::bulk_ess(k3), 400.0);
  auto stuck = k3;
  for (double& v : stuck[0]) v = 2.0;
  EXPECT_GT(garrt::dpmm::split_rhat(stuck), 1.5);
  // Each chain constant, not all at one value: the chains disagree outright (it was 7e14, from a
  // within-chain variance left at 1e-33 by rounding).
  EXPECT_EQ(garrt::dpmm::split_rhat(stuck), std::numeric_limits<double>::infinity());
  auto tenth = std::vector<std::vector<double>>(3, std::vector<double>(101, 0.1));
  for (double& v : tenth[2]) v = 0.3;
  EXPECT_EQ(garrt::dpmm::split_rhat(tenth), std::numeric_limits<double>::infinity());
  EXPECT_THROW(garrt::dpmm::split_rhat({{1.0, 2.0}}), garrt::InvalidArgument);
}

TEST(Diagnostics, EssOfAnAr1ProcessMatchesTheory) {
  // ESS of AR(1) = N (1 − ρ)/(1 + ρ); Geyer's estimator is within ~10 % at this length.
  for (double rho : {0.0, 0.5, 0.9}) {
    const double want = 4 * 20000 * (1 - rho) / (1 + rho);
    EXPECT_NEAR(garrt::dpmm::bulk_ess(ar1(4, 20000, rho, 0.0, 7)), want, 0.12 * want) << rho;
  }
}

}  // namespace
