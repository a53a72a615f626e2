#include "garrt/stats/wishart.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "stat_test_util.hpp"
#include "stats/distribution_oracle.inc"

namespace garrt::stats {
template class Wishart<3>;
template class Wishart<2>;
}  // namespace garrt::stats

namespace {

Eigen::Matrix3d scale_v() {
  Eigen::Matrix3d v;
  v << 1.0, 0.2, 0.1, 0.2, 2.0, -0.3, 0.1, -0.3, 0.7;
  return v;
}

TEST(Wishart, LogPdfMatchesScipy) {
  Eigen::Matrix3d x;
  x << 3.0, 0.5, 0.2, 0.5, 4.0, -1.0, 0.2, -1.0, 2.5;
  for (const auto& r : kWishartOracle) {
    EXPECT_NEAR(garrt::stats::Wishart<3>(r[0], scale_v()).log_pdf(x), r[1], 1e-12 * std::fabs(r[1])) << r[0];
  }
}

TEST(Wishart, SampleMomentsMatch) {
  // E X = kV, Var X_ij = k (V_ij² + V_ii V_jj); tested at a small dof (k = 3.5 ≈ D) and a large one.
  std::uint64_t seed = 200;
  for (double k : {3.5, 20.0}) {
    const Eigen::Matrix3d v = scale_v();
    const garrt::stats::Wishart<3> w(k, v);
    garrt::stats::Engine g(seed++);
    const int n = 100000;
    std::vector<Eigen::Matrix3d> xs(n);
    for (auto& x : xs) {
      x = w.sample(g);
      ASSERT_LT((x - x.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j <= i; ++j) {
        std::vector<double> e(n);
        for (int s = 0; s < n; ++s) e[s] = xs[s](i, j);
        const double sd = std::sqrt(k * (v(i, j) * v(i, j) + v(i, i) * v(j, j)));
        EXPECT_TRUE(garrt::testing::mean_matches(e, k * v(i, j), sd)) << "k=" << k << " (" << i << "," << j << ")";
      }
    }
    // aᵀXa / aᵀVa ~ χ²(k) for any fixed a.
    const Eigen::Vector3d a(1.0, -1.0, 2.0);
    std::vector<double> q(n);
    for (int s = 0; s < n; ++s) q[s] = a.dot(xs[s] * a) / a.dot(v * a);
    EXPECT_TRUE(garrt::testing::matches_quantiles(q, [&](double p) {
      return boost::math::quantile(boost::math::chi_squared(k), p);
    })) << k;
  }
}

TEST(Wishart, RejectsBadParameters) {
  EXPECT_THROW(garrt::stats::Wishart<3>(2.0, Eigen::Matrix3d::Identity()), garrt::InvalidArgument);
  EXPECT_THROW(garrt::stats::Wishart<3>(5.0, -Eigen::Matrix3d::Identity()), garrt::InvalidArgument);
  EXPECT_EQ(garrt::stats::Wishart<3>(5.0, Eigen::Matrix3d::Identity()).log_pdf(-Eigen::Matrix3d::Identity()),
            -std::numeric_limits<double>::infinity());
}

}  // namespace
