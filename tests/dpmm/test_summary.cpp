#include "garrt/dpmm/summary.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

namespace {

using garrt::density::OrientationModel;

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

}  // namespace
