#include "garrt/grasp/gr_rrt_goal_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"
#include "stat_test_util.hpp"

namespace {

using garrt::geometry::Pose;
using garrt::grasp::GrRrtGoalModel;
using Features = Eigen::Matrix<double, 6, 1>;

Features features(double x, double y, double z, double yaw, double pitch, double roll) {
  return (Features() << x, y, z, yaw, pitch, roll).finished();
}

/// Poses around `centre`: position noise σ_p per axis, then a rotation by a rotation vector
/// drawn from N(0, σ_r² I) (body frame).
std::vector<Pose> around(const Features& centre, int n, double sigma_p, double sigma_r, garrt::stats::Engine& g) {
  const Pose c = garrt::grasp::gr_rrt_pose(centre);
  std::vector<Pose> out;
  for (int i = 0; i < n; ++i) {
    Pose p = c;
    for (int k = 0; k < 3; ++k) p.position[k] += sigma_p * garrt::stats::standard_normal(g);
    Eigen::Vector3d v;  // rotation vector ~ N(0, σ_r² I): near Gaussian angles for small σ_r
    garrt::stats::standard_normals(g, v, 3);
    v *= sigma_r;
    p.orientation = garrt::geometry::multiply(c.orientation, garrt::geometry::from_axis_angle(v, v.norm()));
    out.push_back(p);
  }
  return out;
}

TEST(GrRrtFeatures, RoundTripAndConvention) {
  auto g = garrt::stats::make_engine(1);
  for (int i = 0; i < 1000; ++i) {
    Pose p;
    for (int k = 0; k < 3; ++k) p.position[k] = garrt::stats::uniform(g, -10, 10);
    garrt::stats::standard_normals(g, p.orientation, 4);
    p.orientation.normalize();
    const Features f = garrt::grasp::gr_rrt_features(p);
    EXPECT_GT(f[3], -M_PI - 1e-15);
    EXPECT_LE(f[3], M_PI);
    EXPECT_LE(std::abs(f[4]), M_PI / 2);
    const Pose back = garrt::grasp::gr_rrt_pose(f);
    EXPECT_EQ(back.position, p.position);
    EXPECT_LT(garrt::geometry::rotation_angle(back.orientation, p.orientation), 1e-7);
    EXPECT_GE(back.orientation[0], 0.0);
    // −q is the same rotation: the same angles.
    Pose flipped = p;
    flipped.orientation = -p.orientation;
    EXPECT_LT((garrt::grasp::gr_rrt_features(flipped) - f).norm(), 1e-12);
  }
  // Intrinsic Z-Y'-X'': R = Rz(yaw) Ry(pitch) Rx(roll).
  const double yaw = 0.7, pitch = -0.3, roll = 1.1;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Features f = garrt::grasp::gr_rrt_features(Pose{Eigen::Vector3d(1, 2, 3), garrt::geometry::from_rotation_matrix(r)});
  EXPECT_NEAR(f[3], yaw, 1e-12);
  EXPECT_NEAR(f[4], pitch, 1e-12);
  EXPECT_NEAR(f[5], roll, 1e-12);
}

TEST(GrRrtGoalModel, FitRecoversTwoGraspClusters) {
  auto g = garrt::stats::make_engine(2);
  const Features a = features(0.0, 0.0, 10.0, 0.5, 0.2, -0.3);
  const Features b = features(8.0, -5.0, 3.0, -1.0, -0.4, 1.2);
  std::vector<Pose> poses = around(a, 700, 0.5, 0.05, g);
  const std::vector<Pose> pb = around(b, 300, 0.3, 0.03, g);
  poses.insert(poses.end(), pb.begin(), pb.end());
  garrt::density::GmmEmOptions o;
  o.max_components = 4;
  const GrRrtGoalModel model = GrRrtGoalModel::fit(poses, o);
  ASSERT_EQ(model.gmm().components(), 2);
  ASSERT_EQ(model.gmm().bic_by_k.size(), 4u);
  const std::size_t ia = (model.gmm().means[0].head<3>() - a.head<3>()).norm() < 1.0 ? 0 : 1;
  const std::size_t ib = 1 - ia;
  // Weight: binomial standard error √(0.21/1000) ≈ 0.0145.
  EXPECT_NEAR(model.gmm().weights[ia], 0.7, 5 * 0.0145);
  // Means: standard errors ≈ 0.5/√700 (position) and ≈ 0.05/√700 rad; 5 of them, plus a margin.
  EXPECT_LT((model.gmm().means[ia].head<3>() - a.head<3>()).norm(), 0.15);
  EXPECT_LT((model.gmm().means[ib].head<3>() - b.head<3>()).norm(), 0.15);
  EXPECT_LT((model.gmm().means[ia].tail<3>() - a.tail<3>()).norm(), 0.02);
  EXPECT_LT((model.gmm().means[ib].tail<3>() - b.tail<3>()).norm(), 0.02);
  // Position spread: σ² = 0.25 on the diagonal (±5·√(2/700)·0.25 relative).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(model.gmm().covariances[ia](k, k), 0.25, 5 * 0.25 * std::sqrt(2.0 / 700));
}

TEST(GrRrtGoalModel, SamplesStayInTheThreeSigmaBox) {
  auto g = garrt::stats::make_engine(3);
  std::vector<Pose> poses = around(features(0, 0, 10, 0.5, 0.2, -0.3), 500, 0.5, 0.05, g);
  const std::vector<Pose> pb = around(features(8, -5, 3, -1.0, -0.4, 1.2), 500, 0.3, 0.03, g);
  poses.insert(poses.end(), pb.begin(), pb.end());
  garrt::density::GmmEmOptions o;
  o.max_components = 3;
  const GrRrtGoalModel model = GrRrtGoalModel::fit(poses, o);
  const auto& gmm = model.gmm();
  std::vector<double> counts(gmm.weights.size(), 0.0);
  std::size_t total_draws = 0;
  constexpr int kN = 20000;
  std::vector<std::vector<double>> first(gmm.weights.size());
  for (int i = 0; i < kN; ++i) {
    std::size_t draws = 0, c = 99;
    const Pose p = model.sample(g, &draws, &c);
    ASSERT_LT(c, gmm.weights.size());
    ASSERT_GE(draws, 1u);
    total_draws += draws;
    counts[c] += 1.0;
    ASSERT_GE(p.orientation[0], 0.0);
    ASSERT_NEAR(p.orientation.norm(), 1.0, 1e-12);
    const Features f = garrt::grasp::gr_rrt_features(p);
    const Features sigma = gmm.covariances[c].diagonal().cwiseSqrt();
    for (int k = 0; k < 6; ++k) ASSERT_LE(std::abs(f[k] - gmm.means[c][k]), 3.0 * sigma[k] * (1 + 1e-9)) << k;
    first[c].push_back(f[0]);
  }
  EXPECT_TRUE(garrt::testing::matches_probabilities(counts, gmm.weights));
  // Rejection happens (6 coordinates, each outside 3σ with probability 0.0027) but rarely.
  EXPECT_GT(total_draws, static_cast<std::size_t>(kN));
  EXPECT_LT(static_cast<double>(total_draws) / kN, 1.03);
  // The box is symmetric about the mean: the truncated mean is the mean (σ bounds the sd).
  for (std::size_t c = 0; c < gmm.weights.size(); ++c) {
    EXPECT_TRUE(garrt::testing::mean_matches(first[c], gmm.means[c][0], std::sqrt(gmm.covariances[c](0, 0))));
  }
}

TEST(GrRrtGoalModel, SameSeedSameSamples) {
  auto g = garrt::stats::make_engine(4);
  const GrRrtGoalModel model =
      GrRrtGoalModel::fit(around(features(1, 2, 3, 0.1, 0.2, 0.3), 200, 0.5, 0.1, g), garrt::density::GmmEmOptions{});
  auto g1 = garrt::stats::make_engine(5);
  auto g2 = garrt::stats::make_engine(5);
  for (int i = 0; i < 50; ++i) {
    const Pose a = model.sample(g1), b = model.sample(g2);
    ASSERT_EQ(a.position, b.position);
    ASSERT_EQ(a.orientation, b.orientation);
  }
}

TEST(GrRrtGoalModel, JsonHasTheFields) {
  auto g = garrt::stats::make_engine(6);
  garrt::density::GmmEmOptions o;
  o.max_components = 3;
  const GrRrtGoalModel model = GrRrtGoalModel::fit(around(features(1, 2, 3, 0.1, 0.2, 0.3), 300, 0.5, 0.1, g), o);
  const nlohmann::json j = model.to_json();
  const int k = j.at("K").get<int>();
  EXPECT_EQ(k, model.gmm().components());
  EXPECT_EQ(j.at("weights").size(), static_cast<std::size_t>(k));
  ASSERT_EQ(j.at("means").size(), static_cast<std::size_t>(k));
  EXPECT_EQ(j.at("means")[0].size(), 6u);
  ASSERT_EQ(j.at("covariances").size(), static_cast<std::size_t>(k));
  EXPECT_EQ(j.at("covariances")[0].size(), 6u);
  EXPECT_EQ(j.at("covariances")[0][0].size(), 6u);
  EXPECT_EQ(j.at("covariances")[0][2][2].get<double>(), model.gmm().covariances[0](2, 2));
  ASSERT_EQ(j.at("bic_by_k").size(), 3u);
  EXPECT_EQ(j.at("bic_by_k")[1].at("K").get<int>(), 2);
  EXPECT_EQ(j.at("bic_by_k")[1].at("bic").get<double>(), model.gmm().bic_by_k[1]);
  EXPECT_EQ(j.at("bic").get<double>(), model.gmm().bic);
  EXPECT_EQ(j.at("features")[3], "yaw");
}

TEST(GrRrtGoalModel, RejectsBadModels) {
  garrt::density::GaussianMixtureFit m;
  EXPECT_THROW(GrRrtGoalModel{m}, garrt::InvalidArgument);
  m.weights = {1.0};
  m.means = {Eigen::VectorXd::Zero(3)};
  m.covariances = {Eigen::MatrixXd::Identity(3, 3)};
  EXPECT_THROW(GrRrtGoalModel{m}, garrt::InvalidArgument);  // not 6-D
  m.means = {Eigen::VectorXd::Zero(6)};
  m.covariances = {Eigen::MatrixXd::Identity(6, 6)};
  m.covariances[0](5, 5) = -1.0;
  EXPECT_THROW(GrRrtGoalModel{m}, garrt::InvalidArgument);  // not positive definite
  m.covariances[0](5, 5) = 1.0;
  const GrRrtGoalModel ok{m};
  EXPECT_TRUE(ok.in_box(0, Features::Constant(2.9)));
  EXPECT_FALSE(ok.in_box(0, features(0, 0, 0, 0, 0, 3.1)));
  EXPECT_THROW(GrRrtGoalModel::fit({}, garrt::density::GmmEmOptions{}), garrt::InvalidArgument);
}

}  // namespace
