#include "garrt/density/gaussian_mixture_em.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"
#include "stat_test_util.hpp"

namespace {

#include "gmm_oracle.inc"

using garrt::density::GaussianMixtureFit;
using garrt::density::GmmEmOptions;

Eigen::MatrixXd matrix(const std::vector<double>& values, int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) m(i, j) = values[static_cast<std::size_t>(i * cols + j)];
  }
  return m;
}

Eigen::MatrixXd six_d() { return matrix(gmm_oracle::kSixD, gmm_oracle::kSixDRows, gmm_oracle::kSixDCols); }
Eigen::MatrixXd two_d() { return matrix(gmm_oracle::kTwoD, gmm_oracle::kTwoDRows, gmm_oracle::kTwoDCols); }

GmmEmOptions tight() {
  GmmEmOptions o;
  o.tolerance = 1e-11;
  o.max_iterations = 20000;
  o.restarts = 10;
  o.max_components = 5;
  return o;
}

TEST(GaussianMixtureEm, MatchesSklearnOnSeparatedSixDimensionalData) {
  const Eigen::MatrixXd x = six_d();
  const double n = static_cast<double>(x.rows());
  for (int k = 1; k <= 3; ++k) {
    const GaussianMixtureFit fit = garrt::density::fit_gmm_em(x, k, tight());
    EXPECT_TRUE(fit.converged) << "K = " << k;
    EXPECT_NEAR(fit.log_likelihood / n, gmm_oracle::kSixDLogLikelihood[k - 1] / n, 1e-7) << "K = " << k;
    EXPECT_NEAR(fit.bic, gmm_oracle::kSixDBic[k - 1], 1e-3) << "K = " << k;
  }
  // Above the true K the likelihood has many local maxima (which initialisations find them is a
  // lottery): with as many initialisations as sklearn had, ours is not worse than its best by
  // more than 0.02 nats per point (seen: K = 4 better by 0.0003, K = 5 worse by 0.013).
  GmmEmOptions o = tight();
  o.restarts = 20;
  for (int k = 4; k <= 5; ++k) {
    const GaussianMixtureFit fit = garrt::density::fit_gmm_em(x, k, o);
    EXPECT_GT(fit.log_likelihood / n, gmm_oracle::kSixDLogLikelihood[k - 1] / n - 0.02) << "K = " << k;
  }
}

TEST(GaussianMixtureEm, MatchesSklearnOnOverlappingData) {
  const Eigen::MatrixXd x = two_d();
  const GaussianMixtureFit fit = garrt::density::fit_gmm_em(x, 2, tight());
  const double n = static_cast<double>(x.rows());
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.log_likelihood / n, gmm_oracle::kTwoDLogLikelihoodK2 / n, 1e-7);
  EXPECT_NEAR(fit.bic, gmm_oracle::kTwoDBicK2, 1e-4);
  double w = 0.0;
  for (double v : fit.weights) w += v;
  EXPECT_NEAR(w, 1.0, 1e-14);
}

TEST(GaussianMixtureEm, BicSelectsTheTrueNumberOfComponents) {
  const Eigen::MatrixXd x = six_d();
  GmmEmOptions o = tight();
  o.tolerance = 1e-8;
  const GaussianMixtureFit fit = garrt::density::fit_gmm_bic(x, o);
  ASSERT_EQ(gmm_oracle::kSixDBestK, 3);
  EXPECT_EQ(fit.components(), 3);
  ASSERT_EQ(fit.bic_by_k.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_GE(fit.bic_by_k[k], fit.bic);
  EXPECT_EQ(fit.bic, fit.bic_by_k[2]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.bic_by_k[k], gmm_oracle::kSixDBic[k], 1e-3);
  // The three recovered means are the generating ones (to a few standard errors of 0.1–0.2).
  const std::vector<Eigen::VectorXd> truth = {
      Eigen::VectorXd::Zero(6), (Eigen::VectorXd(6) << 12, 0, 0, 5, 0, 0).finished(),
      (Eigen::VectorXd(6) << 0, -10, 8, 0, 0, 4).finished()};
  for (const auto& t : truth) {
    double nearest = 1e300;
    for (const auto& m : fit.means) nearest = std::min(nearest, (m - t).norm());
    EXPECT_LT(nearest, 0.6);
  }
}

TEST(GaussianMixtureEm, BicIsTheFormula) {
  const Eigen::MatrixXd x = two_d();
  GmmEmOptions o;
  const GaussianMixtureFit fit = garrt::density::fit_gmm_em(x, 3, o);
  const double p = 2.0 + 3.0 * 2.0 + 3.0 * 3.0;
  EXPECT_EQ(garrt::density::gmm_parameter_count(3, 2), p);
  EXPECT_NEAR(fit.bic, -2.0 * fit.log_likelihood + p * std::log(400.0), 1e-9);
  EXPECT_EQ(garrt::density::gmm_parameter_count(4, 6), 3.0 + 24.0 + 84.0);
}

TEST(GaussianMixtureEm, LogLikelihoodNeverDecreasesOverIterations) {
  const Eigen::MatrixXd x = two_d();
  GmmEmOptions o;
  o.restarts = 1;
  o.tolerance = 0.0;
  o.covariance_regularisation = 0.0;
  double previous = -1e300;
  for (int m = 1; m <= 30; ++m) {
    o.max_iterations = m;
    const GaussianMixtureFit fit = garrt::density::fit_gmm_em(x, 3, o);
    EXPECT_EQ(fit.iterations, m);
    EXPECT_GE(fit.log_likelihood, previous - 1e-9 * std::abs(previous)) << "iteration " << m;
    previous = fit.log_likelihood;
  }
}

TEST(GaussianMixtureEm, SameSeedSameFit) {
  const Eigen::MatrixXd x = two_d();
  GmmEmOptions o;
  o.seed = 42;
  const GaussianMixtureFit a = garrt::density::fit_gmm_em(x, 3, o);
  const GaussianMixtureFit b = garrt::density::fit_gmm_em(x, 3, o);
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(a.means[j], b.means[j]);
}

TEST(GaussianMixtureEm, ThreadsDoNotChangeTheBicFit) {
  const Eigen::MatrixXd x = two_d();
  GmmEmOptions o;
  o.max_components = 5;
  o.threads = 1;
  const GaussianMixtureFit a = garrt::density::fit_gmm_bic(x, o);
  o.threads = 3;
  const GaussianMixtureFit b = garrt::density::fit_gmm_bic(x, o);
  EXPECT_EQ(a.bic_by_k, b.bic_by_k);
  EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  ASSERT_EQ(a.components(), b.components());
  for (int j = 0; j < a.components(); ++j) EXPECT_EQ(a.covariances[j], b.covariances[j]);
  o.threads = -1;
  EXPECT_THROW(garrt::density::fit_gmm_bic(x, o), garrt::InvalidArgument);
}

TEST(GaussianMixtureEm, RegularisationKeepsSingularDataFinite) {
  // A constant column and a duplicated column: every sample covariance is singular.
  Eigen::MatrixXd x = two_d();
  Eigen::MatrixXd y(x.rows(), 4);
  y << x, Eigen::VectorXd::Constant(x.rows(), 3.0), x.col(0);
  GmmEmOptions o;
  o.covariance_regularisation = 1e-6;
  const GaussianMixtureFit fit = garrt::density::fit_gmm_em(y, 2, o);
  EXPECT_TRUE(std::isfinite(fit.log_likelihood));
  for (const auto& c : fit.covariances) {
    EXPECT_GE(c(2, 2), 1e-6 * (1 - 1e-9));
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(c).info(), Eigen::Success);
  }
  // One point, one component: the covariance is the regularisation.
  const GaussianMixtureFit one = garrt::density::fit_gmm_em(Eigen::MatrixXd::Ones(1, 3), 1, o);
  EXPECT_NEAR(one.covariances[0](1, 1), 1e-6, 1e-15);
  EXPECT_NEAR(one.means[0](2), 1.0, 1e-12);
}

TEST(GaussianMixtureEm, LogPdfMatchesScipy) {
  GaussianMixtureFit m;
  m.weights = gmm_oracle::kPdfWeights;
  const Eigen::MatrixXd means = matrix(gmm_oracle::kPdfMeans, 2, 3);
  const Eigen::MatrixXd covs = matrix(gmm_oracle::kPdfCovariances, 6, 3);
  for (int j = 0; j < 2; ++j) {
    m.means.push_back(means.row(j).transpose());
    m.covariances.push_back(covs.block(3 * j, 0, 3, 3));
  }
  const Eigen::MatrixXd points = matrix(gmm_oracle::kPdfPoints, 5, 3);
  for (int i = 0; i < 5; ++i) {
    const double expected = gmm_oracle::kPdfLogValues[i];
    EXPECT_NEAR(m.log_pdf(points.row(i).transpose()), expected, 1e-12 * std::max(1.0, std::abs(expected))) << i;
  }
  EXPECT_THROW(m.log_pdf(Eigen::VectorXd::Zero(2)), garrt::InvalidArgument);
}

TEST(GaussianMixtureEm, SamplesReproduceWeightsMeansAndVariances) {
  GaussianMixtureFit m;
  m.weights = {0.2, 0.5, 0.3};
  m.means = {Eigen::Vector2d(0, 0), Eigen::Vector2d(5, -1), Eigen::Vector2d(-3, 4)};
  m.covariances = {(Eigen::Matrix2d() << 1.0, 0.5, 0.5, 2.0).finished(), Eigen::Matrix2d::Identity() * 0.25,
                   (Eigen::Matrix2d() << 3.0, -1.0, -1.0, 1.0).finished()};
  auto g = garrt::stats::make_engine(7);
  constexpr int kN = 200000;
  std::vector<double> counts(3, 0.0);
  std::vector<std::vector<double>> coords(6);
  for (int i = 0; i < kN; ++i) {
    std::size_t c = 99;
    const Eigen::VectorXd x = m.sample(g, &c);
    ASSERT_LT(c, 3u);
    counts[c] += 1.0;
    coords[2 * c].push_back(x[0]);
    coords[2 * c + 1].push_back(x[1]);
  }
  EXPECT_TRUE(garrt::testing::matches_probabilities(counts, m.weights));
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 2; ++k) {
      const double var = m.covariances[c](k, k);
      EXPECT_TRUE(garrt::testing::mean_matches(coords[2 * c + k], m.means[c][k], std::sqrt(var)));
      EXPECT_TRUE(garrt::testing::variance_matches(coords[2 * c + k], m.means[c][k], var, 3.0 * var * var));
    }
  }
}

TEST(GaussianMixtureEm, FitThenSampleThenFit) {
  const Eigen::MatrixXd x = six_d();
  GmmEmOptions o;
  o.max_components = 4;
  const GaussianMixtureFit fit = garrt::density::fit_gmm_bic(x, o);
  ASSERT_EQ(fit.components(), 3);
  auto g = garrt::stats::make_engine(8);
  Eigen::MatrixXd y(3000, 6);
  for (int i = 0; i < y.rows(); ++i) y.row(i) = fit.sample(g).transpose();
  const GaussianMixtureFit refit = garrt::density::fit_gmm_bic(y, o);
  EXPECT_EQ(refit.components(), 3);
  for (const auto& m : fit.means) {
    double nearest = 1e300;
    for (const auto& r : refit.means) nearest = std::min(nearest, (m - r).norm());
    EXPECT_LT(nearest, 0.5);
  }
}

TEST(GaussianMixtureEm, RejectsBadInput) {
  const Eigen::MatrixXd x = two_d();
  GmmEmOptions o;
  EXPECT_THROW(garrt::density::fit_gmm_em(Eigen::MatrixXd(0, 2), 1, o), garrt::InvalidArgument);
  EXPECT_THROW(garrt::density::fit_gmm_em(x, 0, o), garrt::InvalidArgument);
  EXPECT_THROW(garrt::density::fit_gmm_em(x, 401, o), garrt::InvalidArgument);
  Eigen::MatrixXd bad = x;
  bad(3, 1) = std::nan("");
  EXPECT_THROW(garrt::density::fit_gmm_em(bad, 2, o), garrt::InvalidArgument);
  o.restarts = 0;
  EXPECT_THROW(garrt::density::fit_gmm_em(x, 2, o), garrt::InvalidArgument);
  o = GmmEmOptions{};
  o.covariance_regularisation = -1.0;
  EXPECT_THROW(garrt::density::fit_gmm_bic(x, o), garrt::InvalidArgument);
  o = GmmEmOptions{};
  o.max_components = 0;
  EXPECT_THROW(garrt::density::fit_gmm_bic(x, o), garrt::InvalidArgument);
  // Fewer points than max_components: K stops at n.
  o = GmmEmOptions{};
  const GaussianMixtureFit small = garrt::density::fit_gmm_bic(x.topRows(4), o);
  EXPECT_EQ(small.bic_by_k.size(), 4u);
}

}  // namespace
