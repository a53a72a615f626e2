#include "garrt/dpmm/data.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "garrt/dpmm/state.hpp"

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
  // δ = 1e-6 tr Σ_y / 3, relative to the data's own scale in any units (it was 1e-6 · max(tr Σ_y / 3, 1));
  // 1e-6 data units² only when every position is the same.
  for (double scale : {1.0, 1e-5, 1e-12, 1e5}) {
    std::vector<Pose> line;
    for (int i = 0; i < 5; ++i) line.push_back({scale * Eigen::Vector3d(i, 2 * i, 0.5 * i), p.orientation});
    const auto d = garrt::dpmm::make_fit_data(line, OrientationModel::kAntipodalVmf);
    const double tr = 2.0 * (1 + 4 + 0.25) * scale * scale;  // variance of 0..4 is 2
    EXPECT_NEAR(d.regularisation, 1e-6 * tr / 3.0, 1e-12 * tr) << scale;
    EXPECT_NEAR(d.robust_scale, std::pow(1.4826 * 2 * scale, 2), 1e-12 * tr) << scale;  // MAD of 2·(0..4) is 2
  }
  EXPECT_EQ(garrt::dpmm::make_fit_data({p, p, p}, OrientationModel::kAntipodalVmf).regularisation, 1e-6);
}

}  // namespace

// A precision that is SPD in exact arithmetic but fails Cholesky in floating point (what a Wishart
// draw from a nearly singular scale gives: the points of a component on one line) is made definite
// by the smallest ridge; a definite one is untouched, a non-finite one refused.
TEST(ClusterParams, RefreshDefiniteMakesANumericallyIndefinitePrecisionDefinite) {
  garrt::dpmm::ClusterParams p;
  const Eigen::Vector3d v = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  Eigen::Matrix3d s = 1e12 * v * v.transpose();  // rank one: positive semi-definite
  s(1, 1) -= 1e-3;                               // just below: not factorisable as given
  p.precision = s;
  ASSERT_NE(Eigen::LLT<Eigen::Matrix3d>(s).info(), Eigen::Success);
  EXPECT_FALSE(p.refresh());  // proposals keep refusing it (their moves are rejected), as before
  ASSERT_TRUE(p.refresh_definite());
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(p.precision).info(), Eigen::Success);
  const double ridge = (p.precision - 0.5 * (s + s.transpose()))(0, 0);
  EXPECT_GT(ridge, 0.0);
  EXPECT_LE(ridge, 1e-4 * s.diagonal().sum() / 3.0);
  EXPECT_NEAR((p.precision - s).cwiseAbs().maxCoeff(), ridge, 1e-3 + 1e-9 * ridge);
  EXPECT_TRUE(std::isfinite(p.log_norm_pos));

  garrt::dpmm::ClusterParams q;
  q.precision = Eigen::Matrix3d::Identity() * 4.0;
  ASSERT_TRUE(q.refresh_definite());
  EXPECT_EQ(q.precision, Eigen::Matrix3d::Identity() * 4.0);  // definite: untouched
  q.precision(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(q.refresh_definite());
  q.precision = -Eigen::Matrix3d::Identity();  // truly indefinite, not rounding: refused
  EXPECT_FALSE(q.refresh_definite());
}
