#include "garrt/dpmm/summary.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

namespace {

using garrt::density::OrientationModel;

std::vector<char> keep(std::vector<int> counts, std::optional<double> w) {
  return garrt::dpmm::kept_components(counts, w);
}

TEST(KeptComponents, AutoDropsTheLightestUpToFivePercentOfThePoints) {
  // 86 points: 1 + 2 = 3 ≤ 4.3 are dropped; adding the 3 would make 6 > 4.3. 2 is not under half
  // the 3 kept, but it has fewer than 13 points: such micro-components go whatever their neighbours.
  EXPECT_EQ(keep({50, 3, 30, 1, 2}, std::nullopt), (std::vector<char>{1, 1, 1, 0, 0}));
  // 90 points: 1 and 2 (3 ≤ 4.5) go: 2 is under half the lightest kept, 7.
  EXPECT_EQ(keep({50, 30, 1, 2, 7}, std::nullopt), (std::vector<char>{1, 1, 0, 0, 1}));
  // 27 equal families of 37 points (a rich grasp map; 30 equal clusters, bench/fit_hostile.py):
  // none is dropped although one would fit in the 5 % (37 ≤ 49.95) — it is as large as the others.
  const std::vector<char> k27 = keep(std::vector<int>(27, 37), std::nullopt);
  EXPECT_EQ(std::count(k27.begin(), k27.end(), 1), 27);
  // Only those under half the size-biased mean size Σn²/Σn go: 25 families of 40, one of 30 and
  // one of 8 (1,038 points; 5 % is 51.9, which 8 + 30 fit in; half the mean is 19.7): the 8 only.
  std::vector<int> mixed(25, 40);
  mixed.push_back(30);
  mixed.push_back(8);
  std::vector<char> expect(27, 1);
  expect.back() = 0;
  EXPECT_EQ(keep(mixed, std::nullopt), expect);
  // The mug's standard map (garrt-fit seed 1, sizes rounded to 1,725 grasps): five families of 274–299
  // grasps and three rim families of 86, 91 and 95. The rim families are under half the size-biased
  // mean (129.7) and the 86 fits in the 5 % (86.25): the rules before the gap dropped one rim family of three.
  EXPECT_EQ(keep({299, 297, 295, 288, 274, 95, 91, 86}, std::nullopt), std::vector<char>(8, 1));
  // Also beside one dominant component (the size-biased mean near n, 1,279: a rule relative to it
  // took the 86 for a micro-component), and three alike of 33–34 beside three of 100.
  EXPECT_EQ(keep({1500, 95, 91, 86}, std::nullopt), std::vector<char>(4, 1));
  EXPECT_EQ(keep({600, 100, 100, 100, 33, 34, 33}, std::nullopt), std::vector<char>(7, 1));
  // Within the 5 %: 10 families of 37 and 3 of 16 (418 points, 5 % is 20.9): one 16 would fit, but
  // it is as large as the others, kept: none is dropped. With three of 2 and one of 10 (386 points,
  // 5 % is 19.3, half the mean 17.9) all four go: each has fewer than 13 points.
  EXPECT_EQ(keep({37, 37, 37, 37, 37, 37, 37, 37, 37, 37, 16, 16, 16}, std::nullopt), std::vector<char>(13, 1));
  EXPECT_EQ(keep({37, 37, 37, 37, 37, 37, 37, 37, 37, 37, 10, 2, 2, 2}, std::nullopt),
            (std::vector<char>{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0}));
  // Alike micro-components beyond the 5 %: as many as fit go (the later first): 3 of 2 in 106
  // points, two; 51 of 2 beside 1,000 and 900 (5 % = 100.1), fifty — the gap alone kept all.
  EXPECT_EQ(keep({100, 2, 2, 2}, std::nullopt), (std::vector<char>{1, 1, 0, 0}));
  std::vector<int> micro = {1000, 900};
  micro.resize(53, 2);
  const std::vector<char> km = keep(micro, std::nullopt);
  EXPECT_EQ(std::count(km.begin(), km.end(), 1), 3);
  EXPECT_EQ(km[2], 1);  // of equal sizes the later go first
  EXPECT_EQ(keep({1000, 900, 2, 2, 2}, std::nullopt), (std::vector<char>{1, 1, 0, 0, 0}));
  // A fixed 0.05 drops every family under 5 %, keeping only the largest (the first of equals).
  const std::vector<char> f27 = keep(std::vector<int>(27, 37), 0.05);
  EXPECT_EQ(std::count(f27.begin(), f27.end(), 1), 1);
  EXPECT_EQ(f27.front(), 1);
  EXPECT_EQ(keep({50, 3, 30, 1, 2}, 0.05), (std::vector<char>{1, 0, 1, 0, 0}));
  // Empty components are dropped; one component is kept whatever its rule.
  EXPECT_EQ(keep({0, 10, 0}, std::nullopt), (std::vector<char>{0, 1, 0}));
  EXPECT_EQ(keep({0, 100, 1}, std::nullopt), (std::vector<char>{0, 1, 0}));  // an empty one does not stop the drops
  EXPECT_EQ(keep({7}, 0.99), (std::vector<char>{1}));
  EXPECT_EQ(keep({3, 4}, 0.9), (std::vector<char>{0, 1}));  // none reaches w: the largest is kept
  EXPECT_TRUE(keep({}, std::nullopt).empty());
}

TEST(BinderLoss, PicksThePartitionClosestToTheConsensus) {
  // Six points; the sampled partitions mostly say {0,1,2}{3,4,5}: that one must win over the
  // merged and the shattered alternatives.
  const std::vector<std::int32_t> good = {0, 0, 0, 1, 1, 1}, merged = {0, 0, 0, 0, 0, 0}, odd = {0, 0, 1, 1, 2, 2};
  const std::vector<std::vector<std::int32_t>> parts = {merged, good, good, odd, good, {5, 5, 5, 7, 7, 7}};
  const std::size_t best = garrt::dpmm::least_binder_loss(parts, 6);
  EXPECT_TRUE(best == 1 || best == 2 || best == 4 || best == 5);
}

garrt::dpmm::FitData two_groups() {
  std::vector<garrt::geometry::Pose> p;
  for (int i = 0; i < 40; ++i) {
    const double s = (i % 5) * 0.1;
    const bool first = i < 30;
    const Eigen::Vector4d q = first ? Eigen::Vector4d(1, 0.05 * s, 0, 0).normalized() : Eigen::Vector4d(0, 1, 0.1 * s, 0).normalized();
    p.push_back({Eigen::Vector3d(first ? s : 10 + s, s * s, -s), i % 2 ? Eigen::Vector4d(-q) : q});
  }
  return garrt::dpmm::make_fit_data(p, OrientationModel::kAntipodalVmf);
}

TEST(Refit, GivesMaximumLikelihoodComponents) {
  const auto d = two_groups();
  std::vector<int> labels(40);
  for (int i = 0; i < 40; ++i) labels[i] = i < 30 ? 1 : 0;
  const auto s = garrt::dpmm::refit_partition(labels, d, OrientationModel::kAntipodalVmf, 0.05, "cm");
  ASSERT_EQ(s.mixture.size(), 2u);
  EXPECT_DOUBLE_EQ(s.mixture.component(0).weight(), 0.75);  // the larger first
  EXPECT_EQ(s.labels[0], 0);
  EXPECT_EQ(s.labels[35], 1);
  // Mean of the first group: x = mean of s over i%5 → 0.2.
  EXPECT_NEAR(s.mixture.component(0).position().mean()[0], 0.2, 1e-12);
  // Orientation: the alternating signs do not matter under the antipodal model.
  EXPECT_GT(std::fabs(s.mixture.component(0).orientation().mean()[0]), 0.99);
  EXPECT_GT(s.mixture.component(1).orientation().mean()[1], 0.99);
  // min_weight drops the small group; labels of its points become −1.
  const auto t = garrt::dpmm::refit_partition(labels, d, OrientationModel::kAntipodalVmf, 0.3, "cm");
  EXPECT_EQ(t.mixture.size(), 1u);
  EXPECT_EQ(t.dropped, 1);
  EXPECT_EQ(t.labels[35], -1);
}

// Samples of the antipodal vMF and their ML κ and m by scipy.optimize on the log-likelihood of
// C₄(κ) cosh(κ mᵀq) (tests/oracle/make_antipodal_kappa_oracle.py).
struct AntipodalOracle {
  double true_kappa, kappa;
  double m[4];
  std::vector<double> q;
};
const AntipodalOracle kAntipodalOracle[] = {
#include "antipodal_kappa_oracle.inc"
};

garrt::dpmm::Summarised refit_one(const std::vector<Eigen::Vector4d>& q) {
  std::vector<garrt::geometry::Pose> p;
  for (std::size_t i = 0; i < q.size(); ++i) p.push_back({Eigen::Vector3d(0.1 * i, std::sin(i), std::cos(3.0 * i)), q[i]});
  const auto d = garrt::dpmm::make_fit_data(p, OrientationModel::kAntipodalVmf);
  return garrt::dpmm::refit_partition(std::vector<int>(q.size(), 0), d, OrientationModel::kAntipodalVmf, 0.0, "cm");
}

TEST(Refit, KappaIsTheAntipodalMaximumLikelihood) {
  for (const auto& o : kAntipodalOracle) {
    std::vector<Eigen::Vector4d> q;
    for (std::size_t i = 0; i + 3 < o.q.size(); i += 4) q.emplace_back(o.q[i], o.q[i + 1], o.q[i + 2], o.q[i + 3]);
    const auto s = refit_one(q);
    ASSERT_EQ(s.mixture.size(), 1u);
    const auto& c = s.mixture.component(0);
    EXPECT_NEAR(c.kappa(), o.kappa, 1e-9 * o.kappa) << "true kappa " << o.true_kappa;
    const Eigen::Vector4d m(o.m[0], o.m[1], o.m[2], o.m[3]);
    EXPECT_NEAR(std::fabs(c.orientation().mean().dot(m)), 1.0, 1e-12) << "true kappa " << o.true_kappa;
    // Concentrated (every tanh(κ tᵢ) = 1 in double): exactly the plain estimator A₄⁻¹(r̄).
    if (o.true_kappa >= 200.0) {
      std::vector<double> t;
      double rbar = 0.0;
      for (const auto& x : q) t.push_back(std::fabs(m.dot(x)));
      for (double ti : t) rbar += ti / static_cast<double>(t.size());
      EXPECT_EQ(garrt::dpmm::antipodal_ml_kappa(t, rbar), garrt::dpmm::ml_kappa(rbar));
    }
  }
  // ±e₁ … ±e₄: Σ qqᵀ ∝ I, mean t² = 1/4 and the likelihood falls from κ = 0 on: κ = 0 exactly.
  std::vector<Eigen::Vector4d> axes;
  for (int a = 0; a < 4; ++a)
    for (double sign : {1.0, -1.0}) axes.push_back(sign * Eigen::Vector4d::Unit(a));
  EXPECT_EQ(refit_one(axes).mixture.component(0).kappa(), 0.0);
  // Identical orientations: r̄ = 1, capped as before.
  EXPECT_EQ(refit_one(std::vector<Eigen::Vector4d>(5, Eigen::Vector4d(0, 1, 0, 0))).mixture.component(0).kappa(),
            garrt::dpmm::kMaxKappa);
}

TEST(Refit, AFarOutlierLeavesTheOtherComponentsCovariancesAlone) {
  // Three anisotropic clusters of 100 (standard deviations 0.65–2) and, in the second set, one pose at
  // 999999 in every coordinate, its own component: it inflates tr Σ_y by 10⁹, which used to floor
  // every covariance's eigenvalues at 3.3 (1e-9 tr Σ_y / 3).
  std::mt19937 g(7);
  std::normal_distribution<double> z;
  const Eigen::Vector3d sd[3] = {{0.65, 1.2, 2.0}, {1.5, 0.8, 0.7}, {2.0, 2.0, 0.9}};
  std::vector<garrt::geometry::Pose> p;
  std::vector<int> labels;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector3d y = Eigen::Vector3d(20.0 * j, 0, 0) + Eigen::Vector3d(z(g), z(g), z(g)).cwiseProduct(sd[j]);
      p.push_back({y, Eigen::Vector4d(1, 0, 0, 0)});
      labels.push_back(j);
    }
  const auto clean_data = garrt::dpmm::make_fit_data(p, OrientationModel::kAntipodalVmf);
  const auto clean = garrt::dpmm::refit_partition(labels, clean_data, OrientationModel::kAntipodalVmf, 0.0, "cm");
  p.push_back({Eigen::Vector3d::Constant(999999.0), Eigen::Vector4d(1, 0, 0, 0)});
  labels.push_back(3);
  const auto d = garrt::dpmm::make_fit_data(p, OrientationModel::kAntipodalVmf);
  EXPECT_NEAR(d.robust_scale, clean_data.robust_scale, 0.05 * clean_data.robust_scale);  // the MAD ignores it
  const auto out = garrt::dpmm::refit_partition(labels, d, OrientationModel::kAntipodalVmf, 0.0, "cm");
  ASSERT_EQ(out.mixture.size(), 4u);
  for (std::size_t j = 0; j < 3; ++j) {
    const Eigen::Matrix3d a = clean.mixture.component(j).position().covariance();
    const Eigen::Matrix3d b = out.mixture.component(j).position().covariance();
    EXPECT_LT((a - b).norm(), 1e-9 * a.norm()) << j;
  }
  // The outlier's own component (one point, no scatter) gets the robust data-scale floor.
  const Eigen::Matrix3d single = out.mixture.component(3).position().covariance();
  EXPECT_NEAR(single(0, 0), 1e-9 * d.robust_scale, 1e-12 * d.robust_scale);
}

}  // namespace
