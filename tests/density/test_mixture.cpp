#include "garrt/density/mixture.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "stat_test_util.hpp"

namespace {

using garrt::density::Component;
using garrt::density::Mixture;
using garrt::density::OrientationModel;
using garrt::density::TruncatedSampler;

Eigen::Matrix3d cov(double d) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Constant(0.1);
  c.diagonal().setConstant(d);
  return c;
}

Mixture three(OrientationModel model) {
  return Mixture({Component(0.33, Eigen::Vector3d(0, 0, 0), cov(3), Eigen::Vector4d(0.462, 0.191, -0.845, -0.191), 200),
                  Component(0.33, Eigen::Vector3d(3, 3, 3), cov(3), Eigen::Vector4d(0.733, 0.462, -0.191, 0.462), 50),
                  Component(0.66, Eigen::Vector3d(6, 6, 6), cov(1), Eigen::Vector4d(0, -1, 0, 0), 1e4)},
                 model);
}

TEST(Mixture, WeightsAreRenormalised) {
  const Mixture m = three(OrientationModel::kVmf);
  EXPECT_DOUBLE_EQ(m.component(0).weight(), 0.25);
  EXPECT_DOUBLE_EQ(m.component(2).weight(), 0.5);
  EXPECT_THROW(Mixture({}), garrt::InvalidArgument);
  EXPECT_THROW(Component(0.0, Eigen::Vector3d::Zero(), cov(1), Eigen::Vector4d(1, 0, 0, 0), 1.0), garrt::InvalidArgument);
}

TEST(Mixture, LogPdfIsTheLogOfTheWeightedSum) {
  // κ ≤ 200 so that the direct (non-log) sum below stays finite.
  for (auto model : {OrientationModel::kVmf, OrientationModel::kAntipodalVmf}) {
    const Mixture m({Component(1, Eigen::Vector3d(0, 0, 0), cov(3), Eigen::Vector4d(0.462, 0.191, -0.845, -0.191), 200),
                     Component(2, Eigen::Vector3d(3, 3, 3), cov(1), Eigen::Vector4d(0.733, 0.462, -0.191, 0.462), 5)},
                    model);
    const Eigen::Vector3d p(2.0, 2.5, 3.0);
    const Eigen::Vector4d q = Eigen::Vector4d(0.7, 0.4, -0.2, 0.5).normalized();
    double sum = 0.0;
    for (std::size_t j = 0; j < m.size(); ++j) {
      const auto& c = m.component(j);
      const double t = c.kappa() * c.orientation().mean().dot(q);
      const double f = std::exp(c.orientation().log_normalizer()) * (model == OrientationModel::kVmf ? std::exp(t) : std::cosh(t));
      sum += c.weight() * std::exp(c.position().log_pdf(p)) * f;
    }
    EXPECT_NEAR(m.log_pdf(p, q), std::log(sum), 1e-12 * std::fabs(std::log(sum)));
  }
}

// A non-finite pose has no density: NaN (std::max in the log-sum dropped the NaN terms: −∞).
TEST(Mixture, LogPdfOfANonFinitePoseIsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (auto model : {OrientationModel::kVmf, OrientationModel::kAntipodalVmf}) {
    const Mixture m = three(model);
    const Eigen::Vector4d q = Eigen::Vector4d(0.7, 0.4, -0.2, 0.5).normalized();
    EXPECT_TRUE(std::isfinite(m.log_pdf(Eigen::Vector3d(1, 1, 1), q)));
    EXPECT_TRUE(std::isnan(m.log_pdf(Eigen::Vector3d(nan, 1, 1), q)));
    EXPECT_TRUE(std::isnan(m.log_pdf(Eigen::Vector3d(inf, 1, 1), q)));
    EXPECT_TRUE(std::isnan(m.log_pdf(Eigen::Vector3d(1, 1, 1), Eigen::Vector4d(nan, 0, 0, 1))));
  }
}

TEST(Mixture, AntipodalModelIgnoresTheQuaternionSign) {
  const Mixture a = three(OrientationModel::kAntipodalVmf);
  const Mixture v = three(OrientationModel::kVmf);
  const Eigen::Vector3d p(3, 3, 3);
  const Eigen::Vector4d q = Eigen::Vector4d(0.733, 0.462, -0.191, 0.462).normalized();
  EXPECT_DOUBLE_EQ(a.log_pdf(p, q), a.log_pdf(p, -q));
  EXPECT_GT(v.log_pdf(p, q) - v.log_pdf(p, -q), 10.0);
  // Means are reported with w >= 0 under the antipodal model; the plain model keeps the sign given.
  EXPECT_GE(a.component(2).orientation().mean()[0], 0.0);
  EXPECT_GT(a.component(2).orientation().mean()[1], 0.0);  // [0,-1,0,0] → [0,1,0,0]
  EXPECT_LT(v.component(2).orientation().mean()[1], 0.0);
}

// garrt-predict at a component's mean with κ from 1e12 to 1e300: the orientation term is
// log C₄(κ) + log cosh(κ) ≈ 1.5 log κ − 1.5 log 2π − log 2, up 1.5 log 10 per decade. Until 2026-12-25
// it was log C₄(κ) + κ·1 in doubles: 49.1 came out as 51.2 at κ = 1e16, and 0 from κ = 1e18 on.
TEST(Mixture, LogPdfAtTheMeanKeepsItsDigitsAtAnyConcentration) {
  const Eigen::Vector4d mean = Eigen::Vector4d(0.5, -0.5, 0.5, 0.5);
  double previous = 0.0;
  for (int e = 12; e <= 300; e += (e < 18 ? 1 : 94)) {
    const double kappa = std::pow(10.0, e);
    for (auto model : {OrientationModel::kVmf, OrientationModel::kAntipodalVmf}) {
      const Mixture m({Component(1, Eigen::Vector3d(1, 2, 3), cov(1), mean, kappa)}, model);
      const double orientation = m.log_pdf(Eigen::Vector3d(1, 2, 3), mean) - m.component(0).position().log_pdf(Eigen::Vector3d(1, 2, 3));
      const double want = 1.5 * std::log(kappa) - 1.5 * std::log(2.0 * M_PI) - (model == OrientationModel::kVmf ? 0.0 : std::log(2.0));
      EXPECT_NEAR(orientation, want, 1e-12 * want) << "kappa 1e" << e;
      if (model == OrientationModel::kAntipodalVmf && e > 12 && e <= 18) {
        EXPECT_NEAR(orientation - previous, 1.5 * std::log(10.0), 1e-12);
      }
      if (model == OrientationModel::kAntipodalVmf) previous = orientation;
    }
  }
}

TEST(Mixture, ComponentsAreDrawnByWeight) {
  const Mixture m = three(OrientationModel::kVmf);
  garrt::stats::Engine g(9);
  std::vector<double> counts(3, 0.0);
  for (int i = 0; i < 100000; ++i) counts[m.sample_component(g)] += 1.0;
  EXPECT_TRUE(garrt::testing::matches_probabilities(counts, {0.25, 0.25, 0.5}));
}

TEST(TruncatedSampler, ThresholdsAreTheRightQuantiles) {
  const Mixture m = three(OrientationModel::kVmf);
  const TruncatedSampler t(m);
  for (std::size_t j = 0; j < m.size(); ++j) {
    EXPECT_NEAR(t.max_angle(j), m.component(j).orientation().angle_quantile(0.997), 1e-12);
  }
  EXPECT_DOUBLE_EQ(t.max_mahalanobis_squared(), 9.0);
  EXPECT_THROW(TruncatedSampler(m, -1.0), garrt::InvalidArgument);
  EXPECT_THROW(TruncatedSampler(m, 3.0, 1.0), garrt::InvalidArgument);
}

// The sampler keeps a pointer to its mixture: a temporary one would dangle, so it does not compile.
TEST(TruncatedSampler, RefusesATemporaryMixture) {
  static_assert(std::is_constructible_v<TruncatedSampler, const Mixture&>);
  static_assert(!std::is_constructible_v<TruncatedSampler, Mixture>);
  static_assert(!std::is_constructible_v<TruncatedSampler, Mixture&&, double>);
  EXPECT_FALSE((std::is_constructible_v<TruncatedSampler, Mixture>));
}

TEST(TruncatedSampler, SamplesStayInsideAndHaveTheTruncatedLaw) {
  for (auto model : {OrientationModel::kVmf, OrientationModel::kAntipodalVmf}) {
    const Mixture m = three(model);
    const TruncatedSampler t(m);
    garrt::stats::Engine g(11);
    const int n = 100000;
    std::size_t proposals = 0;
    std::vector<double> d2, comp;
    for (int i = 0; i < n; ++i) {
      const auto s = t.sample(g, &proposals);
      const auto& c = m.component(s.component);
      const double m2 = c.position().mahalanobis_squared(s.pose.position);
      ASSERT_LE(m2, 9.0);
      double dot = c.orientation().mean().dot(s.pose.orientation);
      if (model == OrientationModel::kAntipodalVmf) dot = std::fabs(dot);
      ASSERT_LE(std::acos(std::min(1.0, dot)), t.max_angle(s.component) + 1e-12);
      d2.push_back(m2);
      comp.push_back(static_cast<double>(s.component));
    }
    // The squared Mahalanobis distance is χ²(3) truncated at 9: quantiles F⁻¹(p·F(9)).
    const boost::math::chi_squared chi3(3);
    const double f9 = boost::math::cdf(chi3, 9.0);
    EXPECT_TRUE(garrt::testing::matches_quantiles(d2, [&](double p) { return boost::math::quantile(chi3, p * f9); }));
    // Acceptance probability p = F(9)·0.997 per proposal. Proposals until n acceptances are
    // negative binomial, so n/proposals has standard error p·√((1 − p)/n).
    const double acc = f9 * 0.997;
    const double rate = static_cast<double>(n) / static_cast<double>(proposals);
    EXPECT_NEAR(rate, acc, garrt::testing::kZ * acc * std::sqrt((1 - acc) / n));
    // Weights are exact: redraws stay within the chosen component.
    std::vector<double> is2(n);
    for (int i = 0; i < n; ++i) is2[i] = comp[i] == 2.0 ? 1.0 : 0.0;
    EXPECT_TRUE(garrt::testing::mean_matches(is2, 0.5, 0.5));
  }
}

}  // namespace
