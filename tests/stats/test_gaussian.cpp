#include "garrt/stats/gaussian.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <vector>

#include "stat_test_util.hpp"
#include "stats/distribution_oracle.inc"

namespace garrt::stats {
template class MultivariateNormal<3>;
template class MultivariateNormal<7>;
}  // namespace garrt::stats

namespace {

using Normal3 = garrt::stats::MultivariateNormal<3>;

Eigen::Matrix3d oracle_cov() {
  Eigen::Matrix3d c;
  c << 2.0, 0.3, -0.4, 0.3, 1.0, 0.2, -0.4, 0.2, 0.5;
  return c;
}

TEST(MultivariateNormal, LogPdfMatchesScipy) {
  const Normal3 n(Eigen::Vector3d(1.0, -2.0, 0.5), oracle_cov());
  for (const auto& row : kGaussianOracle) {
    EXPECT_NEAR(n.log_pdf(Eigen::Vector3d(row[0], row[1], row[2])), row[3], 1e-13 * std::fabs(row[3]));
  }
  Eigen::Matrix3d ns;
  ns << 1.0, 0.999999, 0.0, 0.999999, 1.0, 0.0, 0.0, 0.0, 1e-6;
  const Normal3 near(Eigen::Vector3d::Zero(), ns);
  for (const auto& row : kGaussianNearSingularOracle) {
    EXPECT_NEAR(near.log_pdf(Eigen::Vector3d(row[0], row[1], row[2])), row[3], 1e-9 * std::fabs(row[3]));
  }
}

TEST(MultivariateNormal, FromPrecisionIsTheSameDistribution) {
  const Normal3 a(Eigen::Vector3d(1, 2, 3), oracle_cov());
  const Normal3 b = Normal3::from_precision(Eigen::Vector3d(1, 2, 3), oracle_cov().inverse());
  const Eigen::Vector3d x(0.3, 2.5, 2.0);
  EXPECT_NEAR(a.log_pdf(x), b.log_pdf(x), 1e-13);
}

TEST(MultivariateNormal, SampleMomentsMatch) {
  const Eigen::Vector3d mu(1.0, -2.0, 0.5);
  const Eigen::Matrix3d cov = oracle_cov();
  const Normal3 n(mu, cov);
  garrt::stats::Engine g(7);
  const int count = 200000;
  std::vector<Eigen::Vector3d> xs(count);
  for (auto& x : xs) x = n.sample(g);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> c(count);
    for (int k = 0; k < count; ++k) c[k] = xs[k][i];
    EXPECT_TRUE(garrt::testing::mean_matches(c, mu[i], std::sqrt(cov(i, i)))) << i;
    for (int j = 0; j <= i; ++j) {
      // (x_i − μ_i)(x_j − μ_j) has mean Σ_ij and variance Σ_ii Σ_jj + Σ_ij².
      std::vector<double> prod(count);
      for (int k = 0; k < count; ++k) prod[k] = (xs[k][i] - mu[i]) * (xs[k][j] - mu[j]);
      EXPECT_TRUE(garrt::testing::mean_matches(prod, cov(i, j), std::sqrt(cov(i, i) * cov(j, j) + cov(i, j) * cov(i, j))))
          << i << "," << j;
    }
  }
  // The squared Mahalanobis distance is χ²(3).
  std::vector<double> d2(count);
  for (int k = 0; k < count; ++k) d2[k] = n.mahalanobis_squared(xs[k]);
  EXPECT_TRUE(garrt::testing::matches_quantiles(d2, [](double p) {
    return boost::math::quantile(boost::math::chi_squared(3), p);
  }));
}

TEST(MultivariateNormal, RejectsBadCovariances) {
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.5;
  EXPECT_THROW(Normal3(Eigen::Vector3d::Zero(), asym), garrt::InvalidArgument);
  Eigen::Matrix3d indefinite = Eigen::Matrix3d::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(Normal3(Eigen::Vector3d::Zero(), indefinite), garrt::InvalidArgument);
  EXPECT_THROW(Normal3(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()), garrt::InvalidArgument);
  EXPECT_THROW(Normal3(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Matrix3d::Identity()), garrt::InvalidArgument);
}

}  // namespace
