// The shipped UR5-like arm: its URDF against the published DH parameters, OPW detection (UP6 yes,
// UR5 no), and the multi-start numerical IK on random reachable poses.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>

#include "garrt/robot/inverse_kinematics.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

std::string ur5_urdf() { return std::string(GARRT_DATA_DIR) + "/robots/ur5/ur5.urdf"; }

// Standard DH (Universal Robots' published UR5 table): T = Rz(θ) Tz(d) Tx(a) Rx(α) per joint.
Eigen::Isometry3d ur5_dh_flange(const Eigen::VectorXd& q) {
  const double a[6] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
  const double d[6] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  const double alpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(a[i], 0.0, d[i]) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return t;
}

TEST(Ur5, UrdfMatchesThePublishedDhParameters) {
  const RobotModel m = RobotModel::load(ur5_urdf());
  ASSERT_EQ(m.dof(), 6u);
  EXPECT_EQ(m.tip_name(), "tcp");
  const int flange = m.link_index("flange");
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = test::random_configuration(m, rng);
    const Eigen::Isometry3d dh = ur5_dh_flange(q), urdf = m.link_pose(q, flange);
    ASSERT_LE(test::position_error(dh, urdf), 1e-12) << k;
    ASSERT_LE(test::rotation_error(dh, urdf), 1e-12) << k;
  }
}

TEST(Ur5, OpwDetectionTrueForTheUp6FalseForTheUr5) {
  const InverseKinematics up6(RobotModel::load(test::up6_urdf()));
  EXPECT_TRUE(up6.analytic());
  EXPECT_EQ(up6.why_not_analytic(), "");
  EXPECT_EQ(up6.method(), "analytic (OPW)");
  const InverseKinematics ur5(RobotModel::load(ur5_urdf()));
  EXPECT_FALSE(ur5.analytic());
  EXPECT_EQ(ur5.why_not_analytic(), "axis 6 does not pass through the wrist centre (0.095 m from it)");
  EXPECT_FALSE(up6.refined());
  EXPECT_FALSE(ur5.refined());
  EXPECT_EQ(ur5.method(), "numerical (multi-start damped least squares)");
}

TEST(Ur5, KinematicChainEqualsTheModel) {
  const RobotModel m = RobotModel::load(ur5_urdf());
  const KinematicChain chain(m);
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = test::random_configuration(m, rng);
    Eigen::Isometry3d pose;
    ChainJacobian jac;
    chain.tip_pose_and_jacobian(q, pose, jac);
    EXPECT_LE((pose.matrix() - m.tip_pose(q).matrix()).norm(), 1e-12);
    EXPECT_LE((jac - m.jacobian(q, m.tip_link())).norm(), 1e-12);
    EXPECT_LE((chain.tip_pose(q).matrix() - pose.matrix()).norm(), 1e-15);
    EXPECT_LE((pose.translation() - chain.first_joint_origin()).norm(), chain.reach());
  }
}

// FK(IK(p)) = p for poses p = FK(q), q uniform within the limits: at least one solution within
// 1e-6 m / 1e-6 rad for >= 99 % of 10,000 poses; every returned solution within the limits, within
// the tolerance, and farther than distinct_tolerance from the others.
TEST(Ur5, NumericalIkSolvesRandomReachablePoses) {
  const InverseKinematics ik(RobotModel::load(ur5_urdf()));
  ASSERT_FALSE(ik.analytic());
  const RobotModel& m = ik.model();
  const double distinct = ik.numerical_options().distinct_tolerance;
  std::mt19937_64 rng(2026);
  constexpr int kPoses = 10000;
  int solved = 0;
  std::size_t solutions = 0, bad = 0, close_pairs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < kPoses; ++k) {
    const Eigen::VectorXd q = test::random_configuration(m, rng);
    const Eigen::Isometry3d target = m.tip_pose(q);
    IkSolutions sols;
    ik.solve(target, sols);
    solved += sols.empty() ? 0 : 1;
    solutions += sols.size();
    for (std::size_t a = 0; a < sols.size(); ++a) {
      const Eigen::Isometry3d got = m.tip_pose(sols[a]);
      if (test::position_error(got, target) > 1e-6 || test::rotation_error(got, target) > 1e-6 ||
          !m.within_limits(sols[a])) {
        ++bad;
      }
      for (std::size_t b = a + 1; b < sols.size(); ++b) {
        if ((sols[a] - sols[b]).cwiseAbs().maxCoeff() <= distinct) ++close_pairs;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("UR5 numerical IK: %d / %d poses solved, %.2f solutions per pose, %.3f ms wall, %.3f ms CPU per pose\n",
              solved, kPoses, static_cast<double>(solutions) / kPoses, 1e3 * seconds / kPoses, 1e3 * cpu / kPoses);
  EXPECT_GE(solved, kPoses * 99 / 100);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(close_pairs, 0u);
  EXPECT_GE(static_cast<double>(solutions) / kPoses, 4.0);  // several distinct solutions, not one
}

TEST(Ur5, NumericalIkIsDeterministicForASeed) {
  const RobotModel m = RobotModel::load(ur5_urdf());
  MultiStartIkOptions a;
  a.seed = 7;
  const InverseKinematics ik1(m, {}, a), ik2(m, {}, a);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Isometry3d target = m.tip_pose(test::random_configuration(m, rng));
    const auto s1 = ik1.solve(target), s2 = ik2.solve(target);
    ASSERT_EQ(s1.size(), s2.size());
    for (std::size_t i = 0; i < s1.size(); ++i) EXPECT_EQ(s1[i], s2[i]);
  }
}

TEST(Ur5, UnreachablePosesGiveNoSolutionQuickly) {
  const InverseKinematics ik(RobotModel::load(ur5_urdf()));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  EXPECT_TRUE(ik.solve(far).empty());
  // A NaN pose is a misuse on every path (InverseKinematics::solve; it gave no solutions here and
  // went unchecked on the OPW path).
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(ik.solve(nan), InvalidArgument);
}

TEST(Ur5, MultiStartOptionsAreChecked) {
  const RobotModel m = RobotModel::load(ur5_urdf());
  const KinematicChain chain(m);
  std::vector<Eigen::VectorXd> out;
  MultiStartIkOptions o;
  o.max_solutions = 0;
  EXPECT_THROW(solve_multi_start_ik(chain, m.tip_pose(Eigen::VectorXd::Zero(6)), nullptr, o, out), InvalidArgument);
  const Eigen::VectorXd short_seed = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(solve_multi_start_ik(chain, m.tip_pose(Eigen::VectorXd::Zero(6)), &short_seed, {}, out), InvalidArgument);
}

}  // namespace
}  // namespace garrt::robot
