#include "garrt/dpmm/gibbs.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <set>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"
#include "stat_test_util.hpp"

namespace {

using garrt::dpmm::ClusterStats;
using garrt::dpmm::FitOptions;
using garrt::dpmm::GibbsSampler;
using garrt::dpmm::KappaPrior;

struct Fixture {
  garrt::dpmm::FitData data;
  FitOptions opt;
  KappaPrior prior{1.0, 0.99};
  explicit Fixture(int n = 300) {
    const auto m = garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/op.json").mixture;
    garrt::density::SampleOptions so;
    so.count = static_cast<std::size_t>(n);
    so.seed = 2;
    std::vector<garrt::geometry::Pose> p;
    for (const auto& s : garrt::density::sample_poses(m, so).samples) p.push_back(s.pose);
    data = garrt::dpmm::make_fit_data(p, opt.orientation_model);
  }
};

ClusterStats some_stats(const garrt::dpmm::FitData& d, int n) {
  ClusterStats st;
  for (int i = 0; i < n; ++i) st.add(d.y[i], d.q[i]);
  return st;
}

TEST(GibbsStep, MeanMatchesItsClosedForm) {
  Fixture f;
  GibbsSampler s(f.data, f.opt, f.prior);
  s.initialize();
  auto& h = s.state().hyper;
  h.lambda = Eigen::Vector3d(0.5, -1.0, 2.0);
  h.r << 0.5, 0.1, 0.0, 0.1, 0.4, 0.05, 0.0, 0.05, 0.3;
  Eigen::Matrix3d prec;
  prec << 2.0, 0.2, 0.1, 0.2, 1.5, 0.0, 0.1, 0.0, 1.0;
  const ClusterStats st = some_stats(f.data, 7);
  const Eigen::Matrix3d p = st.n * prec + h.r;
  const Eigen::Matrix3d cov = p.inverse();
  const Eigen::Vector3d mean = cov * (prec * st.sum_y + h.r * h.lambda);
  garrt::stats::Engine g(1);
  const int n = 50000;
  std::vector<std::vector<double>> x(3);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = s.sample_mean(st, prec, g);
    for (int a = 0; a < 3; ++a) x[a].push_back(v[a]);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(garrt::testing::mean_matches(x[a], mean[a], std::sqrt(cov(a, a)))) << a;
    EXPECT_TRUE(garrt::testing::variance_matches(x[a], mean[a], cov(a, a), 3 * cov(a, a) * cov(a, a))) << a;
  }
}

TEST(GibbsStep, PrecisionIsTheConjugateWishart) {
  Fixture f;
  GibbsSampler s(f.data, f.opt, f.prior);
  s.initialize();
  auto& h = s.state().hyper;
  h.beta = 4.5;
  h.w << 1.0, 0.1, 0.0, 0.1, 2.0, 0.3, 0.0, 0.3, 1.5;
  const ClusterStats st = some_stats(f.data, 12);
  const Eigen::Vector3d mu(0.1, 0.2, -0.1);
  const double dof = h.beta + st.n;
  const Eigen::Matrix3d scale = (h.beta * h.w + st.scatter_about(mu)).inverse();
  garrt::stats::Engine g(2);
  const int n = 40000;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b <= a; ++b) {
      std::vector<double> e;
      garrt::stats::Engine ge(100 + 3 * a + b);
      for (int i = 0; i < n; ++i) e.push_back(s.sample_precision(st, mu, ge)(a, b));
      const double sd = std::sqrt(dof * (scale(a, b) * scale(a, b) + scale(a, a) * scale(b, b)));
      EXPECT_TRUE(garrt::testing::mean_matches(e, dof * scale(a, b), sd)) << a << b;
    }
  }
}

TEST(GibbsStep, DirectionIsTheConjugateVmf) {
  // Under both priors of the mean orientations: the data's vMF(m₀, t) adds m₀t to the resultant.
  for (const auto prior : {garrt::dpmm::MeanPrior::kUniform, garrt::dpmm::MeanPrior::kData}) {
    Fixture f;
    f.opt.mean_prior = prior;
    f.data.prior_t = prior == garrt::dpmm::MeanPrior::kData ? f.data.t : 0.0;
    ASSERT_EQ(f.data.prior_t > 1.0, prior == garrt::dpmm::MeanPrior::kData);
    GibbsSampler s(f.data, f.opt, f.prior);
    s.initialize();
    const ClusterStats st = some_stats(f.data, 5);
    const double kappa = 30.0;
    const Eigen::Vector4d v = f.data.m0 * f.data.prior_t + kappa * st.sum_q;
    garrt::stats::Engine g(3);
    std::vector<double> t;
    for (int i = 0; i < 50000; ++i) t.push_back(v.normalized().dot(s.sample_direction(st, kappa, g)));
    const double a = garrt::stats::mean_resultant_length(4, v.norm());
    const double var = 1.0 - 3.0 * a / v.norm() - a * a;
    EXPECT_TRUE(garrt::testing::mean_matches(t, a, std::sqrt(var))) << garrt::dpmm::to_string(prior);
  }
}

// κ | m ∝ C₄(κ)^{a+n} exp(κ(b + mᵀΣsq)). 4000 independent slice chains of 30 updates each against
// the quantiles of that density integrated numerically (Simpson on log κ, then bisection).
TEST(GibbsStep, KappaSliceStepMatchesTheNumericalPosterior) {
  Fixture f;
  GibbsSampler s(f.data, f.opt, f.prior);
  s.initialize();
  ClusterStats st;
  for (std::size_t i = 0; i < f.data.size() && st.n < 40; ++i)
    if (f.data.q[i].dot(f.data.q[0]) > 0.9) st.add(f.data.y[i], f.data.q[i]);
  ASSERT_EQ(st.n, 40);
  const Eigen::Vector4d m = st.sum_q.normalized();
  const double a = f.prior.a() + st.n, b = f.prior.b() + m.dot(st.sum_q);
  auto logf = [&](double w) { return a * garrt::stats::log_vmf_normalizer(4, std::exp(w)) + b * std::exp(w) + w; };
  const double lo = std::log(1.0), hi = std::log(5000.0);
  const int grid = 20000;
  std::vector<double> cdf(grid + 1, 0.0);
  double peak = -1e300;
  for (int i = 0; i <= grid; ++i) peak = std::max(peak, logf(lo + (hi - lo) * i / grid));
  for (int i = 1; i <= grid; ++i) {
    const double w0 = lo + (hi - lo) * (i - 1) / grid, w1 = lo + (hi - lo) * i / grid, wm = 0.5 * (w0 + w1);
    cdf[i] = cdf[i - 1] + (w1 - w0) / 6.0 * (std::exp(logf(w0) - peak) + 4 * std::exp(logf(wm) - peak) + std::exp(logf(w1) - peak));
  }
  for (double& c : cdf) c /= cdf.back();
  auto quantile = [&](double p) {
    const auto it = std::lower_bound(cdf.begin(), cdf.end(), p);
    return std::exp(lo + (hi - lo) * static_cast<double>(it - cdf.begin()) / grid);
  };
  garrt::stats::Engine g(4);
  std::vector<double> xs;
  for (int c = 0; c < 4000; ++c) {
    double k = 50.0;
    for (int it = 0; it < 30; ++it) k = s.sample_kappa(st, m, k, g);
    xs.push_back(k);
  }
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, quantile, 10));
}

TEST(GibbsSweep, KeepsTheSufficientStatisticsExact) {
  Fixture f(200);
  GibbsSampler s(f.data, f.opt, f.prior);
  s.initialize();
  garrt::stats::Engine g(5);
  for (int it = 0; it < 20; ++it) s.iterate(g);
  const auto& st = s.state();
  int total = 0;
  for (auto slot : st.active) {
    ClusterStats recomputed;
    for (std::size_t i = 0; i < f.data.size(); ++i)
      if (st.assign[i] == slot) recomputed.add(f.data.y[i], st.sign[i] * f.data.q[i]);
    const auto& c = st.cluster(slot).stats;
    EXPECT_EQ(c.n, recomputed.n);
    EXPECT_GT(c.n, 0);
    EXPECT_LT((c.sum_y - recomputed.sum_y).norm(), 1e-9);
    EXPECT_LT((c.sum_yy - recomputed.sum_yy).norm(), 1e-8);
    EXPECT_LT((c.sum_q - recomputed.sum_q).norm(), 1e-9);
    total += c.n;
  }
  EXPECT_EQ(total, 200);
  EXPECT_TRUE(std::isfinite(s.log_posterior()));
}

TEST(GibbsInit, OverSegmentedStartIsAValidStateAndSplitsTightGroups) {
  // Four tight groups, 40 points each: two share a position and differ by a 90° turn, two more
  // positions 4 units away along x and y.
  std::vector<garrt::geometry::Pose> poses;
  garrt::stats::Engine noise(3);
  for (int i = 0; i < 160; ++i) {
    const int grp = i % 4;
    Eigen::Vector3d jitter;
    garrt::stats::standard_normals(noise, jitter, 3);
    const Eigen::Vector3d centre = grp == 2 ? Eigen::Vector3d(4, 0, 0) : grp == 3 ? Eigen::Vector3d(0, 4, 0)
                                                                              : Eigen::Vector3d::Zero();
    const Eigen::Vector3d p = centre + 0.2 * jitter;
    const double a = (grp % 2 ? 0.7853981633974483 : 0.0) + 0.01 * garrt::stats::standard_normal(noise);
    poses.push_back({p, Eigen::Vector4d(std::cos(a), 0, 0, std::sin(a))});
  }
  // The single-site sampler under the thesis's prior of the mean orientations: under the uniform
  // prior this chain (seed 9) merges groups 1 and 3 (same turn, 4 units apart) early and, by single
  // points, cannot split them again within 300 iterations — what split–merge moves are for.
  FitOptions opt;
  opt.mean_prior = garrt::dpmm::MeanPrior::kData;
  const auto data = garrt::dpmm::make_fit_data(poses, opt.orientation_model, opt.mean_prior);
  KappaPrior prior{1.0, 0.99};
  GibbsSampler s(data, opt, prior);
  garrt::stats::Engine g(9);
  s.initialize(g, 12);
  const auto& st = s.state();
  EXPECT_GE(st.k(), 4);
  EXPECT_LE(st.k(), 12);
  int total = 0;
  for (auto slot : st.active) {
    ClusterStats recomputed;
    for (std::size_t i = 0; i < data.size(); ++i)
      if (st.assign[i] == slot) recomputed.add(data.y[i], st.sign[i] * data.q[i]);
    EXPECT_EQ(st.cluster(slot).stats.n, recomputed.n);
    EXPECT_LT((st.cluster(slot).stats.sum_q - recomputed.sum_q).norm(), 1e-12);
    total += recomputed.n;
  }
  EXPECT_EQ(total, 160);
  // k-means++ puts a seed in every group, so no initial component mixes two groups.
  for (auto slot : st.active) {
    std::set<int> groups;
    for (std::size_t i = 0; i < data.size(); ++i)
      if (st.assign[i] == slot) groups.insert(static_cast<int>(i % 4));
    EXPECT_EQ(groups.size(), 1u);
  }
  // After some iterations the surplus components have merged into exactly the four groups.
  for (int it = 0; it < 300; ++it) s.iterate(g);
  EXPECT_EQ(s.k_above(0.1), 4);
  for (auto slot : st.active) {
    if (st.cluster(slot).stats.n < 16) continue;
    std::set<int> groups;
    for (std::size_t i = 0; i < data.size(); ++i)
      if (st.assign[i] == slot) groups.insert(static_cast<int>(i % 4));
    EXPECT_EQ(groups.size(), 1u);
  }
  // clusters <= 1 is the one-component start and draws nothing.
  garrt::stats::Engine a(4), b(4);
  s.initialize(a, 1);
  EXPECT_EQ(s.state().k(), 1);
  EXPECT_EQ(a(), b());
}

TEST(GibbsPrior, AuxiliaryMeansFollowTheirPrior) {
  Fixture f;
  GibbsSampler s(f.data, f.opt, f.prior);
  s.initialize();
  auto& h = s.state().hyper;
  h.lambda = Eigen::Vector3d(1.0, 2.0, 3.0);
  h.r = 4.0 * Eigen::Matrix3d::Identity();
  garrt::stats::Engine g(6);
  std::vector<double> x, k;
  for (int i = 0; i < 20000; ++i) {
    const auto p = s.draw_from_prior(g);
    x.push_back(p.mu[1]);
    k.push_back(p.kappa);
  }
  EXPECT_TRUE(garrt::testing::mean_matches(x, 2.0, 0.5));
}

}  // namespace

// ---- the ARS → slice fallback of the β and α steps (ars_or_slice) ----

namespace {

using garrt::stats::LogDensityPoint;

// Not log-concave: h(x) = x²/2 is convex, so the tangent hull lies below h away from the
// abscissae and the first proposal in the tails fails the hull test with a NumericalError.
struct LogConvex {
  LogDensityPoint operator()(double x) const { return {0.5 * x * x, x}; }
};

// N(1, 0.5²) whose derivative cannot be evaluated (NaN, as when a digamma overflows): ARS cannot
// build a hull at all, so every draw is a slice update; the chain must still have the target.
struct NanSlope {
  LogDensityPoint operator()(double x) const { return {-2.0 * (x - 1.0) * (x - 1.0), std::nan("")}; }
};

TEST(GibbsArsOrSlice, FallsBackToSliceWhenTheDensityIsNotLogConcave) {
  garrt::stats::Engine g(11);
  // Direct ARS on this conditional fails numerically ...
  garrt::stats::AdaptiveRejectionOptions ao;
  ao.lower = garrt::dpmm::kLogHyperLower;
  ao.upper = garrt::dpmm::kLogHyperUpper;
  garrt::stats::AdaptiveRejectionSampler ars(LogConvex{}, {-0.5, 0.5}, ao);
  EXPECT_THROW(ars.sample(g), garrt::NumericalError);
  // ... and ars_or_slice takes the slice path and returns a point of the support.
  bool fell_back = false;
  const double x = garrt::dpmm::ars_or_slice(LogConvex{}, 0.0, g, &fell_back);
  EXPECT_TRUE(fell_back);
  EXPECT_GT(x, garrt::dpmm::kLogHyperLower);
  EXPECT_LT(x, garrt::dpmm::kLogHyperUpper);
}

TEST(GibbsArsOrSlice, DoesNotFallBackOnAWellBehavedConditional) {
  garrt::stats::Engine g(12);
  garrt::dpmm::AlphaConditional ac;
  ac.k = 4;
  ac.n = 300;
  bool fell_back = true;
  garrt::dpmm::ars_or_slice(ac, 0.0, g, &fell_back);
  EXPECT_FALSE(fell_back);
}

TEST(GibbsArsOrSlice, FallbackDrawsHaveTheTarget) {
  garrt::stats::Engine g(13);
  std::vector<double> xs;
  int fallbacks = 0;
  for (int c = 0; c < 4000; ++c) {
    double x = 5.0;
    for (int it = 0; it < 20; ++it) {
      bool fell_back = false;
      x = garrt::dpmm::ars_or_slice(NanSlope{}, x, g, &fell_back);
      fallbacks += fell_back;
    }
    xs.push_back(x);
  }
  EXPECT_EQ(fallbacks, 4000 * 20);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, [](double p) {
    return 1.0 + 0.5 * std::sqrt(2.0) * boost::math::erf_inv(2.0 * p - 1.0);
  }, 10));
}

TEST(GibbsArsOrSlice, CatchesOnlyNumericalError) {
  garrt::stats::Engine g(14);
  // Misuse inside the conditional is not a numerical failure: it propagates, no fallback.
  auto misuse = [](double) -> LogDensityPoint { throw garrt::InvalidArgument("bad parameter"); };
  bool fell_back = false;
  EXPECT_THROW(garrt::dpmm::ars_or_slice(misuse, 0.0, g, &fell_back), garrt::InvalidArgument);
  EXPECT_FALSE(fell_back);
  // When the slice fallback fails too (no finite point), its NumericalError propagates.
  auto nowhere = [](double) { return LogDensityPoint{std::nan(""), std::nan("")}; };
  EXPECT_THROW(garrt::dpmm::ars_or_slice(nowhere, 0.0, g), garrt::NumericalError);
}

}  // namespace
