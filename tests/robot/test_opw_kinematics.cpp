// OPW analytic IK: parameters extracted from the URDF, IK∘FK round trips, unreachable poses,
// singular wrists, ±2π alternatives, and a second, oddly built OPW arm.

#include "garrt/robot/opw_kinematics.hpp"

#include <gtest/gtest.h>

#include <iomanip>
#include <random>
#include <sstream>

#include "garrt/error.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

using test::deg;

const RobotModel& up6() {
  static const RobotModel m = RobotModel::load(test::up6_urdf());
  return m;
}

const OpwKinematics& up6_opw() {
  static const OpwKinematics k = *OpwKinematics::from_model(up6());
  return k;
}

Joints6 j6(const Eigen::VectorXd& q) { return Joints6(q); }

/// Round trip on `n` random configurations of `model`; checks every solution and that the
/// original is found.
void round_trip(const RobotModel& model, const OpwKinematics& opw, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  IkSolutions sols;
  int missing = 0, bad = 0;
  std::size_t total = 0, most = 0;
  double worst_p = 0, worst_r = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q = test::random_configuration(model, rng);
    const Eigen::Isometry3d target = model.tip_pose(q);
    opw.solve(target, sols);
    ASSERT_FALSE(sols.truncated());
    total += sols.size();
    most = std::max(most, sols.size());
    double nearest = 1e9;
    for (const auto& s : sols) {
      if (!model.within_limits(s, 1e-12)) ++bad;
      const Eigen::Isometry3d t = model.tip_pose(s);
      worst_p = std::max(worst_p, test::position_error(t, target));
      worst_r = std::max(worst_r, test::rotation_error(t, target));
      nearest = std::min(nearest, (s - j6(q)).cwiseAbs().maxCoeff());
    }
    if (!(nearest < 1e-6)) {
      ++missing;
      if (missing < 5) ADD_FAILURE() << "original not among " << sols.size() << " solutions: q = " << q.transpose();
    }
  }
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(bad, 0);
  EXPECT_LE(worst_p, 1e-9);
  EXPECT_LE(worst_r, 1e-9);
  ::testing::Test::RecordProperty("mean_solutions", std::to_string(static_cast<double>(total) / n));
  ::testing::Test::RecordProperty("max_solutions", std::to_string(most));
  ::testing::Test::RecordProperty("worst_position_m", std::to_string(worst_p));
  ::testing::Test::RecordProperty("worst_rotation_rad", std::to_string(worst_r));
}

TEST(OpwUp6, ParametersFromTheUrdfMatchThePublishedOnes) {
  OpwExtractionOptions o;
  o.flange_link = "flange";
  const auto k = OpwKinematics::from_model(up6(), o);
  ASSERT_TRUE(k.has_value()) << OpwKinematics::why_not_opw(up6(), o);
  const auto& p = k->parameters();
  EXPECT_NEAR(p.a1, 0.150, 1e-12);
  EXPECT_NEAR(p.a2, -0.130, 1e-12);
  EXPECT_NEAR(p.b, 0.0, 1e-12);
  EXPECT_NEAR(p.c1, 0.450, 1e-12);
  EXPECT_NEAR(p.c2, 0.570, 1e-12);
  EXPECT_NEAR(p.c3, 0.640, 1e-12);
  EXPECT_NEAR(p.c4, 0.095, 1e-12);
  // Our axis convention: U and B turn about -y; the canonical forearm points up where ours is level.
  EXPECT_EQ(p.signs, (std::array<int, 6>{1, 1, -1, 1, 1, 1}));
  EXPECT_NEAR(p.offsets[2], deg(90), 1e-12);
  EXPECT_TRUE(p.base_T_opw.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  // The TCP is 0.14 m beyond the flange on axis 6.
  EXPECT_NEAR(p.e_T_tip.translation().norm(), 0.14, 1e-12);
  // Without a flange link, c4 reaches the TCP.
  EXPECT_NEAR(up6_opw().parameters().c4, 0.235, 1e-12);
  EXPECT_EQ(OpwKinematics::why_not_opw(up6()), "");
}

TEST(OpwUp6, ForwardEqualsTheModel) {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 1000; ++n) {
    const Eigen::VectorXd q = test::random_configuration(up6(), rng);
    const Eigen::Isometry3d a = up6_opw().forward(j6(q)), b = up6().tip_pose(q);
    ASSERT_LT(test::position_error(a, b), 1e-12);
    ASSERT_LT(test::rotation_error(a, b), 1e-12);
  }
}

TEST(OpwUp6, RoundTripOnTenThousandRandomConfigurations) { round_trip(up6(), up6_opw(), 10000, 20261214); }

TEST(OpwUp6, AtMostSixteenSolutionsAndBothTAlternatives) {
  Eigen::VectorXd q(6);
  q << deg(20), deg(30), deg(10), deg(40), deg(-50), deg(100);
  const IkSolutions s = up6_opw().solve(up6().tip_pose(q));
  EXPECT_LE(s.size(), 16u);
  bool plus = false, minus = false;
  for (const auto& x : s) {
    if ((x - j6(q)).norm() < 1e-9) plus = true;
    Joints6 shifted = j6(q);
    shifted[5] -= 2 * kPi;
    if ((x - shifted).norm() < 1e-9) minus = true;
  }
  EXPECT_TRUE(plus);
  EXPECT_TRUE(minus);
  // Solutions come in T pairs: every solution's T ± 2π alternative is there when in range.
  for (const auto& x : s) {
    const double alt = x[5] > 0 ? x[5] - 2 * kPi : x[5] + 2 * kPi;
    if (std::abs(alt) > deg(350)) continue;
    const bool found = std::any_of(s.begin(), s.end(), [&](const Joints6& y) {
      return std::abs(y[5] - alt) < 1e-9 && (y.head<5>() - x.head<5>()).norm() < 1e-9;
    });
    EXPECT_TRUE(found);
  }
}

/// x with every joint in [−π, π]: its branch, periodic copies aside.
Joints6 wrapped(const Joints6& x) {
  Joints6 w;
  for (int i = 0; i < 6; ++i) w[i] = std::remainder(x[i], 2 * kPi);
  return w;
}

// Every joint over 4π: 8 branches with 2^6 copies each overflow the 64-solution list, which used to
// hold copies of the first branch only (q itself missing). Every branch now comes first.
TEST(OpwUp6, EveryBranchComesFirstWhenCopiesOverflowTheList) {
  const OpwKinematics wide(up6_opw().parameters(), Joints6::Constant(-2 * kPi), Joints6::Constant(2 * kPi));
  const OpwKinematics once(up6_opw().parameters(), Joints6::Constant(-kPi), Joints6::Constant(kPi));
  Joints6 q;
  q << deg(20), deg(30), deg(-10), deg(40), deg(-60), deg(15);
  const IkSolutions branches = once.solve(once.forward(q));
  ASSERT_GE(branches.size(), 4u);
  const IkSolutions s = wide.solve(wide.forward(q));
  EXPECT_EQ(s.size(), IkSolutions::kCapacity);
  EXPECT_TRUE(s.truncated());
  for (std::size_t b = 0; b < branches.size(); ++b) {
    EXPECT_LT((s[b] - branches[b]).cwiseAbs().maxCoeff(), 1e-9) << b;  // each at its value nearest 0
  }
  for (const auto& x : s) {
    EXPECT_LT(test::position_error(wide.forward(x), wide.forward(q)), 1e-9);
    const bool known = std::any_of(branches.begin(), branches.end(),
                                   [&](const Joints6& y) { return (wrapped(x) - y).cwiseAbs().maxCoeff() < 1e-9; });
    EXPECT_TRUE(known);
  }
}

// The widest ranges allowed (±100 turns, RobotModel): the solutions are exact, q is among them.
TEST(OpwUp6, HundredTurnLimitsGiveExactSolutions) {
  const RobotModel m = RobotModel::parse(
      test::replaced(test::read_text(test::up6_urdf()), R"(lower="-2.9670597283903604" upper="2.9670597283903604")",
                     R"(lower="-628.3" upper="628.3")"),
      "wide.urdf");
  const auto opw = OpwKinematics::from_model(m);
  ASSERT_TRUE(opw.has_value());
  Eigen::VectorXd q(6);
  q << deg(20), deg(30), deg(-10), deg(40), deg(-60), deg(15);
  const IkSolutions s = opw->solve(m.tip_pose(q));
  ASSERT_FALSE(s.empty());
  double nearest = 1e9;
  for (const auto& x : s) {
    EXPECT_LT(test::position_error(m.tip_pose(x), m.tip_pose(q)), 1e-9);
    EXPECT_LT(test::rotation_error(m.tip_pose(x), m.tip_pose(q)), 1e-9);
    EXPECT_TRUE(m.within_limits(x, 1e-12));
    nearest = std::min(nearest, (x - j6(q)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(nearest, 1e-9);
}

TEST(OpwUp6, UnreachablePosesGiveNoSolution) {
  IkSolutions s;
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.3, 0.8);  // beyond the 1.373 m reach
  EXPECT_EQ(up6_opw().solve(far, s), 0u);
  EXPECT_TRUE(s.empty());
  // Wrist centre on the L axis: inside the hole |c2 − k| around the shoulder.
  Eigen::Isometry3d inner = Eigen::Isometry3d::Identity();
  inner.linear() = Eigen::AngleAxisd(deg(90), Eigen::Vector3d::UnitY()).toRotationMatrix();  // any orientation
  inner.translation() = Eigen::Vector3d(0.15, 0, 0.45) + inner.linear() * Eigen::Vector3d(0, 0, 0.235);
  EXPECT_EQ(up6_opw().solve(inner, s), 0u);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(up6_opw().solve(nan, s), 0u);
  // Reachable in space but not within these (narrow) limits.
  const Joints6 lo = Joints6::Constant(-0.1), hi = Joints6::Constant(0.1);
  const OpwKinematics narrow(up6_opw().parameters(), lo, hi);
  EXPECT_EQ(narrow.solve(up6().tip_pose(Eigen::VectorXd::Constant(6, 1.0)), s), 0u);
  EXPECT_GT(narrow.solve(up6().tip_pose(Eigen::VectorXd::Constant(6, 0.05)), s), 0u);
}

TEST(OpwUp6, SingularWristStillSolves) {
  Eigen::VectorXd q(6);
  q << deg(10), deg(20), deg(-30), deg(40), 0.0, deg(50);  // B = 0: axes 4 and 6 aligned
  const Eigen::Isometry3d target = up6().tip_pose(q);
  const IkSolutions s = up6_opw().solve(target);
  ASSERT_FALSE(s.empty());
  bool combined = false;
  for (const auto& x : s) {
    EXPECT_LT(test::position_error(up6().tip_pose(x), target), 1e-9);
    EXPECT_LT(test::rotation_error(up6().tip_pose(x), target), 1e-9);
    // With R = 0 chosen, T carries R + T.
    if (std::abs(x[3]) < 1e-12 && std::abs(x[4]) < 1e-12 && std::abs(x[5] - deg(90)) < 1e-9) combined = true;
  }
  EXPECT_TRUE(combined);
}

/// `opw` with joint 5 free over [−π, π], so that wrist angles up to θ5 = π − 1e-12 are reachable.
OpwKinematics wrist_free(const OpwKinematics& opw) {
  Joints6 lo = opw.lower(), hi = opw.upper();
  lo[4] = -kPi;
  hi[4] = kPi;
  return OpwKinematics(opw.parameters(), lo, hi);
}

/// Whether canonical wrist angles u are t up to what the pose determines: the same θ4, θ5, θ6
/// (1e-6 rad) or, near a singular wrist (|sin θ5| ≤ 1e-6), the same θ5 and wrist rotation
/// Rz(θ4)·Ry(θ5)·Rz(θ6) (1e-10 rad): there θ4 is read off entries of size sin θ5 that carry the arm
/// angles' rounding (~1e-14), so it is known only to ~1e-14 / |sin θ5|, and θ6 makes up for it.
bool same_wrist(const Joints6& u, const Joints6& t) {
  const auto wrap = [](double a) { return std::abs(std::remainder(a, kTwoPi)); };
  if (wrap(u[4] - t[4]) >= 1e-6) return false;
  if (wrap(u[3] - t[3]) < 1e-6 && wrap(u[5] - t[5]) < 1e-6) return true;
  const auto wrist = [](const Joints6& a) {
    using Eigen::AngleAxisd;
    return Eigen::Matrix3d(AngleAxisd(a[3], Eigen::Vector3d::UnitZ()) * AngleAxisd(a[4], Eigen::Vector3d::UnitY()) *
                           AngleAxisd(a[5], Eigen::Vector3d::UnitZ()));
  };
  return std::abs(std::sin(t[4])) <= 1e-6 && Eigen::AngleAxisd(wrist(u).transpose() * wrist(t)).angle() <= 1e-10;
}

/// FK poses of `model` with the canonical wrist angle θ5 = theta5 and the other joints random:
/// every solution's URDF tip pose must equal the target to 1e-12 m and 1e-10 rad, and the original
/// configuration must be among them (its wrist up to what the pose determines: same_wrist()).
void near_singular_round_trip(const RobotModel& model, const OpwKinematics& opw, double theta5, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  IkSolutions sols;
  double worst_p = 0, worst_r = 0;
  int missing = 0;
  const auto& p = opw.parameters();
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q = test::random_configuration(model, rng);
    q[4] = std::remainder(p.signs[4] * (theta5 - p.offsets[4]), kTwoPi);
    const Eigen::Isometry3d target = model.tip_pose(q);
    opw.solve(target, sols);
    ASSERT_FALSE(sols.empty()) << "theta5 " << theta5 << ", q = " << q.transpose();
    bool found = false;
    for (const auto& s : sols) {
      worst_p = std::max(worst_p, test::position_error(model.tip_pose(s), target));
      worst_r = std::max(worst_r, test::rotation_error(model.tip_pose(s), target));
      const bool arm = (s.head<3>() - j6(q).head<3>()).cwiseAbs().maxCoeff() < 1e-6;
      found = found || (arm && same_wrist(opw.to_canonical(s), opw.to_canonical(j6(q))));
    }
    if (!found && ++missing < 4) ADD_FAILURE() << "theta5 " << theta5 << ": original not among " << sols.size();
  }
  EXPECT_EQ(missing, 0) << "theta5 " << theta5;
  EXPECT_LE(worst_p, 1e-12) << "theta5 " << theta5;
  EXPECT_LE(worst_r, 1e-10) << "theta5 " << theta5;
  std::ostringstream key, value;
  key << "theta5_" << theta5;
  value << std::setprecision(2) << worst_p << " m, " << worst_r << " rad";
  ::testing::Test::RecordProperty(key.str(), value.str());
}

constexpr double kNearSingularWrists[] = {0.0, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, kPi - 1e-12};

TEST(OpwUp6, NearSingularWristsReproduceThePose) {
  const OpwKinematics opw = wrist_free(up6_opw());
  std::uint64_t seed = 40;
  for (const double theta5 : kNearSingularWrists) near_singular_round_trip(up6(), opw, theta5, ++seed);
}

TEST(OpwUp6, ConstructorChecksParameters) {
  OpwParameters p = up6_opw().parameters();
  p.c2 = 0.0;
  EXPECT_THROW(OpwKinematics(p, up6_opw().lower(), up6_opw().upper()), InvalidArgument);
  p = up6_opw().parameters();
  p.signs[2] = 0;
  EXPECT_THROW(OpwKinematics(p, up6_opw().lower(), up6_opw().upper()), InvalidArgument);
  EXPECT_THROW(OpwKinematics(up6_opw().parameters(), up6_opw().upper(), up6_opw().lower()), InvalidArgument);
  OpwExtractionOptions o;
  o.flange_link = "link_s";  // before joint 6
  EXPECT_THROW(OpwKinematics::from_model(up6(), o), InvalidArgument);
}

// An OPW arm built unlike the UP6: joint 1 about -z with a rotated, offset base, a lateral offset b,
// a candle-shaped zero pose, wrist axes in other directions, and a tool off axis 6. T turns ±1.2 turns.
const char* kOddArm = R"(<robot name="odd">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/>
  <link name="l6"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.2 0" rpy="0 0 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.4" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.05 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" velocity="1" effort="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.03 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 -1"/><limit lower="-7.5" upper="7.5" velocity="1" effort="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.01 0.02 0.05" rpy="0.1 0.2 0.3"/></joint>
</robot>)";

TEST(OpwOddArm, ExtractsAndRoundTrips) {
  const RobotModel m = RobotModel::parse(kOddArm, "odd.urdf");
  const auto k = OpwKinematics::from_model(m);
  ASSERT_TRUE(k.has_value()) << OpwKinematics::why_not_opw(m);
  EXPECT_NEAR(std::abs(k->parameters().b), 0.05, 1e-12);
  EXPECT_NEAR(k->parameters().c2, 0.5, 1e-12);
  EXPECT_NEAR(k->parameters().c3, 0.55, 1e-12);
  EXPECT_NEAR(std::abs(k->parameters().a2), 0.03, 1e-12);
  round_trip(m, *k, 2000, 99);
}

TEST(OpwOddArm, NearSingularWristsReproduceThePose) {
  const RobotModel m = RobotModel::parse(kOddArm, "odd.urdf");
  const OpwKinematics opw = wrist_free(*OpwKinematics::from_model(m));
  std::uint64_t seed = 50;
  for (const double theta5 : kNearSingularWrists) near_singular_round_trip(m, opw, theta5, ++seed);
}

TEST(OpwOddArm, NonOpwChainsAreRecognised) {
  std::string offset_wrist = kOddArm;
  // Move axis 5 off axis 4: no spherical wrist any more.
  offset_wrist.replace(offset_wrist.find("<origin xyz=\"0 0 0.35\""), 22, "<origin xyz=\"0 0.02 0.35\"");
  const RobotModel m = RobotModel::parse(offset_wrist, "offset.urdf");
  EXPECT_FALSE(OpwKinematics::from_model(m).has_value());
  EXPECT_EQ(OpwKinematics::why_not_opw(m), "axes 4 and 5 do not intersect (no spherical wrist): they pass 0.02 m apart");
  // Axis 2 rolled by 1 mrad: the refusal says by how much.
  std::string tilted = kOddArm;
  tilted.replace(tilted.find("<origin xyz=\"0.05 0 0.4\" rpy=\"0 0 0\""), 36, "<origin xyz=\"0.05 0 0.4\" rpy=\"0.001 0 0\"");
  EXPECT_EQ(OpwKinematics::why_not_opw(RobotModel::parse(tilted, "tilted.urdf")),
            "axis 2 is 0.001 rad from perpendicular to axis 1");
  RobotModelOptions five;
  five.tip = "l5";
  EXPECT_NE(OpwKinematics::why_not_opw(RobotModel::parse(kOddArm, "odd.urdf", five)).find("5 active joints"),
            std::string::npos);
}

}  // namespace
}  // namespace garrt::robot
