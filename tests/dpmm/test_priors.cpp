#include "garrt/dpmm/priors.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/state.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/wishart.hpp"
#include "stat_test_util.hpp"

namespace {

using garrt::dpmm::AlphaConditional;
using garrt::dpmm::BetaConditional;
using garrt::dpmm::KappaPrior;

// ∫ g by Simpson on w = log κ over a wide grid: an integration independent of the prior's table.
double integrate_log(const std::function<double(double)>& log_density, double lo, double hi, int n = 200000) {
  double s = 0.0;
  const double h = (hi - lo) / n;
  for (int i = 0; i <= n; ++i) {
    const double w = lo + i * h;
    const double c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    s += c * std::exp(log_density(std::exp(w)) + w);
  }
  return s * h / 3.0;
}

TEST(KappaPrior, IsNormalisedAndRejectsImproperSettings) {
  for (auto [a, b] : {std::pair{5.0, 4.7}, std::pair{1.0, 0.99}, std::pair{2.0, 0.5}}) {
    const KappaPrior p(a, b);
    EXPECT_NEAR(integrate_log([&](double k) { return p.log_pdf(k); }, -16.0, std::log(40.0 / (a - b)) + 3.0), 1.0, 1e-4)
        << a << "," << b;
  }
  EXPECT_THROW(KappaPrior(1.0, 1.0), garrt::InvalidArgument);
  EXPECT_THROW(KappaPrior(1.0, 0.0), garrt::InvalidArgument);
}

TEST(KappaPrior, DrawsMatchItsQuantiles) {
  const KappaPrior p(5.0, 4.7);
  // Quantiles of the CDF integrated independently (Simpson on a fine grid, then bisection).
  auto cdf = [&](double k) { return integrate_log([&](double x) { return p.log_pdf(x); }, -16.0, std::log(k), 20000); };
  auto quantile = [&](double u) {
    double lo = 1e-7, hi = 1e4;
    for (int i = 0; i < 60; ++i) {
      const double m = std::sqrt(lo * hi);
      (cdf(m) < u ? lo : hi) = m;
    }
    return std::sqrt(lo * hi);
  };
  garrt::stats::Engine g(3);
  std::vector<double> xs(20000);
  for (double& x : xs) x = p.sample(g);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, quantile, 10));
}

// log g(κ) against mpmath (tests/oracle/make_kappa_prior_oracle.py), the thesis's prior and ones with
// large a and b near a. Those (a = 1e4, b = 9e3: a peak at κ ≈ 15 of width 0.008 in log κ) had a
// table that ended before the peak: every point 0, a NaN normaliser and NaN draws ("kappa must be
// finite and >= 0, got -nan" from garrt-fit), or (a = 1e3, b = 900) a prior cut off at κ = 7.4.
TEST(KappaPrior, MatchesMpmathForPeaksFarFromOneAndNarrow) {
  const struct {
    double a, b, kappa, log_g;
  } cases[] = {
#include "kappa_prior_oracle.inc"
  };
  for (const auto& c : cases) {
    const KappaPrior p(c.a, c.b);
    // a log C₄(κ) and bκ, each about aκ, cancel: their rounding is the limit (1e-4 at a = 1e6,
    // κ = 1.5e6). At a = 1e6, b = 1 (mode at κ = 4e-6) the table's lower end, κ = e^{-14}, drops
    // 3e-4 of the mass.
    const double tol = 1e-6 + 2e-16 * (c.a + c.b) * c.kappa + (c.b < 1e-3 * c.a ? 4e-4 : 0.0);
    EXPECT_NEAR(p.log_pdf(c.kappa), c.log_g, tol) << "a = " << c.a << ", b = " << c.b << ", kappa = " << c.kappa;
  }
}

// Draws from a prior whose peak is narrower than the default grid's step (a = 1e6, b = 9e5: width
// 8e-4 in log κ, the grid of −14 to 2.75 has a step of 0.002) follow its CDF, integrated here
// independently on a fine grid.
TEST(KappaPrior, DrawsFromANarrowPeakMatchItsQuantiles) {
  const KappaPrior p(1e6, 9e5);
  const int n = 200000;
  const double lo = std::log(14.5), hi = std::log(15.5), h = (hi - lo) / n;
  std::vector<double> cum(n + 1, 0.0);
  for (int i = 1; i <= n; ++i) {
    const auto f = [&](int j) { return std::exp(p.log_pdf(std::exp(lo + j * h)) + lo + j * h); };
    cum[i] = cum[i - 1] + 0.5 * h * (f(i - 1) + f(i));
  }
  EXPECT_NEAR(cum[n], 1.0, 1e-6);
  const auto quantile = [&](double u) {
    const auto i = std::lower_bound(cum.begin(), cum.end(), u * cum[n]) - cum.begin();
    return std::exp(lo + static_cast<double>(i) * h);
  };
  garrt::stats::Engine g(5);
  std::vector<double> xs(20000);
  for (double& x : xs) x = p.sample(g);
  EXPECT_TRUE(garrt::testing::matches_quantiles(xs, quantile, 20));
}

// a − b below 1e-9 max(1, a) puts the prior's mass beyond the κ ≤ 1e12 the samplers keep
// (1e-320, 1e-321: ~1e320); it is refused, and FitOptions names --kappa-prior.
TEST(KappaPrior, RefusesPriorsBeyondTheSamplersRange) {
  EXPECT_FALSE(KappaPrior::sampleable(1e-320, 1e-321));
  EXPECT_FALSE(KappaPrior::sampleable(1.0, 1.0 - 1e-10));
  EXPECT_TRUE(KappaPrior::sampleable(1e6, 999999.0));
  EXPECT_TRUE(KappaPrior::sampleable(1.0, 0.99));
  EXPECT_THROW(KappaPrior(1e-320, 1e-321), garrt::InvalidArgument);
  garrt::dpmm::FitOptions o;
  o.kappa_prior_a = 1e-320;
  o.kappa_prior_b = 1e-321;
  try {
    o.validate();
    ADD_FAILURE() << "no error";
  } catch (const garrt::InvalidArgument& e) {
    // The field, for C++ callers (it named garrt-fit's --kappa-prior; garrt-fit still does).
    EXPECT_EQ(std::string(e.what()).rfind("garrt::dpmm::FitOptions: kappa_prior: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("a = 1e-320, b = 1e-321"), std::string::npos) << e.what();
  }
  o.kappa_prior_a = 4.7;  // as given, not 4.7000000000000002
  o.kappa_prior_b = 5.0;
  try {
    o.validate();
    ADD_FAILURE() << "no error";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("got a = 4.7, b = 5"), std::string::npos) << e.what();
  }
}

// The collapsed β conditional log p(S | β) must satisfy the candidate's formula
// log p(S | β) = log p(S | β, W) + log p(W) − log p(W | S, β) for every W, computed here with the
// independent Wishart density (itself checked against scipy).
TEST(BetaConditional, SatisfiesTheCandidateFormula) {
  garrt::stats::Engine g(4);
  Eigen::Matrix3d cov_y;
  cov_y << 2.0, 0.3, 0.1, 0.3, 1.0, -0.2, 0.1, -0.2, 0.5;
  std::vector<Eigen::Matrix3d> s;
  for (int j = 0; j < 4; ++j) s.push_back(garrt::stats::Wishart<3>(6.0, cov_y.inverse() / 6.0).sample(g));
  BetaConditional bc;
  bc.k = 4;
  for (const auto& m : s) {
    bc.sum_log_det += std::log(m.determinant());
    bc.sum_s += m;
  }
  bc.d_cov_inv = 3.0 * cov_y.inverse();
  Eigen::Matrix3d w_any;
  w_any << 1.5, 0.2, 0.0, 0.2, 0.8, 0.1, 0.0, 0.1, 0.6;
  auto direct = [&](double u) {
    const double beta = 2.0 + std::exp(u);
    double v = garrt::dpmm::log_beta_prior(beta) + u;  // prior of u
    for (const auto& m : s) v += garrt::stats::Wishart<3>(beta, (beta * w_any).inverse()).log_pdf(m);
    v += garrt::stats::Wishart<3>(3.0, cov_y / 3.0).log_pdf(w_any);
    v -= garrt::stats::Wishart<3>(3.0 + 4 * beta, (bc.d_cov_inv + beta * bc.sum_s).inverse()).log_pdf(w_any);
    return v;
  };
  const double offset = bc(0.0).value - direct(0.0);
  for (double u : {-3.0, -1.0, 0.5, 2.0, 4.0}) {
    EXPECT_NEAR(bc(u).value - direct(u), offset, 1e-9 * (1 + std::fabs(direct(u)))) << u;
    const double h = 1e-5;
    EXPECT_NEAR(bc(u).slope, (bc(u + h).value - bc(u - h).value) / (2 * h), 1e-5 * (1 + std::fabs(bc(u).slope))) << u;
  }
}

// W drawn from a nearly singular scale (two poses, or collinear positions: garrt-fit failed with
// "log density at the current point is not finite" in the β | W slice step): SPD by Cholesky, but
// its 3 × 3 determinant by cofactors comes out ≤ 0 for some rotations, and is inaccurate for the
// others. BetaGivenW must use the exact log |W|.
TEST(BetaGivenW, IsExactWhereTheDeterminantOfWLosesItsDigits) {
  garrt::stats::Engine g(11);
  const double eps = 1e-9;
  const double exact = 2.0 * std::log(eps);  // log |R diag(1, ε, ε) Rᵀ|
  int nonpositive = 0;
  for (int t = 0; t < 300; ++t) {
    const Eigen::Matrix3d r = Eigen::Quaterniond(Eigen::Vector4d::NullaryExpr([&](Eigen::Index) {
                                                   return garrt::stats::standard_normal(g);
                                                 }).normalized()).toRotationMatrix();
    Eigen::Matrix3d w = r * Eigen::Vector3d(1.0, eps, eps).asDiagonal() * r.transpose();
    w = 0.5 * (w + w.transpose());
    if (w.determinant() <= 0.0) ++nonpositive;
    EXPECT_NEAR(garrt::dpmm::log_det_spd(w), exact, 1e-5) << t;
    garrt::dpmm::BetaGivenW bw;
    bw.w = w;
    bw.n = {2};
    bw.scatter = {Eigen::Matrix3d::Zero()};
    // With A = 0 and n = 2 the sum is log p(β) + u − log|βW| + log Γ₃((β + 2)/2) − log Γ₃(β/2),
    // log|βW| = 3 log β + log|W| exactly (the cofactor determinant is off by up to nats here).
    for (double u : {-3.0, 0.0, 4.94}) {
      const double beta = 2.0 + std::exp(u);
      const double want = garrt::dpmm::log_beta_prior(beta) + u - (3.0 * std::log(beta) + exact) +
                          garrt::stats::log_multivariate_gamma(3, 0.5 * (beta + 2.0)) -
                          garrt::stats::log_multivariate_gamma(3, 0.5 * beta);
      EXPECT_NEAR(bw(u), want, 1e-4) << t << " " << u;
    }
  }
  EXPECT_GT(nonpositive, 10);  // the case is exercised (about 15 % of rotations)
  EXPECT_EQ(garrt::dpmm::log_det_spd(Eigen::Matrix3d::Identity() * std::nan("")), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(garrt::dpmm::log_det_spd(-Eigen::Matrix3d::Identity()), -std::numeric_limits<double>::infinity());
}

TEST(AlphaConditional, MatchesTheFormulaAndItsDerivative) {
  const AlphaConditional ac{4, 500};
  for (double v : {-3.0, -0.5, 0.0, 1.2, 3.0}) {
    const double a = std::exp(v);
    // α^{k−3/2} e^{−1/(2α)} Γ(α)/Γ(n+α) · α (Jacobian of v = log α).
    const double want = (4 - 1.5) * v - 0.5 / a + std::lgamma(a) - std::lgamma(500 + a) + v;
    EXPECT_NEAR(ac(v).value, want, 1e-9 * std::fabs(want));
    const double h = 1e-5;
    EXPECT_NEAR(ac(v).slope, (ac(v + h).value - ac(v - h).value) / (2 * h), 1e-5 * (1 + std::fabs(ac(v).slope)));
  }
}

TEST(Hyperpriors, IntegrateToOne) {
  // p(β) on (2, ∞) and p(α) on (0, ∞), integrated on a log grid.
  double sb = 0.0, sa = 0.0;
  const int n = 400000;
  const double lo = -30.0, hi = 30.0, h = (hi - lo) / n;
  for (int i = 0; i <= n; ++i) {
    const double u = lo + i * h;
    const double c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sb += c * std::exp(garrt::dpmm::log_beta_prior(2.0 + std::exp(u)) + u);
    sa += c * std::exp(garrt::dpmm::log_alpha_prior(std::exp(u)) + u);
  }
  EXPECT_NEAR(sb * h / 3, 1.0, 1e-6);
  EXPECT_NEAR(sa * h / 3, 1.0, 1e-6);
}

TEST(LogCrp, MatchesTheSequentialChineseRestaurant) {
  // Seating 1,2,3 | 4,5 one at a time: α/α · 1/(1+α) · 2/(2+α) · α/(3+α) · 1/(4+α).
  const double a = 0.7;
  const double want = std::log(1.0 / (1 + a) * 2.0 / (2 + a) * a / (3 + a) * 1.0 / (4 + a));
  EXPECT_NEAR(garrt::dpmm::log_crp(a, std::vector<int>{3, 2}, 5), want, 1e-13);
}

}  // namespace
