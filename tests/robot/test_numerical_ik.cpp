// Damped-least-squares IK: converges from nearby seeds, respects limits, reports failure.

#include "garrt/robot/numerical_ik.hpp"

#include <gtest/gtest.h>

#include <random>

#include "garrt/error.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

TEST(NumericalIk, ConvergesFromNearbySeedsOnTheUp6) {
  const RobotModel m = RobotModel::load(test::up6_urdf());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.15);
  int converged = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q = test::random_configuration(m, rng);
    Eigen::VectorXd seed = q;
    for (Eigen::Index i = 0; i < seed.size(); ++i) seed[i] += noise(rng);
    const Eigen::Isometry3d target = m.tip_pose(q);
    const NumericalIkResult r = solve_numerical_ik(m, target, seed);
    if (!r) continue;
    ++converged;
    EXPECT_TRUE(m.within_limits(r.q));
    EXPECT_LE(test::position_error(m.tip_pose(r.q), target), 1e-9);
    EXPECT_LE(test::rotation_error(m.tip_pose(r.q), target), 1e-9);
  }
  // Seeds 0.15 rad off converge nearly always; near singularities or limits some may not.
  EXPECT_GE(converged, n * 9 / 10);
}

TEST(NumericalIk, ReportsFailureForAnUnreachablePose) {
  const RobotModel m = RobotModel::load(test::up6_urdf());
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 1.0);
  const NumericalIkResult r = solve_numerical_ik(m, far, Eigen::VectorXd::Zero(6));
  EXPECT_FALSE(r);
  EXPECT_GT(r.position_error, 1.0);
  EXPECT_TRUE(m.within_limits(r.q));
}

TEST(NumericalIk, ChecksItsArguments) {
  const RobotModel m = RobotModel::load(test::up6_urdf());
  EXPECT_THROW(solve_numerical_ik(m, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(5)), InvalidArgument);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solve_numerical_ik(m, nan, Eigen::VectorXd::Zero(6)), InvalidArgument);
}

}  // namespace
}  // namespace garrt::robot
