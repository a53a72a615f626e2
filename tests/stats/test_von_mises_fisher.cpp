#include "garrt/stats/von_mises_fisher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "stat_test_util.hpp"
#include "stats/distribution_oracle.inc"

namespace garrt::stats {
template class VonMisesFisher<3>;  // every member compiles
template class VonMisesFisher<4>;
template class VonMisesFisher<6>;
template class AntipodalVonMisesFisher<4>;
}  // namespace garrt::stats

namespace {

using garrt::stats::AntipodalVonMisesFisher;
using garrt::stats::Engine;
using garrt::stats::VonMisesFisher;

template <class V>
double angle_between(const V& a, const V& b) {
  return 2.0 * std::atan2((a - b).norm(), (a + b).norm());
}

template <int P>
Eigen::Matrix<double, P, 1> some_mean(bool negative_first) {
  Eigen::Matrix<double, P, 1> m;
  for (int i = 0; i < P; ++i) m[i] = 0.3 + 0.2 * i;
  if (negative_first) m[0] = -m[0];
  return m.normalized();
}

// The mean resultant length μᵀx of n draws has mean A_P(κ) and variance 1 − (P−1)A/κ − A².
template <int P>
void check_mean_resultant_length(double kappa, bool negative_first, std::uint64_t seed) {
  const VonMisesFisher<P> vmf(some_mean<P>(negative_first), kappa);
  Engine g(seed);
  const int n = 200000;
  std::vector<double> t(n);
  Eigen::Matrix<double, P, 1> sum = Eigen::Matrix<double, P, 1>::Zero();
  for (int i = 0; i < n; ++i) {
    const auto x = vmf.sample(g);
    ASSERT_NEAR(x.norm(), 1.0, 1e-12);
    t[i] = vmf.mean().dot(x);
    sum += x;
  }
  const double a = garrt::stats::mean_resultant_length(P, kappa);
  const double var = std::max(1.0 - (P - 1) * a / kappa - a * a, 0.0);
  // For κ = 1e4 the variance 1 − (P−1)A/κ − A² ≈ (P−1)/(2κ²) cancels in double; use the series.
  const double var_used = kappa > 1e3 ? 0.5 * (P - 1) / (kappa * kappa) : var;
  EXPECT_TRUE(garrt::testing::mean_matches(t, a, std::sqrt(var_used))) << "P=" << P << " kappa=" << kappa;
  // The tangent part is uniform: E[x] = A μ exactly, so the component of the sample mean
  // orthogonal to μ has variance (1 − E t²)/(P−1) per direction, summed over P−1 directions.
  const Eigen::Matrix<double, P, 1> mean = sum / n;
  const Eigen::Matrix<double, P, 1> ortho = mean - vmf.mean().dot(mean) * vmf.mean();
  const double e_t2 = var_used + a * a;
  EXPECT_LE(ortho.norm(), garrt::testing::kZ * std::sqrt((1.0 - e_t2) / n) + 1e-15) << "P=" << P << " kappa=" << kappa;
}

TEST(VonMisesFisher, MeanResultantLengthP3) {
  std::uint64_t seed = 10;
  for (double k : {0.01, 1.0, 50.0, 200.0, 1e4}) {
    check_mean_resultant_length<3>(k, (seed % 2) == 0, seed);
    ++seed;
  }
}

TEST(VonMisesFisher, MeanResultantLengthP4) {
  std::uint64_t seed = 20;
  for (double k : {0.01, 1.0, 50.0, 200.0, 1e4}) {
    check_mean_resultant_length<4>(k, (seed % 2) == 0, seed);
    ++seed;
  }
}

TEST(VonMisesFisher, MeanResultantLengthGenericP) {
  check_mean_resultant_length<6>(5.0, false, 30);
  check_mean_resultant_length<6>(300.0, true, 31);
}

// The angle from the mean against the quantiles computed by angle_quantile: a chi-square on
// 20 equiprobable bins checks the whole radial law of the sampler and the quadrature at once.
template <int P>
void check_angle_distribution(double kappa, std::uint64_t seed) {
  const VonMisesFisher<P> vmf(some_mean<P>(false), kappa);
  Engine g(seed);
  std::vector<double> angles(100000);
  for (double& a : angles) a = angle_between(vmf.mean(), vmf.sample(g));
  EXPECT_TRUE(garrt::testing::matches_quantiles(angles, [&](double p) { return vmf.angle_quantile(p); }))
      << "P=" << P << " kappa=" << kappa;
}

TEST(VonMisesFisher, AngleDistributionMatchesQuantiles) {
  check_angle_distribution<4>(1.0, 40);
  check_angle_distribution<4>(200.0, 41);
  check_angle_distribution<4>(1e6, 42);
  check_angle_distribution<3>(50.0, 43);
}

TEST(VonMisesFisher, AngleQuantileClosedFormOnTheSphere) {
  // On S², P(μᵀx ≥ c) = (1 − e^{−κ(1−c)}) / (1 − e^{−2κ}).
  for (double kappa : {0.5, 10.0, 200.0, 1e5}) {
    const VonMisesFisher<3> vmf(Eigen::Vector3d(0, 0, 1), kappa);
    for (double p : {0.1, 0.5, 0.997}) {
      const double c = 1.0 + std::log1p(p * std::expm1(-2.0 * kappa)) / kappa;
      const double want = 2.0 * std::asin(std::sqrt(0.5 * (1.0 - c)));
      EXPECT_NEAR(vmf.angle_quantile(p), want, 1e-9 * want) << kappa << " " << p;
    }
  }
}

TEST(VonMisesFisher, AngleQuantileMatchesScipy) {
  for (const auto& r : kVmfAngleQuantileOracle) {
    const Eigen::Vector4d m(0.5, -0.5, 0.5, 0.5);
    const double got = r[2] != 0.0 ? AntipodalVonMisesFisher<4>(m, r[0]).angle_quantile(r[1])
                                   : VonMisesFisher<4>(m, r[0]).angle_quantile(r[1]);
    EXPECT_NEAR(got, r[3], 1e-9 * r[3]) << "kappa=" << r[0] << " p=" << r[1] << " folded=" << r[2];
  }
}

TEST(VonMisesFisher, DensityIntegratesToOne) {
  // ∫_{S²} f = ∫_0^π C_3(κ) e^{κ cos θ} 2π sin θ dθ; Simpson on a fine grid.
  for (double kappa : {0.0, 0.01, 1.0, 50.0, 200.0}) {
    const VonMisesFisher<3> vmf(Eigen::Vector3d(1, 0, 0), kappa);
    const int n = 20000;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double t = M_PI * i / n;
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      s += w * std::exp(vmf.log_pdf(Eigen::Vector3d(std::cos(t), std::sin(t), 0.0))) * 2 * M_PI * std::sin(t);
    }
    EXPECT_NEAR(s * M_PI / n / 3.0, 1.0, 1e-8) << kappa;
  }
}

TEST(VonMisesFisher, LogPdfValues) {
  const Eigen::Vector4d mu(0.5, 0.5, 0.5, 0.5);
  const VonMisesFisher<4> vmf(2.0 * mu, 200.0);  // the mean is normalised
  EXPECT_NEAR(vmf.mean().norm(), 1.0, 1e-15);
  EXPECT_NEAR(vmf.log_pdf(mu), garrt::stats::log_vmf_normalizer(4, 200.0) + 200.0, 1e-14);
  EXPECT_DOUBLE_EQ(vmf.log_kernel(Eigen::Vector4d(1, 0, 0, 0)), 100.0);
}

// Against mpmath (tests/oracle/make_vmf_density_oracle.py): log C_p(κ) + κ cos a and log C_p(κ) +
// log cosh(κ cos a) for κ up to 1e300 and points from 1e-12 rad off the mean to its antipode. Until
// 2026-12-25 log C_p(κ) + κ μᵀx lost every digit from κ ≈ 1e16 on (at κ = 1e18, at the mean: 0
// instead of 62.2), and 1 − μᵀx every digit within ~1e-8 rad of the mean.
TEST(VonMisesFisher, LogPdfMatchesMpmathAtAnyConcentration) {
  struct Row {
    int p;
    double kappa, x0, x1, log_vmf, log_antipodal;
  };
  const std::vector<Row> rows = {
#include "stats/vmf_density_oracle.inc"
  };
  ASSERT_GE(rows.size(), 200u);
  for (const Row& r : rows) {
    const double tol_vmf = 4e-15 * std::max(1.0, std::fabs(r.log_vmf));
    const double tol_anti = 4e-15 * std::max(1.0, std::fabs(r.log_antipodal));
    if (r.p == 3) {
      const Eigen::Vector3d x(r.x0, r.x1, 0.0);
      EXPECT_NEAR(VonMisesFisher<3>(Eigen::Vector3d::UnitX(), r.kappa).log_pdf(x), r.log_vmf, tol_vmf) << r.kappa << " " << r.x1;
      EXPECT_NEAR(AntipodalVonMisesFisher<3>(Eigen::Vector3d::UnitX(), r.kappa).log_pdf(x), r.log_antipodal, tol_anti)
          << r.kappa << " " << r.x1;
    } else {
      const Eigen::Vector4d x(r.x0, r.x1, 0.0, 0.0);
      EXPECT_NEAR(VonMisesFisher<4>(Eigen::Vector4d::UnitX(), r.kappa).log_pdf(x), r.log_vmf, tol_vmf) << r.kappa << " " << r.x1;
      EXPECT_NEAR(AntipodalVonMisesFisher<4>(Eigen::Vector4d::UnitX(), r.kappa).log_pdf(x), r.log_antipodal, tol_anti)
          << r.kappa << " " << r.x1;
    }
  }
}

// x = 0 has the density of a point orthogonal to the mean (κ μᵀ0 = 0); NaN stays NaN.
TEST(VonMisesFisher, LogPdfOfZeroAndNanVectors) {
  const VonMisesFisher<4> v(Eigen::Vector4d::UnitX(), 50.0);
  EXPECT_NEAR(v.log_pdf(Eigen::Vector4d::Zero()), garrt::stats::log_vmf_normalizer(4, 50.0), 1e-13);
  EXPECT_TRUE(std::isnan(v.log_pdf(Eigen::Vector4d(std::nan(""), 0, 0, 0))));
  EXPECT_TRUE(std::isnan(v.log_pdf_antipodal(Eigen::Vector4d(0, std::nan(""), 0, 0))));
}

TEST(VonMisesFisher, RejectsBadParameters) {
  EXPECT_THROW(VonMisesFisher<4>(Eigen::Vector4d::Zero(), 1.0), garrt::InvalidArgument);
  EXPECT_THROW(VonMisesFisher<4>(Eigen::Vector4d(1, 0, 0, 0), -1.0), garrt::InvalidArgument);
  EXPECT_THROW(VonMisesFisher<4>(Eigen::Vector4d(1, 0, 0, 0), std::nan("")), garrt::InvalidArgument);
  EXPECT_THROW(VonMisesFisher<4>(Eigen::Vector4d(std::nan(""), 0, 0, 0), 1.0), garrt::InvalidArgument);
}

TEST(AntipodalVonMisesFisher, DensityIsTheSymmetricMixture) {
  const Eigen::Vector4d m = Eigen::Vector4d(0.1, -0.7, 0.7, 0.1).normalized();
  for (double kappa : {0.0, 0.5, 50.0, 1e4}) {
    const AntipodalVonMisesFisher<4> f(m, kappa);
    const VonMisesFisher<4> plus(m, kappa), minus(-m, kappa);
    for (const Eigen::Vector4d& x : {m, Eigen::Vector4d(Eigen::Vector4d(1, 2, 3, 4).normalized()), Eigen::Vector4d(-m)}) {
      const double want = garrt::stats::log_add_exp(plus.log_pdf(x), minus.log_pdf(x)) - std::log(2.0);
      EXPECT_NEAR(f.log_pdf(x), want, 1e-12 * (1.0 + std::fabs(want))) << kappa;
      EXPECT_DOUBLE_EQ(f.log_pdf(x), f.log_pdf(-x));
    }
  }
  // The mean is reported with a non-negative first coordinate.
  EXPECT_GT(AntipodalVonMisesFisher<4>(Eigen::Vector4d(-1, 0.2, 0, 0), 5.0).mean()[0], 0.0);
}

TEST(AntipodalVonMisesFisher, SamplesBothSignsEqually) {
  const AntipodalVonMisesFisher<4> f(Eigen::Vector4d(0, 1, 0, 0), 200.0);
  Engine g(50);
  const int n = 100000;
  std::vector<double> positive(n);
  std::vector<double> folded(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d x = f.sample(g);
    positive[i] = f.mean().dot(x) > 0 ? 1.0 : 0.0;
    folded[i] = std::acos(std::min(1.0, std::fabs(f.mean().dot(x))));
  }
  EXPECT_TRUE(garrt::testing::mean_matches(positive, 0.5, 0.5));
  EXPECT_TRUE(garrt::testing::matches_quantiles(folded, [&](double p) { return f.angle_quantile(p); }));
}

TEST(AntipodalVonMisesFisher, FoldedQuantileAtSmallKappa) {
  // κ = 0: |μᵀx| on S³ has P(acos|t| ≤ θ) = (2θ − sin 2θ)/π on [0, π/2]: the median solves 2θ − sin 2θ = π/2.
  const AntipodalVonMisesFisher<4> f(Eigen::Vector4d(1, 0, 0, 0), 0.0);
  const double q = f.angle_quantile(0.5);
  EXPECT_NEAR((2 * q - std::sin(2 * q)) / M_PI, 0.5, 1e-10);
}

}  // namespace
