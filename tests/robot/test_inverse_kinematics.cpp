// The IK front end: analytic for OPW arms, damped least squares for the others.

#include "garrt/robot/inverse_kinematics.hpp"

#include "garrt/robot.hpp"  // the umbrella header compiles on its own

#include <gtest/gtest.h>

#include <random>

#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

// A 6R arm whose wrist axes do not meet (axis 5 offset by 4 cm): not OPW.
const char* kOffsetWrist = R"(<robot name="offset_wrist">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/><link name="l6"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="1" effort="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0 0.05"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.3 0.04 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
</robot>)";

TEST(InverseKinematics, UsesOpwForTheUp6) {
  const InverseKinematics ik(RobotModel::load(test::up6_urdf()));
  ASSERT_TRUE(ik.analytic());
  std::mt19937_64 rng(17);
  const Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
  const auto sols = ik.solve(ik.model().tip_pose(q));
  ASSERT_FALSE(sols.empty());
  EXPECT_TRUE(std::any_of(sols.begin(), sols.end(), [&](const Eigen::VectorXd& s) { return (s - q).norm() < 1e-6; }));
}

TEST(InverseKinematics, FallsBackToDampedLeastSquares) {
  const InverseKinematics ik(RobotModel::parse(kOffsetWrist, "offset.urdf"));
  ASSERT_FALSE(ik.analytic());
  std::mt19937_64 rng(23);
  int solved = 0;
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
    const Eigen::Isometry3d target = ik.model().tip_pose(q);
    Eigen::VectorXd seed = q + Eigen::VectorXd::Constant(6, 0.1);
    const auto sols = ik.solve(target, &seed);
    if (!sols.empty()) ++solved;
    for (const auto& s : sols) {
      EXPECT_LE(test::position_error(ik.model().tip_pose(s), target), 1e-9);
      EXPECT_LE(test::rotation_error(ik.model().tip_pose(s), target), 1e-9);
      EXPECT_TRUE(ik.model().within_limits(s));
    }
    // Distinct solutions only.
    for (std::size_t a = 0; a < sols.size(); ++a) {
      for (std::size_t b = a + 1; b < sols.size(); ++b) EXPECT_GT((sols[a] - sols[b]).norm(), 1e-6);
    }
  }
  EXPECT_GE(solved, 27);
}

}  // namespace
}  // namespace garrt::robot
