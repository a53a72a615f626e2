// RobotModel: URDF loading, forward kinematics against hand-computed poses and the DH oracle,
// Jacobian, passive joints, and bad input.

#include "garrt/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include <random>

#include "garrt/error.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

using test::deg;

class Up6 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new RobotModel(RobotModel::load(test::up6_urdf())); }
  static void TearDownTestSuite() { delete model_; }
  static const RobotModel& m() { return *model_; }
  static Eigen::VectorXd q(std::initializer_list<double> degrees) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(degrees.size()));
    Eigen::Index i = 0;
    for (double d : degrees) v[i++] = deg(d);
    return v;
  }
  static RobotModel* model_;
};
RobotModel* Up6::model_ = nullptr;

TEST_F(Up6, LoadsTheChainJointsAndLimits) {
  EXPECT_EQ(m().name(), "motoman_up6");
  ASSERT_EQ(m().dof(), 6u);
  EXPECT_EQ(m().active_joint_names(),
            (std::vector<std::string>{"joint_s", "joint_l", "joint_u", "joint_r", "joint_b", "joint_t"}));
  EXPECT_EQ(m().tip_name(), "tcp");
  EXPECT_EQ(m().links()[static_cast<std::size_t>(m().root_link())].name, "base_link");
  const double lower[] = {-170, -90, -170, -180, -135, -350}, upper[] = {170, 155, 190, 180, 135, 350};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(m().active_joint(i).lower, deg(lower[i]), 1e-15) << i;
    EXPECT_NEAR(m().active_joint(i).upper, deg(upper[i]), 1e-15) << i;
    EXPECT_GT(m().active_joint(i).max_velocity, 0.0);
  }
  // The fingers are passive, the right one mimics the left.
  const auto& fl = m().joints()[static_cast<std::size_t>(m().find_joint("finger_left_joint"))];
  const auto& fr = m().joints()[static_cast<std::size_t>(m().find_joint("finger_right_joint"))];
  EXPECT_EQ(fl.type, JointType::kPrismatic);
  EXPECT_GE(fl.passive_index, 0);
  EXPECT_EQ(fr.mimic, "finger_left_joint");
  EXPECT_GT(fl.line, 0);
  // Collision primitives came through.
  const auto& palm = m().links()[static_cast<std::size_t>(m().link_index("gripper_palm"))];
  ASSERT_EQ(palm.collision.size(), 1u);
  EXPECT_TRUE(std::get<shape::Box>(palm.collision[0].geometry).size.isApprox(Eigen::Vector3d(0.046, 0.15, 0.07)));
  EXPECT_EQ(m().links()[static_cast<std::size_t>(m().link_index("link_s"))].collision.size(), 2u);
}

// Hand-computed TCP poses (docs/robot.md): S at the origin, L axis at (0.15, 0, 0.45), U 0.57 above
// it, R axis 0.13 above U, wrist centre 0.64 along the forearm, flange 0.095 and TCP 0.14 further.
struct HandCase {
  std::vector<double> q_deg;
  Eigen::Vector3d p;
  Eigen::Matrix3d r;  // columns: TCP x, y, z in the base frame
};

TEST_F(Up6, ForwardKinematicsMatchesHandComputedPoses) {
  auto cols = [](Eigen::Vector3d x, Eigen::Vector3d y, Eigen::Vector3d z) {
    Eigen::Matrix3d r;
    r << x, y, z;
    return r;
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const std::vector<HandCase> cases = {
      // Zero: tool along +x at the height of the R axis; flange x points down.
      {{0, 0, 0, 0, 0, 0}, {0.15 + 0.64 + 0.095 + 0.14, 0, 0.45 + 0.57 + 0.13}, cols(-Z, Y, X)},
      // S = 90: everything turned a quarter about z.
      {{90, 0, 0, 0, 0, 0}, {0, 1.025, 1.15}, cols(-Z, -X, Y)},
      // L = 90: upper arm horizontal forwards, forearm pointing down, its offset now along +x.
      {{0, 90, 0, 0, 0, 0}, {0.15 + 0.57 + 0.13, 0, 0.45 - 0.64 - 0.235}, cols(-X, Y, -Z)},
      // U = 90: forearm raised upright, offset pointing backwards.
      {{0, 0, 90, 0, 0, 0}, {0.15 - 0.13, 0, 0.45 + 0.57 + 0.64 + 0.235}, cols(X, Y, Z)},
      // B = -90: tool pointing down from the wrist centre.
      {{0, 0, 0, 0, -90, 0}, {0.79, 0, 1.15 - 0.235}, cols(-X, Y, -Z)},
      // R = 90, B = -90: the wrist bends sideways, tool along +y.
      {{0, 0, 0, 90, -90, 0}, {0.79, 0.235, 1.15}, cols(-X, Z, Y)},
      // T = 90 at zero: TCP in place, rotated a quarter about the tool axis.
      {{0, 0, 0, 0, 0, 90}, {1.025, 0, 1.15}, cols(Y, Z, X)},
  };
  for (const auto& c : cases) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = deg(c.q_deg[static_cast<std::size_t>(i)]);
    const Eigen::Isometry3d t = m().tip_pose(q);
    EXPECT_LT((t.translation() - c.p).norm(), 1e-12) << "q = " << q.transpose() << "\n" << t.translation().transpose();
    EXPECT_LT((t.linear() - c.r).norm(), 1e-12) << "q = " << q.transpose() << "\n" << t.linear();
  }
}

TEST_F(Up6, ForwardKinematicsMatchesTheModifiedDhOracle) {
  struct Row {
    double q[6], r[9], p[3];
  };
  const Row rows[] = {
#include "fk_oracle.inc"
  };
  for (const auto& row : rows) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = deg(row.q[i]);
    const Eigen::Isometry3d t = m().tip_pose(q);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(row.r);
    EXPECT_LT((t.translation() - Eigen::Vector3d(row.p[0], row.p[1], row.p[2])).norm(), 1e-12) << q.transpose();
    EXPECT_LT((t.linear() - r).norm(), 1e-12) << q.transpose();
  }
}

TEST_F(Up6, AllLinkPosesAgreeWithLinkPose) {
  std::mt19937_64 rng(7);
  std::vector<Eigen::Isometry3d> poses;
  for (int n = 0; n < 50; ++n) {
    const Eigen::VectorXd q = test::random_configuration(m(), rng);
    m().forward_kinematics(q, poses);
    ASSERT_EQ(poses.size(), m().links().size());
    for (std::size_t l = 0; l < poses.size(); ++l) {
      EXPECT_TRUE(poses[l].isApprox(m().link_pose(q, static_cast<int>(l)), 1e-14));
    }
  }
}

TEST_F(Up6, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (int n = 0; n < 20; ++n) {
    const Eigen::VectorXd q = test::random_configuration(m(), rng);
    const Eigen::MatrixXd j = m().jacobian(q, m().tip_link());
    const Eigen::Isometry3d t0 = m().tip_pose(q);
    for (int c = 0; c < 6; ++c) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      const Eigen::Isometry3d tp = m().tip_pose(qp), tm = m().tip_pose(qm);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::AngleAxisd d(tp.linear() * tm.linear().transpose());
      const Eigen::Vector3d w = d.angle() * d.axis() / (2 * h);
      EXPECT_LT((j.block<3, 1>(0, c) - v).norm(), 1e-7);
      EXPECT_LT((j.block<3, 1>(3, c) - w).norm(), 1e-7);
    }
    (void)t0;
  }
}

TEST_F(Up6, PassiveFingerJointsMoveTheFingersAndMimic) {
  RobotModel g = m();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  g.set_passive_position("finger_left_joint", 0.02);
  EXPECT_DOUBLE_EQ(g.passive_position("finger_right_joint"), 0.02);
  const Eigen::Isometry3d flange = g.link_pose(q, g.link_index("flange"));
  const Eigen::Vector3d left = flange.inverse() * g.link_pose(q, g.link_index("finger_left")).translation();
  const Eigen::Vector3d right = flange.inverse() * g.link_pose(q, g.link_index("finger_right")).translation();
  EXPECT_NEAR(left.y(), 0.02, 1e-15);
  EXPECT_NEAR(right.y(), -0.02, 1e-15);
  EXPECT_NEAR(left.z(), 0.07, 1e-15);
  EXPECT_THROW(g.set_passive_position("finger_left_joint", 0.051), InvalidArgument);   // beyond the stroke
  EXPECT_THROW(g.set_passive_position("finger_right_joint", 0.01), InvalidArgument);   // mimics
  EXPECT_THROW(g.set_passive_position("joint_s", 0.1), InvalidArgument);               // active
  EXPECT_THROW(g.set_passive_position("no_such_joint", 0.1), InvalidArgument);
  g.set_passive_to_lower_limits();
  EXPECT_DOUBLE_EQ(g.passive_position("finger_left_joint"), 0.0);
}

TEST_F(Up6, LimitsAndFileUnits) {
  EXPECT_TRUE(m().within_limits(q({0, 0, 0, 0, -90, 0})));
  EXPECT_TRUE(m().within_limits(q({170, 155, 190, 180, 135, 350})));
  EXPECT_FALSE(m().within_limits(q({0, 156, 0, 0, 0, 0})));
  EXPECT_EQ(m().first_violated_limit(q({0, 0, -171, 0, 0, 0})), 2);
  EXPECT_FALSE(m().within_limits(Eigen::VectorXd::Zero(5)));
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(6);
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m().first_violated_limit(nan), 3);
  Eigen::VectorXd d(6);
  d << 10, 20, 30, 40, 50, 60;
  EXPECT_TRUE(from_file_units(m(), d).isApprox(q({10, 20, 30, 40, 50, 60}), 1e-15));
  EXPECT_TRUE(to_file_units(m(), from_file_units(m(), d)).isApprox(d, 1e-14));
  EXPECT_THROW(from_file_units(m(), Eigen::VectorXd::Zero(3)), InvalidArgument);
  EXPECT_THROW(m().link_pose(Eigen::VectorXd::Zero(3), 0), InvalidArgument);
  EXPECT_THROW(m().link_index("nope"), InvalidArgument);
}

// A continuous joint is planned within [-180 deg, 180 deg]: a value outside was accepted as a start
// and then every run was invalid_start.
TEST(RobotModelLoad, ContinuousJointsAreLimitedToTheirPlanningRange) {
  const RobotModel m = RobotModel::parse(
      test::replaced(test::read_text(test::up6_urdf()), R"(<joint name="joint_t" type="revolute">)",
                     R"(<joint name="joint_t" type="continuous">)"),
      "cont.urdf");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[5] = kPi;
  EXPECT_TRUE(m.within_limits(q));
  q[5] = deg(270);
  EXPECT_FALSE(m.within_limits(q));
  EXPECT_EQ(m.first_violated_limit(q), 5);
  q[5] = 1e300;
  EXPECT_EQ(m.first_violated_limit(q), 5);
}

TEST(RobotModelLoad, ExplicitTipShortensTheChain) {
  RobotModelOptions o;
  o.tip = "link_b";
  const RobotModel m = RobotModel::load(test::up6_urdf(), o);
  EXPECT_EQ(m.dof(), 5u);
  EXPECT_EQ(m.tip_name(), "link_b");
}

// ---- bad input: every message names the file, a line and the element/field --------------------

std::string parse_error(const std::string& xml, const RobotModelOptions& o = {}) {
  try {
    RobotModel::parse(xml, "bad.urdf", o);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotModelLoad, MalformedXmlNamesTheLine) {
  const std::string e = parse_error("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
  EXPECT_NE(e.find("bad.urdf:"), std::string::npos) << e;
  EXPECT_NE(e.find("XML"), std::string::npos) << e;
  EXPECT_EQ(parse_error("").find("bad.urdf:"), 0u);
  EXPECT_NE(parse_error("<notrobot/>").find("no <robot> element"), std::string::npos);
}

TEST(RobotModelLoad, UrdfdomErrorsAreLocated) {
  // A revolute joint without <limit>: urdfdom rejects it; the message points at the joint's line.
  const std::string xml = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
  </joint>
</robot>)";
  const std::string e = parse_error(xml);
  EXPECT_NE(e.find("bad.urdf:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("URDF"), std::string::npos) << e;
  // A joint naming a link that does not exist.
  const std::string xml2 = R"(<robot name="r">
  <link name="a"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint>
</robot>)";
  // The message names the missing link first, then the joint: located at the joint (it said :1).
  EXPECT_EQ(parse_error(xml2).rfind("bad.urdf:3: URDF: ", 0), 0u) << parse_error(xml2);
}

// A cycle that leaves no root was "bad.urdf:1: URDF: Failed to find root link: No root link found".
TEST(RobotModelLoad, ACycleOfJointsNamesItsLinks) {
  const std::string xml = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="ca" type="fixed"><parent link="c"/><child link="a"/></joint>
</robot>)";
  EXPECT_EQ(parse_error(xml),
            "bad.urdf:5: joint 'ab': kinematic loop: links a -> b -> c -> a form a cycle, and every link is the child "
            "of a joint: no root link");
}

TEST(RobotModelLoad, ANumberThatIsNotFiniteNamesItsLineAndJoint) {
  // urdfdom's own message names neither: "bad.urdf:1: URDF: lower value (nan) is not a valid float".
  const std::string xml = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j2" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="nan" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>)";
  EXPECT_EQ(parse_error(xml), "bad.urdf:6: joint 'j2': <limit> lower: not a finite number: 'nan'");
  std::string origin = xml;
  origin.replace(origin.find("<axis xyz=\"0 0 1\"/>"), 19, "<origin xyz=\"0 inf 0\"/>");
  origin.replace(origin.find("nan"), 3, "-1");
  EXPECT_EQ(parse_error(origin), "bad.urdf:5: joint 'j2': <origin> xyz: not a finite number: 'inf'");
  // Two numbers for three were reported at the <robot> line by urdfdom's "Parser found 2 elements".
  std::string two = origin;
  two.replace(two.find("0 inf 0"), 7, "0.455 0");
  EXPECT_EQ(parse_error(two), "bad.urdf:5: joint 'j2': <origin> xyz: needs 3 numbers, got 2: '0.455 0'");
  // 1e300 m surfaced as a gripper "not at the TCP offset"; 1e7 rad is no angle either.
  std::string huge = origin;
  huge.replace(huge.find("0 inf 0"), 7, "1e300 0 0");
  EXPECT_EQ(parse_error(huge), "bad.urdf:5: joint 'j2': <origin> xyz: 1e300 is beyond ±1e6 (m or rad)");
  huge.replace(huge.find("xyz=\"1e300 0 0\""), 15, "rpy=\"0 1e7 0\"");
  EXPECT_EQ(parse_error(huge), "bad.urdf:5: joint 'j2': <origin> rpy: 1e7 is beyond ±1e6 (m or rad)");
}

TEST(RobotModelLoad, ATruncatedFileNamesItsLastLine) {
  // TinyXML gives no row for an error at the end of the text: it was reported as line 0.
  const std::string xml = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"fixed\"><limit lower=\"-3\" upper=";
  EXPECT_EQ(parse_error(xml).rfind("bad.urdf:3: XML: ", 0), 0u) << parse_error(xml);
  EXPECT_NE(parse_error(xml).find("(at the end of the file)"), std::string::npos) << parse_error(xml);
  EXPECT_EQ(parse_error(xml + "\n").rfind("bad.urdf:0:", 0), std::string::npos) << parse_error(xml + "\n");
}

TEST(RobotModelLoad, UnsupportedGeometryAndLimitsAreRejected) {
  const std::string mesh = R"(<robot name="r">
  <link name="a"/>
  <link name="b">
    <collision><geometry><mesh filename="b.stl"/></geometry></collision>
  </link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>)";
  const std::string e = parse_error(mesh);
  // parse() has no folder to find a relative mesh name in (load() uses the URDF's; tests/robot/test_urdf_mesh.cpp).
  EXPECT_NE(e.find("bad.urdf:4: link 'b': collision: mesh: filename 'b.stl': a relative mesh file name needs the URDF's folder"),
            std::string::npos)
      << e;

  const std::string inverted = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="-1" velocity="1" effort="1"/>
  </joint>
</robot>)";
  const std::string e2 = parse_error(inverted);
  EXPECT_NE(e2.find("bad.urdf:6: joint 'j': limit: need finite lower <= upper"), std::string::npos) << e2;

  // A <limit> without lower and upper is URDF's 0, 0: the joint was locked and the planner later
  // said "object unreachable".
  for (const char* type : {"revolute", "prismatic"}) {
    const std::string locked = std::string(R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type=")") + type + R"(">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit velocity="1" effort="1"/>
  </joint>
</robot>)";
    const std::string e3 = parse_error(locked);
    EXPECT_NE(e3.find("bad.urdf:6: joint 'j': limit: lower = upper = 0 locks this joint of the chain"), std::string::npos)
        << e3;
  }
  // Off the chain (a sensor's joint, Gazebo's trick against lumping) a locked joint is allowed, and
  // so is a plain URDF that declares xmlns:xacro.
  const std::string off_chain = R"(<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a"/>
  <link name="b"/>
  <link name="camera"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <joint name="camera_joint" type="revolute">
    <parent link="a"/><child link="camera"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0" velocity="1" effort="1"/>
  </joint>
</robot>)";
  RobotModelOptions to_b;
  to_b.tip = "b";
  EXPECT_NO_THROW(RobotModel::parse(off_chain, "ok.urdf", to_b));
  const std::string xacro = R"(<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="pi" value="3.14159265358979"/>
  <link name="a"/>
</robot>)";
  EXPECT_NE(parse_error(xacro).find("bad.urdf:2: xacro:property: an unexpanded xacro file"), std::string::npos)
      << parse_error(xacro);
  const std::string property = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-${pi}" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>)";
  EXPECT_NE(parse_error(property).find("bad.urdf:6: limit: an unexpanded xacro file"), std::string::npos)
      << parse_error(property);

  const std::string planar = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="planar"><parent link="a"/><child link="b"/></joint>
</robot>)";
  EXPECT_NE(parse_error(planar).find("bad.urdf:4: joint 'j': type"), std::string::npos) << parse_error(planar);

  const std::string zero_box = R"(<robot name="r">
  <link name="a"><collision><geometry><box size="0 1 1"/></geometry></collision></link>
</robot>)";
  EXPECT_NE(parse_error(zero_box).find("bad.urdf:2: link 'a': collision: geometry: box size"), std::string::npos)
      << parse_error(zero_box);
}

// A revolute limit of ±1e15 rad was accepted; IK then returned poses 0.13 m off and OMPL refused its
// joint box with a message naming nothing. Up to 100 turns is accepted.
TEST(RobotModelLoad, RevoluteLimitsBeyondAHundredTurnsAreRefused) {
  auto urdf = [](const std::string& type, const std::string& limit) {
    return R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type=")" + type + R"(">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper=")" + limit + R"(" velocity="1" effort="1"/>
  </joint>
</robot>)";
  };
  EXPECT_EQ(parse_error(urdf("revolute", "628.3")), "(no error)");
  EXPECT_EQ(parse_error(urdf("prismatic", "1000")), "(no error)");
  const std::string e = parse_error(urdf("revolute", "1e15"));
  EXPECT_NE(e.find("bad.urdf:6: joint 'j': limit: lower -1, upper 1e+15: beyond the ±628.319 rad (100 turns)"),
            std::string::npos) << e;
}

TEST(RobotModelLoad, ErrorsUrdfdomOnlyLogsStillReject) {
  // urdfdom drops a <collision> whose box size it cannot parse and returns a model: we refuse it.
  const std::string bad_size = R"(<robot name="r">
  <link name="a"><collision><geometry><box size="1 x 1"/></geometry></collision></link>
</robot>)";
  const std::string e = parse_error(bad_size);  // (now refused before urdfdom, naming the link)
  EXPECT_EQ(e, "bad.urdf:2: link 'a': <box> size: not a finite number: 'x'");
  const std::string no_length = R"(<robot name="r">
  <link name="a"><collision><geometry><cylinder radius="1"/></geometry></collision></link>
</robot>)";
  const std::string e2 = parse_error(no_length);
  EXPECT_EQ(e2.rfind("bad.urdf:", 0), 0u) << e2;
  EXPECT_NE(e2.find("URDF"), std::string::npos) << e2;
  // '%' would reach urdfdom's printf formats: refused up front, with its line.
  const std::string percent = "<robot name=\"r\">\n  <link name=\"a\"><collision><geometry><box size=\"1 %n 1\"/>"
                              "</geometry></collision></link>\n</robot>";
  EXPECT_NE(parse_error(percent).find("bad.urdf:2: box.size: '%' is not allowed"), std::string::npos) << parse_error(percent);
}

TEST(RobotModelLoad, UnknownTipNamesTheLinks) {
  RobotModelOptions o;
  o.tip = "tool9";
  std::string e;
  try {
    RobotModel::load(test::up6_urdf(), o);
  } catch (const ParseError& ex) {
    e = ex.what();
  }
  EXPECT_NE(e.find("up6.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("tip: unknown link 'tool9'"), std::string::npos) << e;
  EXPECT_NE(e.find("link_s"), std::string::npos) << e;
}

TEST(RobotModelLoad, AmbiguousTipAsksForAName) {
  const std::string tree = R"(<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="c"/></joint>
</robot>)";
  EXPECT_NE(parse_error(tree).find("name the tip link"), std::string::npos) << parse_error(tree);
}

TEST(RobotModelLoad, MissingFileIsAnIoError) {
  EXPECT_THROW(RobotModel::load("/nonexistent/robot.urdf"), IoError);
}

// Issue 15: a kinematic loop used to grow the active-joint list until bad_alloc.
TEST(RobotModelLoad, KinematicLoopIsRefusedNamingTheFile) {
  // a -> b -> c -> b: link b has two parents.
  const std::string second_parent = R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)";
  const std::string e = parse_error(second_parent);
  EXPECT_NE(e.find("bad.urdf:"), std::string::npos) << e;
  EXPECT_NE(e.find("joint 'j3': child: link 'b' is already the child of joint 'j1' (a kinematic loop"),
            std::string::npos) << e;
  // a; b -> c -> b, detached from the root a.
  const std::string detached = R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="c"/><link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j3" type="fixed"><parent link="c"/><child link="tcp"/></joint>
</robot>)";
  const std::string d = parse_error(detached);
  EXPECT_NE(d.find("bad.urdf:"), std::string::npos) << d;
  EXPECT_NE(d.find("kinematic loop: links b -> c -> b form a cycle not connected to the root link 'a'"),
            std::string::npos) << d;
}

TEST(RobotModel, SixRevoluteCheckNamesTheJoints) {
  EXPECT_EQ(why_not_six_revolute(RobotModel::load(test::up6_urdf())), "");
  RobotModelOptions o;
  o.tip = "link_b";
  const std::string five = why_not_six_revolute(RobotModel::load(test::up6_urdf(), o));
  EXPECT_NE(five.find("the chain base_link -> link_b has 5 moving joints (joint_s, joint_l, joint_u, joint_r, joint_b)"),
            std::string::npos) << five;
}

}  // namespace
}  // namespace garrt::robot
