#include "garrt/dpmm/data.hpp"

#include <gtest/gtest.h>

namespace {

using garrt::density::OrientationModel;
using garrt::geometry::Pose;

std::vector<Pose> poses() {
  std::vector<Pose> p;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector4d q = Eigen::Vector4d(1.0, 0.1 * i, -0.05 * i, 0.02).normalized();
    p.push_back({Eigen::Vector3d(1000.0 + i, 2000.0 - 0.5 * i * i, 3000.0 + (i % 3)), i % 2 ? Eigen::Vector4d(-q) : q});
  }
  return p;
}

TEST(FitData, CentresAndSummarises) {
  const auto d = garrt::dpmm::make_fit_data(poses(), OrientationModel::kAntipodalVmf);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& y : d.y) sum += y;
  EXPECT_LT(sum.norm(), 1e-9);
  EXPECT_NEAR(d.mean[0], 1004.5, 1e-12);
  EXPECT_EQ(d.regularisation, 0.0);
  EXPECT_LT((d.cov * d.cov_inv - Eigen::Matrix3d::Identity()).norm(), 1e-10);
  // Antipodal: m₀ ignores the alternating signs and points along the common direction.
  EXPECT_GT(std::fabs(d.m0.dot(Eigen::Vector4d(1.0, 0.45, -0.225, 0.02).normalized())), 0.99);
  EXPECT_GE(d.m0[0], 0.0);
  EXPECT_GT(d.t, 10.0);
  // The plain vMF sees the signs cancel: a tiny resultant and concentration.
  const auto v = garrt::dpmm::make_fit_data(poses(), OrientationModel::kVmf);
  EXPECT_LT(v.t, 1.0);
}

TEST(FitData, RegularisesDegenerateGeometry) {
  // One pose; identical poses; collinear positions: Σ_y singular, δI added, nothing NaN.
  const Pose p{Eigen::Vector3d(1, 2, 3), Eigen::Vector4d(1, 0, 0, 0)};
  for (const auto& set : {std::vector<Pose>{p}, std::vector<Pose>{p, p, p},
                          std::vector<Pose>{p, {Eigen::Vector3d(2, 3, 4), p.orientation}, {Eigen::Vector3d(3, 4, 5), p.orientation}}}) {
    const auto d = garrt::dpmm::make_fit_data(set, OrientationModel::kAntipodalVmf);
    EXPECT_GT(d.regularisation, 0.0);
    EXPECT_TRUE(d.cov_inv.allFinite());
    EXPECT_DOUBLE_EQ(d.t, garrt::dpmm::kMaxKappa);  // identical orientations: r̄ = 1, capped
  }
  EXPECT_THROW(garrt::dpmm::make_fit_data({}, OrientationModel::kAntipodalVmf), garrt::InvalidArgument);
}

}  // namespace
