// The IK front end: analytic for OPW arms, analytic and refined for nearly OPW ones (rounded angles
// in the URDF), damped least squares for the others.

#include "garrt/robot/inverse_kinematics.hpp"

#include "garrt/robot.hpp"  // the umbrella header compiles on its own

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <limits>
#include <optional>
#include <random>
#include <sstream>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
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

// Every solver refuses a bad target and a seed of the wrong size; the OPW path checked neither (a
// sheared rotation gave 16 "solutions", a NaN pose none, a 2-entry seed was ignored).
TEST(InverseKinematics, BadTargetsAndSeedsAreRefusedOnEveryPath) {
  const InverseKinematics opw(RobotModel::load(test::up6_urdf()));
  const InverseKinematics numerical(RobotModel::parse(kOffsetWrist, "offset.urdf"));
  ASSERT_TRUE(opw.analytic());
  ASSERT_FALSE(numerical.analytic());
  for (const InverseKinematics* ik : {&opw, &numerical}) {
    const Eigen::Isometry3d good = ik->model().tip_pose(Eigen::VectorXd::Constant(6, 0.3));
    Eigen::Isometry3d sheared = good, scaled = good, mirrored = good, nan = good, nudged = good;
    sheared.linear()(0, 1) += 0.3;
    scaled.linear() *= 1.001;
    mirrored.linear().col(2) *= -1.0;  // orthogonal, det −1
    nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
    nudged.linear()(0, 1) += 1e-8;  // within kRotationTolerance: solved
    IkSolutions list;
    for (const Eigen::Isometry3d& bad : {sheared, scaled, mirrored, nan}) {
      EXPECT_THROW(ik->solve(bad), InvalidArgument);
      EXPECT_THROW(ik->solve(bad, list), InvalidArgument);
    }
    EXPECT_FALSE(ik->solve(nudged).empty());
    const Eigen::VectorXd short_seed = Eigen::VectorXd::Zero(2);
    try {
      ik->solve(good, &short_seed);
      ADD_FAILURE() << "a 2-entry seed was accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_STREQ(e.what(), "garrt::robot::InverseKinematics::solve: seed has 2 entries, the model has 6 active joints");
    }
    const Eigen::VectorXd seed = Eigen::VectorXd::Constant(6, 0.3);
    EXPECT_FALSE(ik->solve(good, &seed).empty());
  }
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

const RobotModel& up6() {
  static const RobotModel m = RobotModel::load(test::up6_urdf());
  return m;
}

/// The shipped UP6 written as URDFs often are: every joint axis along its frame's z (x for R and T),
/// the frames turned by ±π/2 about x and the offsets after them re-expressed, π/2 spelt `half_pi`
/// (in the flange's and the shapes' rpy too). With the full 1.5707963267948966 it is the same arm.
RobotModel rotated_up6(const std::string& half_pi) {
  const std::string exact = "1.5707963267948966";
  std::string text = test::read_text(test::up6_urdf());
  text = test::replaced(text, "<origin xyz=\"0.15 0 0.45\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>",
                        "<origin xyz=\"0.15 0 0.45\" rpy=\"" + exact + " 0 0\"/>\n    <axis xyz=\"0 0 -1\"/>");
  text = test::replaced(text, "<origin xyz=\"0 0 0.57\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>",
                        "<origin xyz=\"0 0.57 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>");
  text = test::replaced(text, "<origin xyz=\"0 0 0.13\" rpy=\"0 0 0\"/>",
                        "<origin xyz=\"0 0.13 0\" rpy=\"-" + exact + " 0 0\"/>");
  text = test::replaced(text, "<origin xyz=\"0.64 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>",
                        "<origin xyz=\"0.64 0 0\" rpy=\"" + exact + " 0 0\"/>\n    <axis xyz=\"0 0 1\"/>");
  text = test::replaced(text, "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"1 0 0\"/>",
                        "<origin xyz=\"0 0 0\" rpy=\"-" + exact + " 0 0\"/>\n    <axis xyz=\"1 0 0\"/>");
  if (half_pi != exact) text = test::replaced(text, exact, half_pi);
  return RobotModel::parse(text, "up6_" + half_pi + ".urdf");
}

constexpr const char* kRoundings[] = {"1.5708", "1.570796", "1.5707963"};

TEST(InverseKinematics, TheRotatedFramesUp6IsTheUp6AndExactlyOpw) {
  const InverseKinematics ik(rotated_up6("1.5707963267948966"));
  EXPECT_TRUE(ik.analytic());
  EXPECT_FALSE(ik.refined());
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = test::random_configuration(up6(), rng);
    EXPECT_LE(test::position_error(ik.model().tip_pose(q), up6().tip_pose(q)), 1e-15);
    EXPECT_LE(test::rotation_error(ik.model().tip_pose(q), up6().tip_pose(q)), 1e-15);
  }
}

TEST(InverseKinematics, RoundedAnglesSayHowFarTheArmIsFromOpw) {
  EXPECT_EQ(OpwKinematics::why_not_opw(rotated_up6("1.5707963")), "axis 2 is 2.7e-08 rad from perpendicular to axis 1");
  EXPECT_EQ(OpwKinematics::why_not_opw(rotated_up6("1.5708")), "axis 2 is 3.7e-06 rad from perpendicular to axis 1");
  // π/2 as 1.571 is 2e-4 rad off: beyond near_tolerance, so numerical, and the message says why.
  const InverseKinematics coarse(rotated_up6("1.571"));
  EXPECT_FALSE(coarse.analytic());
  EXPECT_FALSE(coarse.refined());
  EXPECT_EQ(coarse.why_not_analytic(), "axis 2 is 0.0002 rad from perpendicular to axis 1");
  EXPECT_EQ(coarse.why_refined(), "");
}

/// Solutions closer than 1e-6 (infinity norm).
bool close(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).cwiseAbs().maxCoeff() < 1e-6; }

TEST(InverseKinematics, RoundedAnglesAreSolvedAnalyticallyAndRefinedToExact) {
  const InverseKinematics exact(up6());
  for (const char* rounding : kRoundings) {
    const InverseKinematics ik(rotated_up6(rounding));
    ASSERT_TRUE(ik.analytic()) << rounding << ": " << ik.why_not_analytic();
    ASSERT_TRUE(ik.refined()) << rounding;
    EXPECT_EQ(ik.method(), "analytic (OPW, refined on the exact model)");
    EXPECT_EQ(ik.why_not_analytic(), "");
    EXPECT_NE(ik.why_refined().find("rad from perpendicular to axis 1"), std::string::npos) << ik.why_refined();
    std::mt19937_64 rng(11);
    IkSolutions sols, exact_sols;
    double worst_p = 0, worst_r = 0;
    std::size_t total = 0, exact_total = 0;
    for (int k = 0; k < 300; ++k) {
      const Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
      const Eigen::Isometry3d target = ik.model().tip_pose(q);
      ik.solve(target, sols);
      EXPECT_TRUE(std::any_of(sols.begin(), sols.end(), [&](const Joints6& s) { return close(s, q); }))
          << rounding << " " << k;
      for (std::size_t a = 0; a < sols.size(); ++a) {
        EXPECT_TRUE(ik.model().within_limits(sols[a]));
        worst_p = std::max(worst_p, test::position_error(ik.model().tip_pose(sols[a]), target));
        worst_r = std::max(worst_r, test::rotation_error(ik.model().tip_pose(sols[a]), target));
        EXPECT_LE(test::position_error(ik.forward(sols[a]), target), 1e-12);  // forward() is the model's
        for (std::size_t b = 0; b < a; ++b) EXPECT_FALSE(close(sols[a], sols[b])) << rounding << " " << k;
      }
      total += sols.size();
      exact_total += exact.solve(up6().tip_pose(q), exact_sols);
    }
    EXPECT_LE(worst_p, 1e-12) << rounding;
    EXPECT_LE(worst_r, 1e-12) << rounding;
    // The exact UP6 at the same joint values: as many solutions, but for the rare one lost at a limit.
    EXPECT_GE(static_cast<double>(total), 0.99 * static_cast<double>(exact_total)) << rounding;
    std::ostringstream v;
    v << std::setprecision(2) << worst_p << " m, " << worst_r << " rad, " << total
      << " solutions (exact UP6: " << exact_total << ")";
    ::testing::Test::RecordProperty(std::string("rounded_") + rounding, v.str());
  }
}

TEST(InverseKinematics, RefinedSolutionsAtJointLimitsAreFound) {
  // The ideal arm's counterpart of a solution at a limit may lie just beyond it: refined anyway.
  const InverseKinematics ik(rotated_up6("1.5708"));
  ASSERT_TRUE(ik.refined());
  std::mt19937_64 rng(31);
  int missing = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    for (const bool upper : {false, true}) {
      for (int k = 0; k < 20; ++k) {
        Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
        q[static_cast<Eigen::Index>(i)] = upper ? ik.model().active_joint(i).upper : ik.model().active_joint(i).lower;
        const auto sols = ik.solve(ik.model().tip_pose(q));
        if (std::none_of(sols.begin(), sols.end(), [&](const Eigen::VectorXd& s) { return close(s, q); })) ++missing;
        for (const auto& s : sols) EXPECT_TRUE(ik.model().within_limits(s));
      }
    }
  }
  EXPECT_EQ(missing, 0);
}

// Near a singular wrist the ideal arm's q4 is set by the model's deviation: refined from it alone,
// 207 of 500 poses at q5 = 1e-6 got none of the configuration's own solutions (its arm joints and
// either wrist) back. Retried from seeds turned along q4 ∓ q6, nearly all do.
TEST(InverseKinematics, RefinedSolutionsNearASingularWristAreFound) {
  const InverseKinematics ik(rotated_up6("1.5708"));
  ASSERT_TRUE(ik.refined());
  std::mt19937_64 rng(41);
  int none = 0;
  const int poses = 200;
  for (int k = 0; k < poses; ++k) {
    Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
    q[4] = 1e-6;
    const Eigen::Isometry3d target = ik.model().tip_pose(q);
    const auto sols = ik.solve(target);
    const bool found = std::any_of(sols.begin(), sols.end(), [&](const Eigen::VectorXd& s) {
      return (s.head<3>() - q.head<3>()).cwiseAbs().maxCoeff() < 1e-6;  // its arm branch, either wrist
    });
    none += !found;
    for (const auto& s : sols) EXPECT_LE(test::position_error(ik.model().tip_pose(s), target), 1e-12);
  }
  EXPECT_LE(none, poses / 20) << none << " of " << poses << " poses got none of their own solutions";
}

/// `text` with every `lower="-a" upper="b"` pair replaced by ±12.5 rad (std::regex is avoided: GCC
/// 12's <regex> trips -Wmaybe-uninitialized under the sanitizer build's -O1).
std::string with_wide_limits(std::string text) {
  const std::string key = "lower=\"-";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t upper = text.find("upper=\"", at);
    const std::size_t end = upper == std::string::npos ? upper : text.find('"', upper + 7);
    if (end == std::string::npos) break;
    text.replace(at, end + 1 - at, "lower=\"-12.5\" upper=\"12.5\"");
  }
  return text;
}

TEST(InverseKinematics, RefinedSolutionsKeepTheTruncatedMark) {
  // Every joint ±2 turns: far more solutions than IkSolutions holds, on the refined path too.
  std::string text = test::read_text(test::up6_urdf());
  text = with_wide_limits(text);
  text = test::replaced(text, "<origin xyz=\"0.15 0 0.45\" rpy=\"0 0 0\"/>",
                        "<origin xyz=\"0.15 0 0.45\" rpy=\"0.000005 0 0\"/>");  // 5e-6 rad: nearly OPW
  const InverseKinematics ik(RobotModel::parse(text, "wide.urdf"));
  ASSERT_TRUE(ik.refined()) << ik.why_not_analytic();
  std::mt19937_64 rng(37);
  IkSolutions sols;
  const Eigen::Isometry3d target = ik.model().tip_pose(test::random_configuration(ik.model(), rng));
  ik.solve(target, sols);
  EXPECT_TRUE(sols.truncated());
  EXPECT_EQ(sols.size(), IkSolutions::kCapacity);
  for (const auto& s : sols) EXPECT_LE(test::position_error(ik.model().tip_pose(s), target), 1e-12);
}

TEST(InverseKinematics, RefinedSolutionsAreTheNumericalSolversOnes) {
  const InverseKinematics ik(rotated_up6("1.5708"));
  ASSERT_TRUE(ik.refined());
  MultiStartIkOptions all;  // enough starts to find (nearly) every solution
  all.max_solutions = 64;
  all.max_starts = 600;
  all.give_up_after = 600;
  all.distinct_tolerance = 1e-6;
  std::mt19937_64 rng(29);
  std::size_t numerical_total = 0, analytic_total = 0, found_by_both = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Isometry3d target = ik.model().tip_pose(test::random_configuration(ik.model(), rng));
    const IkSolutions analytic = [&] { IkSolutions s; ik.solve(target, s); return s; }();
    std::vector<Eigen::VectorXd> numerical;
    solve_multi_start_ik(ik.chain(), target, nullptr, all, numerical);
    for (const auto& n : numerical) {
      EXPECT_TRUE(std::any_of(analytic.begin(), analytic.end(), [&](const Joints6& a) { return close(a, n); }))
          << "pose " << k << ": a numerical solution the refined analytic one lacks: " << n.transpose();
    }
    for (const auto& a : analytic) {
      const auto same = [&](const Eigen::VectorXd& n) { return close(a, n); };
      if (std::any_of(numerical.begin(), numerical.end(), same)) ++found_by_both;
    }
    numerical_total += numerical.size();
    analytic_total += analytic.size();
  }
  // The numerical solver samples; with 600 starts it finds nearly all the analytic solutions.
  EXPECT_GE(static_cast<double>(found_by_both), 0.9 * static_cast<double>(analytic_total));
  ::testing::Test::RecordProperty("analytic_solutions", std::to_string(analytic_total));
  ::testing::Test::RecordProperty("numerical_solutions", std::to_string(numerical_total));
  ::testing::Test::RecordProperty("found_by_both", std::to_string(found_by_both));
}

TEST(InverseKinematics, AnExactOpwArmIsNotRefined) {
  const InverseKinematics ik(up6());
  ASSERT_TRUE(ik.analytic());
  EXPECT_FALSE(ik.refined());
  EXPECT_EQ(ik.why_refined(), "");
  const OpwKinematics opw = *OpwKinematics::from_model(up6());
  std::mt19937_64 rng(5);
  IkSolutions a, b;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Isometry3d target = up6().tip_pose(test::random_configuration(up6(), rng));
    ik.solve(target, a);
    opw.solve(target, b);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(std::memcmp(a[i].data(), b[i].data(), sizeof(Joints6)), 0) << k;
    const auto v = ik.solve(target);
    ASSERT_EQ(v.size(), b.size());
    for (std::size_t i = 0; i < v.size(); ++i) ASSERT_EQ(std::memcmp(v[i].data(), b[i].data(), sizeof(Joints6)), 0) << k;
  }
}

TEST(InverseKinematics, AnArmFarFromOpwSaysHowFar) {
  const InverseKinematics ik(RobotModel::parse(kOffsetWrist, "offset.urdf"));
  EXPECT_FALSE(ik.refined());
  EXPECT_EQ(ik.why_not_analytic(), "axis 6 does not pass through the wrist centre (0.04 m from it)");
}

/// q with its wrist flipped (q4 + π, −q5, q6 + π), each of q4 and q6 brought back into the limits if a
/// turn of ±2π does it; nullopt when it cannot be.
std::optional<Eigen::VectorXd> flipped(const RobotModel& m, Eigen::VectorXd q) {
  q[3] += kPi;
  q[4] = -q[4];
  q[5] += kPi;
  for (const Eigen::Index i : {Eigen::Index{3}, Eigen::Index{5}}) {
    if (q[i] > m.upper_limits()[i]) q[i] -= 2 * kPi;
  }
  if (!m.within_limits(q)) return std::nullopt;
  return q;
}

/// Every copy of q with q4 and q6 turned by a multiple of 2π that stays within the limits.
std::vector<Eigen::VectorXd> turned_copies(const RobotModel& m, const Eigen::VectorXd& q) {
  std::vector<Eigen::VectorXd> out;
  for (int a = -2; a <= 2; ++a) {
    for (int b = -2; b <= 2; ++b) {
      Eigen::VectorXd c = q;
      c[3] += 2 * kPi * a;
      c[5] += 2 * kPi * b;
      if (m.within_limits(c)) out.push_back(c);
    }
  }
  return out;
}

/// True if a and b are one solution of a pose with a nearly singular wrist: within 1e-6 but along the
/// flat direction (q4 − q6 with q4 + q6 kept near q5 = 0, axes 4 and 6 parallel alike; the other
/// way round near π), where a pose to 1e-12 leaves the joints free by 1e-12 / |sin q5|.
bool same_near_singular(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = a - b;
  const double flat = 1e-6 + 1e-11 / std::max(std::abs(std::sin(b[4])), 1e-300);
  const double sum = std::abs(d[3] + d[5]), difference = std::abs(d[3] - d[5]);  // q5 near 0: sum kept; near π: difference
  return d.head<3>().cwiseAbs().maxCoeff() < 1e-6 && std::abs(d[4]) < 1e-6 &&
         ((sum < 1e-6 && difference < flat) || (difference < 1e-6 && sum < flat));
}

/// The UP6 with the frames of joint_b and joint_t turned by 4e-6 and 3e-6 rad (a review's case): its
/// wrist axes are not quite perpendicular, so the wrist alone may admit one branch at the ideal
/// arm's joints where the exact ones admit two.
RobotModel tilted_wrist_up6() {
  std::string text = test::read_text(test::up6_urdf());
  text = test::replaced(text, "<origin xyz=\"0.64 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.64 0 0\" rpy=\"0 0 0.000004\"/>");
  text = test::replaced(text, "<child link=\"link_t\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>",
                        "<child link=\"link_t\"/>\n    <origin xyz=\"0 0 0\" rpy=\"0 0 0.000003\"/>");
  return RobotModel::parse(text, "up6_tilted_wrist.urdf");
}

// Every solution near a singular wrist: the configuration, its wrist flip (refined on the chain
// from the flip) and their 2π copies within the limits, 200 configurations for each q5.
void expect_all_solutions_near_singular_wrists(const InverseKinematics& ik, double smallest_q5) {
  ASSERT_TRUE(ik.refined()) << ik.model().source() << ": " << ik.why_not_analytic() << ik.method();
  NumericalIkOptions exact;
  exact.position_tolerance = exact.orientation_tolerance = 1e-13;
  exact.max_iterations = 200;
  for (const double q5 : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, -1e-6, -1e-8, 1.0}) {
    if (std::abs(q5) < smallest_q5) continue;
    std::mt19937_64 rng(43);
    int reference = 0, missed = 0, duplicates = 0;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd q = test::random_configuration(ik.model(), rng);
      q[4] = q5;
      const Eigen::Isometry3d target = ik.model().tip_pose(q);
      std::vector<Eigen::VectorXd> want = turned_copies(ik.model(), q);
      if (const auto f = flipped(ik.model(), q)) {
        const NumericalIkResult r = solve_numerical_ik(ik.chain(), target, *f, exact);
        if (r && (r.q - q).cwiseAbs().maxCoeff() > 1e-6) {
          for (const auto& c : turned_copies(ik.model(), r.q)) want.push_back(c);
        }
      }
      const auto sols = ik.solve(target);
      for (const auto& w : want) {
        ++reference;

        missed += std::none_of(sols.begin(), sols.end(), [&](const Eigen::VectorXd& s) { return same_near_singular(s, w); });
      }
      for (std::size_t a = 0; a < sols.size(); ++a) {
        EXPECT_LE(test::position_error(ik.model().tip_pose(sols[a]), target), 1e-12);
        EXPECT_LE(test::rotation_error(ik.model().tip_pose(sols[a]), target), 1e-12);
        EXPECT_TRUE(ik.model().within_limits(sols[a]));
        for (std::size_t b = 0; b < a; ++b) duplicates += same_near_singular(sols[a], sols[b]);
      }
    }
    // Before the wrist was seeded on the exact chain: 7 / 46 / 129 / 141 / 169 / 502 / 780 missed at
    // q5 = 1e-4 / 1e-5 / 1e-6 / 3e-7 / 1e-7 / 3e-8 / 1e-8 (none now).
    EXPECT_LE(missed, reference / 200) << "q5 = " << q5 << ": " << missed << " of " << reference << " missed";
    EXPECT_LE(duplicates, reference / 200) << "q5 = " << q5 << ": " << duplicates << " listed twice";
    ::testing::Test::RecordProperty(ik.model().source() + "_missed_at_" + std::to_string(q5),
                                    std::to_string(missed) + " of " + std::to_string(reference));
  }
}

TEST(InverseKinematics, RefinedSolutionsNearASingularWristAreAllFound) {
  expect_all_solutions_near_singular_wrists(InverseKinematics(rotated_up6("1.5708")), 0.0);
  // Not built: within ~1e-7 rad of q5 = 0 a wrist a few µrad from perpendicular still loses one
  // branch of the configuration's arm (q5 = 3e-8: 441 of 497 missed; docs/robot.md).
  expect_all_solutions_near_singular_wrists(InverseKinematics(tilted_wrist_up6()), 1e-7);
}

// Near a singular wrist the 2π copies of each branch come after every arm's own solutions: with
// every joint ±6.27 rad the list overflows, and it dropped whole arms (at q5 = π − 1e-5 the
// configuration itself in every pose).
TEST(InverseKinematics, AFullListDropsCopiesNotBranchesNearASingularWrist) {
  std::string text = with_wide_limits(test::read_text(test::up6_urdf()));
  text = test::replaced(text, "<origin xyz=\"0.64 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.64 0 0\" rpy=\"0 0 0.000004\"/>");
  const InverseKinematics near(RobotModel::parse(text, "wide_nearly_opw.urdf"));
  ASSERT_TRUE(near.refined());
  std::mt19937_64 rng(47);
  for (const double q5 : {1e-3, 1e-6, kPi - 1e-5}) {
    int missing = 0;
    for (int k = 0; k < 20; ++k) {
      Eigen::VectorXd q = test::random_configuration(near.model(), rng);
      q[4] = q5;
      const auto sols = near.solve(near.model().tip_pose(q));
      // q's branch, any of its 2π copies (a full list keeps some copies of every branch)
      const auto wrapped = [](Eigen::VectorXd v) {
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = std::remainder(v[i], 2.0 * kPi);
        return v;
      };
      missing += std::none_of(sols.begin(), sols.end(),
                              [&](const Eigen::VectorXd& s) { return same_near_singular(wrapped(s), wrapped(q)); });
    }
    EXPECT_EQ(missing, 0) << "q5 = " << q5;
  }
}

}  // namespace
}  // namespace garrt::robot
