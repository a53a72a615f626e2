// Truncated sampling at the extremes the tools allow: the direct draws (σ < 1.5, mass < 0.25) are
// checked against the exact truncated distributions, and κ up to the largest double samples.

#include <gtest/gtest.h>

#include <boost/math/special_functions/gamma.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "../stat_test_util.hpp"
#include "garrt/density/mixture.hpp"
#include "garrt/density/sampling.hpp"
#include "garrt/stats/random.hpp"

namespace {

using garrt::density::Component;
using garrt::density::Mixture;
using garrt::density::OrientationModel;
using garrt::density::TruncatedSampler;

Eigen::Matrix3d covariance() {
  Eigen::Matrix3d c;
  c << 4.0, 1.0, 0.5, 1.0, 2.0, 0.3, 0.5, 0.3, 1.0;
  return c;
}

Mixture one_component(double kappa, OrientationModel model = OrientationModel::kAntipodalVmf) {
  return Mixture({Component(1.0, Eigen::Vector3d(1, 2, 3), covariance(), Eigen::Vector4d(0.5, 0.5, -0.5, 0.5), kappa)},
                 model);
}

std::vector<garrt::density::MixtureSample> draw(const Mixture& m, double sigma, double mass, int n) {
  const TruncatedSampler t(m, sigma, mass);
  auto g = garrt::stats::make_engine(11, 0);
  std::vector<garrt::density::MixtureSample> out;
  for (int i = 0; i < n; ++i) out.push_back(t.sample(g));
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The Mahalanobis radius of a σ-truncated 3-D Gaussian: P(r ≤ t) = P(3/2, t²/2) / P(3/2, σ²/2).
TEST(TruncatedSampling, SmallSigmaDrawsTheTruncatedGaussianExactly) {
  for (double sigma : {0.05, 0.5, 1.2}) {
    const Mixture m = one_component(50.0);
    std::vector<double> radii;
    for (const auto& s : draw(m, sigma, 0.997, 20000)) {
      radii.push_back(std::sqrt(m.component(0).position().mahalanobis_squared(s.pose.position)));
    }
    const double top = boost::math::gamma_p(1.5, 0.5 * sigma * sigma);
    EXPECT_TRUE(garrt::testing::matches_quantiles(radii, [&](double p) {
      return std::sqrt(2.0 * boost::math::gamma_p_inv(1.5, p * top));
    })) << "sigma " << sigma;
    for (double r : radii) ASSERT_LE(r, sigma * (1 + 1e-12));
  }
}

TEST(TruncatedSampling, TinySigmaEndsAtTheMean) {
  const Mixture m = one_component(50.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : draw(m, 1e-300, 0.997, 1000)) {
    ASSERT_TRUE(s.pose.position.allFinite());
    ASSERT_LE((s.pose.position - Eigen::Vector3d(1, 2, 3)).norm(), 1e-299);
  }
  EXPECT_LT(seconds_since(t0), 1.0);
}

// The angle from the mean of a mass-truncated vMF: P(θ ≤ quantile(q)) = q / mass for q ≤ mass.
TEST(TruncatedSampling, SmallOrientationMassDrawsTheTruncatedAngleExactly) {
  for (auto model : {OrientationModel::kAntipodalVmf, OrientationModel::kVmf}) {
    for (double kappa : {0.0, 3.0, 200.0, 1e6}) {
      for (double mass : {0.2, 1e-3}) {
        const bool folded = model == OrientationModel::kAntipodalVmf;
        const Mixture m = one_component(kappa, model);
        const Eigen::Vector4d mu = m.component(0).orientation().mean();
        std::vector<double> angles;
        for (const auto& s : draw(m, 3.0, mass, 20000)) {
          ASSERT_NEAR(s.pose.orientation.norm(), 1.0, 1e-12);
          const double c = mu.dot(s.pose.orientation);
          angles.push_back(folded ? std::acos(std::min(1.0, std::fabs(c))) : std::acos(std::min(1.0, c)));
        }
        EXPECT_TRUE(garrt::testing::matches_quantiles(angles, [&](double p) {
          return garrt::stats::detail::vmf_angle_quantile(4, kappa, folded, p * mass);
        })) << "kappa " << kappa << " mass " << mass << (folded ? " antipodal" : " vmf");
      }
    }
  }
}

// Under the antipodal model the cap near −μ keeps its share ∫ e^{−κ(1+cos θ)} sin²θ / ∫ [e^{−κ(1−cos θ)}
// + e^{−κ(1+cos θ)}] sin²θ over [0, θmax] (the plain vMF draw restricted to the folded region).
TEST(TruncatedSampling, AntipodalFarCapKeepsItsShare) {
  const double kappa = 0.7, mass = 0.2;
  const Mixture m = one_component(kappa);
  const double theta_max = TruncatedSampler(m, 3.0, mass).max_angle(0);
  double far = 0.0, total = 0.0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    const double t = (i + 0.5) * theta_max / steps, s2 = std::sin(t) * std::sin(t);
    far += std::exp(-kappa * (1 + std::cos(t))) * s2;
    total += (std::exp(-kappa * (1 - std::cos(t))) + std::exp(-kappa * (1 + std::cos(t)))) * s2;
  }
  const double p = far / total;
  const int n = 40000;
  double count = 0.0;
  const Eigen::Vector4d mu = m.component(0).orientation().mean();
  for (const auto& s : draw(m, 3.0, mass, n)) count += mu.dot(s.pose.orientation) < 0.0;
  EXPECT_NEAR(count / n, p, garrt::testing::kZ * std::sqrt(p * (1 - p) / n)) << "expected share " << p;
}

TEST(TruncatedSampling, TinyMassAndHugeKappaStayFast) {
  const auto t0 = std::chrono::steady_clock::now();
  for (double kappa : {1e300, std::numeric_limits<double>::max()}) {
    const Mixture m = one_component(kappa);
    const Eigen::Vector4d mu = m.component(0).orientation().mean();
    for (double mass : {1e-9, 0.997}) {
      for (const auto& s : draw(m, 3.0, mass, 500)) {
        ASSERT_TRUE(s.pose.orientation.allFinite());
        ASSERT_NEAR(std::fabs(mu.dot(s.pose.orientation)), 1.0, 1e-12);
      }
    }
  }
  const Mixture m = one_component(10.0);
  for (const auto& s : draw(m, 0.01, 1e-9, 500)) ASSERT_TRUE(s.pose.orientation.allFinite());
  EXPECT_LT(seconds_since(t0), 2.0);
}

TEST(TruncatedSampling, PlainSamplingWithHugeKappaEnds) {
  for (double kappa : {1e200, 1e300, std::numeric_limits<double>::max()}) {
    const Mixture m = one_component(kappa);
    auto g = garrt::stats::make_engine(3, 0);
    const Eigen::Vector4d mu = m.component(0).orientation().mean();
    for (int i = 0; i < 1000; ++i) ASSERT_NEAR(std::fabs(mu.dot(m.sample(g).pose.orientation)), 1.0, 1e-12);
  }
}

TEST(TruncatedSampling, WeightsNearTheLargestDoubleStayEqual) {
  const double w = 1e308;
  const Mixture m({Component(w, Eigen::Vector3d(0, 0, 0), covariance(), Eigen::Vector4d(1, 0, 0, 0), 5.0),
                   Component(w, Eigen::Vector3d(9, 0, 0), covariance(), Eigen::Vector4d(1, 0, 0, 0), 5.0),
                   Component(w, Eigen::Vector3d(0, 9, 0), covariance(), Eigen::Vector4d(1, 0, 0, 0), 5.0)});
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(m.component(j).weight(), 1.0 / 3.0, 1e-15);
  garrt::density::SampleOptions o;
  o.count = 9000;
  std::vector<double> counts(3, 0.0);
  for (const auto& s : garrt::density::sample_poses(m, o).samples) counts[s.component] += 1.0;
  EXPECT_TRUE(garrt::testing::matches_probabilities(counts, {1.0 / 3, 1.0 / 3, 1.0 / 3}));
}

}  // namespace
