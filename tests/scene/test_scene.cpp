// Scene files: the five shipped scenes (start free, mug reachable), and bad input naming file,
// line and field.

#include "garrt/scene/scene.hpp"
#include "garrt/scene/scene_file.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "garrt/error.hpp"
#include "garrt/robot/opw_kinematics.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::scene {
namespace {

using test::deg;

/// Candidate grasps of the mug in its object frame (TCP poses): 5 handle grasps (approach towards
/// the body, tilted in the handle plane, jaws either side of the handle) and 24 rim grasps (from
/// above, one finger inside the cup, tilted outwards by 0 or 30 degrees).
std::vector<std::pair<std::string, Eigen::Isometry3d>> candidate_grasps(const grasp::Mug& mug) {
  std::vector<std::pair<std::string, Eigen::Isometry3d>> out;
  const auto& d = mug.dimensions();
  for (double beta : {-60.0, -30.0, 0.0, 30.0, 60.0}) {
    // Gripper axes in the object frame: z (approach) = −x turned by beta about y, y (closing) = y.
    const Eigen::Matrix3d tilt = Eigen::AngleAxisd(deg(beta), Eigen::Vector3d::UnitY()).toRotationMatrix();
    Eigen::Matrix3d r;
    r.col(2) = tilt * -Eigen::Vector3d::UnitX();
    r.col(1) = Eigen::Vector3d::UnitY();
    r.col(0) = r.col(1).cross(r.col(2));
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = mug.handle_point(0.0);
    out.emplace_back("handle " + std::to_string(static_cast<int>(beta)), t);
  }
  const double mid = d.outer_radius - 0.5 * d.wall;
  for (int k = 0; k < 12; ++k) {
    for (double gamma : {0.0, 30.0}) {
      const double psi = deg(30.0 * k);
      const Eigen::Vector3d radial(std::cos(psi), std::sin(psi), 0.0), tangent(-std::sin(psi), std::cos(psi), 0.0);
      const Eigen::Matrix3d lean = Eigen::AngleAxisd(deg(gamma), tangent).toRotationMatrix();
      Eigen::Matrix3d r;
      r.col(2) = lean * -Eigen::Vector3d::UnitZ();  // approach down, leaning outwards
      r.col(1) = lean * radial;                     // jaws close radially across the wall
      r.col(0) = r.col(1).cross(r.col(2));
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = r;
      t.translation() = Eigen::Vector3d(mid * radial.x(), mid * radial.y(), d.height - 0.012);
      out.emplace_back("rim " + std::to_string(30 * k) + "/" + std::to_string(static_cast<int>(gamma)), t);
    }
  }
  return out;
}

/// Names of the candidate grasps with at least one collision-free IK solution in the scene.
std::vector<std::string> open_grasps(const Scene& scene) {
  const auto opw = robot::OpwKinematics::from_model(scene.robot);
  EXPECT_TRUE(opw.has_value());
  CollisionWorld world(scene);
  std::vector<std::string> open;
  robot::IkSolutions sols;
  for (const auto& [name, object_T_tcp] : candidate_grasps(scene.object->model.mug())) {
    const Eigen::Isometry3d base_T_tcp = scene.world_T_base.inverse() * scene.object->world_T_object * object_T_tcp;
    opw->solve(base_T_tcp, sols);
    for (const auto& q : sols) {
      if (!world.in_collision(q)) {
        open.push_back(name);
        break;
      }
    }
  }
  return open;
}

class ShippedScene : public ::testing::TestWithParam<int> {};

TEST_P(ShippedScene, LoadsWithAFreeStartAndAReachableMug) {
  const Scene s = load_scene(test::scene_file(GetParam()));
  EXPECT_EQ(s.name, "env" + std::to_string(GetParam()));
  ASSERT_EQ(s.robot.dof(), 6u);
  EXPECT_TRUE(s.robot.within_limits(s.start));
  EXPECT_NEAR(s.start[4], deg(-90), 1e-15);
  ASSERT_TRUE(s.gripper.has_value());
  EXPECT_DOUBLE_EQ(s.gripper_opening, 0.10);
  EXPECT_DOUBLE_EQ(s.robot.passive_position("finger_left_joint"), 0.05);
  ASSERT_TRUE(s.object.has_value());
  EXPECT_EQ(s.object->name, "mug");
  EXPECT_EQ(s.object->density_path.filename(), "density.json");
  EXPECT_EQ(s.object->graspmap_path.filename(), "graspmap.csv");
  // The mug stands on the table top.
  EXPECT_NEAR(s.object->world_T_object.translation().z(), 0.40, 1e-12);

  CollisionWorld world(s);
  EXPECT_FALSE(world.in_collision(s.start));
  EXPECT_GT(world.clearance(s.start), 0.01);
  const auto open = open_grasps(s);
  std::string list;
  for (const auto& n : open) list += n + "; ";
  ::testing::Test::RecordProperty("open_grasps", std::to_string(open.size()));
  ::testing::Test::RecordProperty("open_grasp_names", list);
  EXPECT_GE(open.size(), 1u) << "env" << GetParam() << ": the mug cannot be grasped from any candidate";
  std::cout << "env" << GetParam() << ": " << open.size() << " of 29 candidate grasps open: " << list << '\n';
}

INSTANTIATE_TEST_SUITE_P(Env, ShippedScene, ::testing::Values(1, 2, 3, 4, 5));

TEST(ShippedScenes, ClutterClosesApproaches) {
  std::map<int, std::size_t> open;
  for (int e = 1; e <= 5; ++e) open[e] = open_grasps(load_scene(test::scene_file(e))).size();
  // env1 has no obstacles; env5 leaves only a few approaches.
  EXPECT_GE(open[1], 20u);
  for (int e = 2; e <= 5; ++e) EXPECT_LT(open[e], open[1]) << e;
  EXPECT_LE(open[5], 5u);
  EXPECT_LT(open[5], open[2]);
  EXPECT_LT(open[5], open[3]);
  EXPECT_LT(open[5], open[4]);
}

// ---- bad input ------------------------------------------------------------------------------------

class BadScene : public ::testing::Test {
 protected:
  BadScene() : dir_("scene") {}
  /// Writes a scene with the bundled robot, gripper and mug, plus `extra` YAML lines, and returns
  /// the ParseError message of loading it ("(no error)" if it loads).
  std::string error_of(const std::string& text) const {
    const std::string path = dir_.write("bad.yaml", text);
    try {
      load_scene(path);
    } catch (const ParseError& e) {
      return e.what();
    }
    return "(no error)";
  }
  static std::string robot() {
    return "robot: { urdf: " + test::up6_urdf() + " }\ngripper: { model: " + test::up6_gripper() + " }\n";
  }
  static std::string good_tail() { return "start: [0, 0, 0, 0, -90, 0]\n"; }
  test::TempDir dir_;
};

TEST_F(BadScene, AValidMinimalSceneLoads) {
  EXPECT_EQ(error_of(robot() + good_tail()), "(no error)");
  const Scene s = load_scene((dir_.path() / "bad.yaml").string());
  EXPECT_FALSE(s.object.has_value());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.name, "bad");
}

TEST_F(BadScene, MalformedYaml) {
  const std::string e = error_of(robot() + "start: [0, 0, 0\nobstacles: {\n");
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML"), std::string::npos) << e;
  EXPECT_NE(error_of("").find("bad.yaml:1: document: empty file"), std::string::npos) << error_of("");
  EXPECT_NE(error_of("- a\n- b\n").find("expected a mapping"), std::string::npos);
}

// An alias inside the node it names made a cycle that the readers' walks followed until the stack
// overflowed (segmentation fault); nested aliases expanding exponentially ("billion laughs", 7 levels
// of 10 in 419 bytes: 14 s, 8 levels: no end). Both are refused at their line, at once; ordinary
// aliases still work.
TEST_F(BadScene, CyclicAndExplodingAliasesAreRefusedAtTheirLine) {
  const std::string cycle = error_of(robot() + "description: &d [*d]\n" + good_tail());
  EXPECT_NE(cycle.find("bad.yaml:3: YAML: an alias inside the node it refers to (a cycle)"), std::string::npos) << cycle;
  EXPECT_NE(error_of("a: &a {b: [1, *a]}\n").find("bad.yaml:1: YAML: an alias inside the node it refers to"), std::string::npos);
  std::string laughs = "x0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    laughs += "x" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) laughs += (k ? ", *a" : "*a") + std::to_string(i - 1);
    laughs += "]\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string big = error_of(laughs + robot() + good_tail());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_NE(big.find("bad.yaml:5: YAML: the document, its aliases expanded, has more than 100000 nodes"), std::string::npos) << big;
  // Aliases that expand to a few nodes are YAML as usual (a box's size given once).
  const std::string shared = robot() + "start: [0, 0, 0, 0, -90, 0]\nobstacles:\n"
                             "  - { name: a, box: &size [0.1, 0.1, 0.1], pose: { xyz: [1.5, 0, 0] } }\n"
                             "  - { name: b, box: *size, pose: { xyz: [1.5, 0.5, 0] } }\n";
  EXPECT_EQ(error_of(shared), "(no error)");
}

// A NUL gave "YAML: unknown escape character: 1" (yaml-cpp reads the text up to it), a 0x04 in a
// quoted string a message with the raw byte in it. Control bytes are refused at their line first.
TEST_F(BadScene, ControlBytesAreRefusedAtTheirLine) {
  for (const char c : {'\0', '\x04', '\x1b', '\x7f'}) {
    const std::string e = error_of(robot() + "name: \"a" + std::string(1, c) + "b\"\n" + good_tail());
    EXPECT_NE(e.find("bad.yaml:3: YAML: control byte 0x"), std::string::npos) << int(c) << ": " << e;
    EXPECT_NE(e.find("at column 9"), std::string::npos) << e;
    for (const char b : e) EXPECT_TRUE(static_cast<unsigned char>(b) >= 0x20 && b != 0x7f) << e;
  }
  // Tab, CR and LF are not refused.
  EXPECT_EQ(error_of(robot() + "description: \"a\tb\"\r\nstart: [0, 0, 0, 0, -90, 0]\r\n"), "(no error)");
  // A YAML escape puts a control character into a value or key: the message shows it as \xhh.
  const std::string key = error_of("robot: { urdf: " + test::up6_urdf() + ", \"bs\\e[31mae\\0x\": {} }\n" + good_tail());
  EXPECT_NE(key.find("bad.yaml:1: robot.bs\\x1b[31mae\\0x: unknown field"), std::string::npos) << key;
  for (const char b : key) EXPECT_TRUE(static_cast<unsigned char>(b) >= 0x20 && b != 0x7f) << key;
  // UTF-16 (a byte-order mark, then NULs between the characters) is named as such.
  const std::string utf16 = error_of(std::string("\xff\xfer\0o\0", 6) + robot() + good_tail());
  EXPECT_NE(utf16.find("bad.yaml:1: YAML: the file is UTF-16 or UTF-32"), std::string::npos) << utf16;
}

TEST_F(BadScene, MissingAndUnknownFields) {
  EXPECT_NE(error_of(good_tail()).find("bad.yaml:1: robot: missing"), std::string::npos) << error_of(good_tail());
  EXPECT_NE(error_of(robot()).find("start: missing"), std::string::npos);
  const std::string e = error_of(robot() + good_tail() + "obstacle: []\n");
  EXPECT_NE(e.find("bad.yaml:4: obstacle: unknown field"), std::string::npos) << e;
  const std::string e2 = error_of("robot: { urdf: " + test::up6_urdf() + ", bsae: {} }\n" + good_tail());
  EXPECT_NE(e2.find("bad.yaml:1: robot.bsae: unknown field"), std::string::npos) << e2;
}

TEST_F(BadScene, BrokenReferencedFilesNameBothFiles) {
  const std::string missing = error_of("robot: { urdf: nowhere.urdf }\n" + good_tail());
  EXPECT_NE(missing.find("bad.yaml:1: robot.urdf: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.urdf"), std::string::npos) << missing;
  dir_.write("broken.urdf", "<robot name=\"x\">\n<link name=\"a\">\n</robot>\n");
  const std::string broken = error_of("robot: { urdf: broken.urdf }\n" + good_tail());
  EXPECT_NE(broken.find("bad.yaml:1: robot.urdf: "), std::string::npos) << broken;
  EXPECT_NE(broken.find("broken.urdf:"), std::string::npos) << broken;
  const std::string mug = error_of(robot() + good_tail() + "object: { model: nomug.yaml }\n");
  EXPECT_NE(mug.find("bad.yaml:4: object.model: "), std::string::npos) << mug;
}

TEST_F(BadScene, UnknownLinkNames) {
  const std::string e = error_of("robot: { urdf: " + test::up6_urdf() + ", tip: hand }\n" + good_tail());
  EXPECT_NE(e.find("bad.yaml:1: robot.tip: unknown link 'hand'"), std::string::npos) << e;
  // A gripper file whose binding names a link the URDF lacks.
  dir_.write("g.yaml", "format: garrt-gripper\nversion: 1\npalm: [0.046, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\n"
                       "stroke: 0.06\ntcp: 0.14\nurdf: { mount_link: wrist_plate, finger_joints: [finger_left_joint] }\n");
  const std::string g = error_of("robot: { urdf: " + test::up6_urdf() + " }\ngripper: { model: g.yaml }\n" + good_tail());
  EXPECT_NE(g.find("bad.yaml:2: gripper.model: does not match"), std::string::npos) << g;
  EXPECT_NE(g.find("no mount link 'wrist_plate'"), std::string::npos) << g;
}

// robot.tip other than the gripper's tcp_link was taken as the TCP (grasp poses solved for the
// flange: the true TCP 0.14 m off), and a URDF without a 'tcp' link (ROS-Industrial: tool0 and
// gripper_tcp) got tool0 as its default tip.
TEST_F(BadScene, TheTipIsTheGrippersTcpLink) {
  const std::string gripper_line = "gripper: { model: " + test::up6_gripper() + " }\n";
  const std::string flange = error_of("robot: { urdf: " + test::up6_urdf() + ", tip: flange }\n" + gripper_line + good_tail());
  EXPECT_NE(flange.find("bad.yaml:1: robot.tip: 'flange' is not the gripper's tcp_link 'tcp'"), std::string::npos) << flange;
  EXPECT_EQ(error_of("robot: { urdf: " + test::up6_urdf() + ", tip: tcp }\n" + gripper_line + good_tail()), "(no error)");
  std::string urdf = test::replaced(test::read_text(test::up6_urdf()), "\"flange\"", "\"tool0\"");
  dir_.write("rosi.urdf", test::replaced(urdf, "\"tcp\"", "\"gripper_tcp\""));
  std::string gripper = test::replaced(test::read_text(test::up6_gripper()), "mount_link: flange", "mount_link: tool0");
  dir_.write("rosi.yaml", test::replaced(gripper, "tcp_link: tcp", "tcp_link: gripper_tcp"));
  EXPECT_EQ(error_of("robot: { urdf: rosi.urdf }\ngripper: { model: rosi.yaml }\n" + good_tail()), "(no error)");
  const Scene s = load_scene((dir_.path() / "bad.yaml").string());
  EXPECT_EQ(s.robot.tip_name(), "gripper_tcp");
  // Without a gripper the URDF's default tip (tool0 here) stands.
  EXPECT_EQ(load_scene(dir_.write("bare.yaml", "robot: { urdf: rosi.urdf }\n" + good_tail())).robot.tip_name(), "tool0");
  // A gripper whose tcp_link the URDF lacks is named as the gripper's mismatch.
  const std::string none = error_of("robot: { urdf: " + test::up6_urdf() + " }\ngripper: { model: rosi.yaml }\n" + good_tail());
  EXPECT_NE(none.find("bad.yaml:2: gripper.model: does not match "), std::string::npos) << none;
  EXPECT_NE(none.find("no tcp link 'gripper_tcp'"), std::string::npos) << none;
}

// A mimic finger moving the wrong way (multiplier -1) or offset (5 m) passed: the fingers were
// compared at opening 0 only (the offset threw "opening 10 m is outside [0, 0.1]", naming nothing).
TEST_F(BadScene, AMisModelledMimicFingerIsAMismatch) {
  const std::string mimic = R"(<mimic joint="finger_left_joint" multiplier="1" offset="0"/>)";
  for (const std::string bad : {R"(<mimic joint="finger_left_joint" multiplier="-1" offset="0"/>)",
                                R"(<mimic joint="finger_left_joint" multiplier="1" offset="5"/>)"}) {
    dir_.write("m.urdf", test::replaced(test::read_text(test::up6_urdf()), mimic, bad));
    const std::string e = error_of("robot: { urdf: m.urdf }\ngripper: { model: " + test::up6_gripper() + " }\n" + good_tail());
    EXPECT_NE(e.find("bad.yaml:2: gripper.model: does not match "), std::string::npos) << e;
    EXPECT_NE(e.find("finger box of 'finger_right_joint' is not where the gripper puts it at opening"), std::string::npos) << e;
  }
}

TEST_F(BadScene, StartConfiguration) {
  const std::string count = error_of(robot() + "start: [0, 0, 0]\n");
  EXPECT_NE(count.find("bad.yaml:3: start: expected 6 joint values (joint_s, joint_l, joint_u, joint_r, joint_b, joint_t), got 3"),
            std::string::npos)
      << count;
  const std::string limit = error_of(robot() + "start: [0, 160, 0, 0, -90, 0]\n");
  EXPECT_NE(limit.find("bad.yaml:3: start[1]: joint_l = 160 deg is outside its limits [-90 deg, 155 deg]"),
            std::string::npos)
      << limit;
  const std::string nan = error_of(robot() + "start: [0, .nan, 0, 0, -90, 0]\n");
  EXPECT_NE(nan.find("start[1]: not finite"), std::string::npos) << nan;
  const std::string word = error_of(robot() + "start: [0, zero, 0, 0, -90, 0]\n");
  EXPECT_NE(word.find("start[1]: not a number: 'zero'"), std::string::npos) << word;
  // A block where the gripper hangs at the start: in collision.
  const std::string hit = error_of(robot() + good_tail() +
                                   "obstacles:\n  - { name: block, box: [0.1, 0.1, 0.1], pose: { xyz: [0.79, 0, 0.93] } }\n");
  EXPECT_NE(hit.find("bad.yaml:3: start: the start configuration is in collision: "), std::string::npos) << hit;
  EXPECT_NE(hit.find("with block"), std::string::npos) << hit;
  // ... which check_start = false lets through.
  SceneLoadOptions o;
  o.check_start = false;
  EXPECT_NO_THROW(load_scene((dir_.path() / "bad.yaml").string(), o));
}

TEST_F(BadScene, Obstacles) {
  auto with = [&](const std::string& obstacle) { return error_of(robot() + good_tail() + "obstacles:\n  - " + obstacle + "\n"); };
  EXPECT_NE(with("{ name: b, box: [0.1, -0.1, 0.1] }").find("bad.yaml:5: obstacles[0].box[1]: must be > 0"), std::string::npos)
      << with("{ name: b, box: [0.1, -0.1, 0.1] }");
  EXPECT_NE(with("{ name: b, box: [0.1, 0.1] }").find("obstacles[0].box: expected a sequence of 3 numbers"), std::string::npos);
  EXPECT_NE(with("{ name: b }").find("obstacles[0]: needs exactly one of box, cylinder, sphere"), std::string::npos);
  EXPECT_NE(with("{ name: b, sphere: { radius: 0.1 }, box: [1, 1, 1] }").find("exactly one"), std::string::npos);
  EXPECT_NE(with("{ name: b, cylinder: { radius: 0.1 } }").find("obstacles[0].cylinder.length: missing"), std::string::npos)
      << with("{ name: b, cylinder: { radius: 0.1 } }");
  EXPECT_NE(with("{ box: [1, 1, 1] }").find("obstacles[0].name: missing"), std::string::npos);
  EXPECT_NE(with("{ name: link_s, box: [1, 1, 1], pose: { xyz: [5, 5, 5] } }").find("already used"), std::string::npos);
  EXPECT_NE(with("{ name: b, box: [1, 1, 1], pose: { xyz: [5, 5, 5], rpy: [0, 0] } }").find("obstacles[0].pose.rpy"),
            std::string::npos);
  // Beyond 10⁶ m or degrees: no scene's (1e300 gave a TCP "inf to inf m from the robot base").
  EXPECT_NE(with("{ name: b, box: [1, 1, 1], pose: { xyz: [5, 1e300, 5] } }").find("obstacles[0].pose.xyz[1]: beyond ±1e6 m"),
            std::string::npos) << with("{ name: b, box: [1, 1, 1], pose: { xyz: [5, 1e300, 5] } }");
  EXPECT_NE(with("{ name: b, box: [1, 1, 1], pose: { rpy: [0, 1e300, 90] } }").find("obstacles[0].pose.rpy[1]: beyond ±1e6 degrees"),
            std::string::npos);
  EXPECT_NE(with("{ name: b, box: [1, 1, 1], pose: { xyz: [5, 5, 5] }, colour: red }").find("obstacles[0].colour"),
            std::string::npos);
  EXPECT_NE(with("{ name: b, sphere: { radius: 1e400 } }").find("not"), std::string::npos) << with("{ name: b, sphere: { radius: 1e400 } }");
  const std::string twice = error_of(robot() + good_tail() +
                                     "obstacles:\n  - { name: b, sphere: { radius: 0.1 }, pose: { xyz: [5, 0, 0] } }\n"
                                     "  - { name: b, sphere: { radius: 0.1 }, pose: { xyz: [6, 0, 0] } }\n");
  EXPECT_NE(twice.find("bad.yaml:6: obstacles[1].name: 'b' is already used"), std::string::npos) << twice;
}

TEST_F(BadScene, GripperOpeningAndPadding) {
  const std::string wide = error_of("robot: { urdf: " + test::up6_urdf() + " }\ngripper: { model: " + test::up6_gripper() +
                                    ", opening: 0.12 }\n" + good_tail());
  EXPECT_NE(wide.find("bad.yaml:2: gripper.opening: must be in [0, 0.1"), std::string::npos) << wide;
  const std::string pad = error_of(robot() + good_tail() + "collision: { padding: -1 }\n");
  EXPECT_NE(pad.find("bad.yaml:4: collision.padding"), std::string::npos) << pad;
  const std::string fmt = error_of("format: garrt-density\nversion: 1\n" + robot() + good_tail());
  EXPECT_NE(fmt.find("bad.yaml:1: format: expected 'garrt-scene'"), std::string::npos) << fmt;
}

// A robot standing on a floor obstacle (the floor's top at z = 0, where the base sits) was in
// collision with no way to say the contact is meant: `collision.allow` names such pairs.
TEST_F(BadScene, AllowedContactsLetTheBaseStandOnTheFloor) {
  const std::string floor = "obstacles:\n  - { name: floor, box: [3, 3, 0.02], pose: { xyz: [0, 0, -0.01] } }\n";
  const std::string touching = error_of(robot() + good_tail() + floor);
  EXPECT_NE(touching.find("the start configuration is in collision: base_link with floor"), std::string::npos) << touching;
  EXPECT_EQ(error_of(robot() + good_tail() + floor + "collision: { allow: [[base_link, floor]] }\n"), "(no error)");
  const Scene s = load_scene((dir_.path() / "bad.yaml").string());
  ASSERT_EQ(s.allowed_contacts.size(), 1u);
  CollisionWorld world(s);
  EXPECT_TRUE(world.is_allowed("floor", "base_link"));
  EXPECT_FALSE(world.is_allowed("link_s", "floor"));
  EXPECT_FALSE(world.in_collision(s.start));
  // A link swept into the floor still collides: only the named pair is allowed.
  Eigen::VectorXd down = s.start;
  down[1] = deg(90.0);
  down[2] = deg(-60.0);
  EXPECT_TRUE(world.in_collision(down));

  const std::string unknown = error_of(robot() + good_tail() + floor + "collision:\n  allow: [[base_link, flor]]\n");
  EXPECT_NE(unknown.find("bad.yaml:7: collision.allow[0][1]: 'flor' is not a link of up6.urdf, an obstacle or the object"),
            std::string::npos)
      << unknown;
  const std::string two_env = error_of(robot() + good_tail() + floor +
                                       "  - { name: wall, box: [0.1, 1, 1], pose: { xyz: [2, 0, 0.5] } }\n"
                                       "collision: { allow: [[floor, wall]] }\n");
  EXPECT_NE(two_env.find("collision.allow[0]: 'floor' and 'wall' are both obstacles or the object"), std::string::npos)
      << two_env;
  const std::string single = error_of(robot() + good_tail() + floor + "collision: { allow: [base_link, floor] }\n");
  EXPECT_NE(single.find("collision.allow[0]: expected a pair [a, b]"), std::string::npos) << single;
}

// A URDF with <visual> elements only loaded, and garrt-scene failed with "write_svg: nothing to
// draw" (the planner would have checked nothing).
TEST_F(BadScene, ARobotWithoutCollisionGeometryIsRefused) {
  std::ifstream in(test::up6_urdf());
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at; (at = urdf.find("<collision>")) != std::string::npos;)
    urdf.erase(at, urdf.find("</collision>", at) + 12 - at);
  const std::string path = dir_.write("visual.urdf", urdf);
  const std::string e = error_of("robot: { urdf: " + path + " }\n" + good_tail());
  EXPECT_NE(e.find("bad.yaml:1: robot.urdf: " + path + ": no link has <collision> geometry"), std::string::npos) << e;
}

TEST(ParseJointValues, CountsUnitsAndLimits) {
  const robot::RobotModel m = robot::RobotModel::load(test::up6_urdf());
  const Eigen::VectorXd q = parse_joint_values("0, 30,-10 0 -90, 350", m, "--joints");
  EXPECT_NEAR(q[1], deg(30), 1e-15);
  EXPECT_NEAR(q[5], deg(350), 1e-15);
  auto what = [&](const std::string& text) {
    try {
      parse_joint_values(text, m, "--joints");
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(what("0,0,0"), "--joints: expected 6 joint values, got 3");
  EXPECT_EQ(what("0,0,0,0,x,0"), "--joints: joint_b: not a number: 'x'");
  EXPECT_EQ(what("nan,0,0,0,0,0"), "--joints: joint_s: not a number: 'nan'");
  EXPECT_EQ(what("0,0,0,0,0,0,x"), "--joints: not a number: 'x'");  // no joint: the seventh value
  // Decimal only, as in the scene file (std::stod read "0x1" as 1); an underflow reads as 0.
  EXPECT_EQ(what("0x1,0,0,0,90,0"), "--joints: joint_s: not a number: '0x1'");
  EXPECT_EQ(what("+-1,0,0,0,90,0"), "--joints: joint_s: not a number: '+-1'");
  EXPECT_EQ(what("1e999,0,0,0,90,0"), "--joints: joint_s: not a number: '1e999'");
  EXPECT_EQ(parse_joint_values("1e-400,+2,0,0,-90,0", m, "--joints")[0], 0.0);
  EXPECT_NEAR(parse_joint_values("1e-400,+2,0,0,-90,0", m, "--joints")[1], deg(2), 1e-15);
  EXPECT_EQ(what("0,0,0,0,0,351"), "--joints: joint_t = 351 deg is outside its limits [-350 deg, 350 deg]");
}

// limit_violation() of a q of the wrong size: an empty q crashed (q[0] read), a short one blamed
// joint_s (RobotModel::first_violated_limit answers 0 for a wrong size).
TEST(LimitViolation, AWrongSizeIsRefusedWithBothSizes) {
  const robot::RobotModel m = robot::RobotModel::load(test::up6_urdf());
  EXPECT_EQ(limit_violation(m, Eigen::VectorXd::Zero(6)), "");
  auto what = [&](const Eigen::VectorXd& q) {
    try {
      limit_violation(m, q);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(what(Eigen::VectorXd()), "garrt::scene::limit_violation: q has 0 values, the robot has 6 active joints");
  EXPECT_EQ(what(Eigen::VectorXd::Zero(2)), "garrt::scene::limit_violation: q has 2 values, the robot has 6 active joints");
  Eigen::VectorXd far = Eigen::VectorXd::Zero(6);
  far[4] = 10.0;
  EXPECT_NE(limit_violation(m, far).find("joint_b = "), std::string::npos);
}

// A continuous joint is planned within [-180, 180] deg: a start or --joints outside was accepted and
// then every run was invalid_start (--joints 1e300 printed a 309-digit angle).
TEST_F(BadScene, AContinuousJointOutsideItsPlanningLimits) {
  dir_.write("c.urdf", test::replaced(test::read_text(test::up6_urdf()), R"(<joint name="joint_t" type="revolute">)",
                                      R"(<joint name="joint_t" type="continuous">)"));
  const std::string head = "robot: { urdf: c.urdf }\ngripper: { model: " + test::up6_gripper() + " }\n";
  EXPECT_EQ(error_of(head + "start: [0, 0, 0, 0, -90, 180]\n"), "(no error)");
  const std::string e = error_of(head + "start: [0, 0, 0, 0, -90, 270]\n");
  EXPECT_NE(e.find("bad.yaml:3: start[5]: joint_t = 270 deg is outside its limits [-180 deg, 180 deg]"), std::string::npos) << e;
  const Scene s = load_scene(dir_.write("ok.yaml", head + "start: [0, 0, 0, 0, -90, 180]\n"));
  EXPECT_THROW(parse_joint_values("0,0,0,0,0,1e300", s.robot, "--joints"), InvalidArgument);
  try {
    parse_joint_values("0,0,0,0,0,1e300", s.robot, "--joints");
  } catch (const InvalidArgument& x) {
    EXPECT_EQ(std::string(x.what()), "--joints: joint_t = 1e+300 deg is outside its limits [-180 deg, 180 deg]");
  }
}

}  // namespace
}  // namespace garrt::scene

namespace garrt::scene {
namespace {

// garrt-scene --path and garrt-view read plan results: nesting beyond 1000 levels is refused while
// parsing, naming the file (nlohmann copies and compares by recursion; 50,000 levels overflowed the stack).
TEST(ParsePlanPath, DeeplyNestedResultsAreRefused) {
  const Scene s = load_scene(test::scene_file(1));
  const int levels = 50000;
  const std::string text = std::string(R"({"format":"garrt-plan-results","x":)") + std::string(levels, '[') + "1" +
                           std::string(levels, ']') + R"(,"runs":[]})";
  int chosen = -1;
  try {
    parse_plan_path(text, "r.json", 0, s, chosen);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "r.json: JSON nested deeper than 1000 levels of arrays and objects");
  }
}

}  // namespace
}  // namespace garrt::scene
