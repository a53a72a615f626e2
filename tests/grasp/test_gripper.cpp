// grasp::Gripper (tested with the scene module that loads it): boxes, pads, the file, and its
// agreement with the UP6 URDF.

#include "garrt/grasp/gripper.hpp"

#include <gtest/gtest.h>

#include "garrt/error.hpp"
#include "garrt/robot/robot_model.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::grasp {
namespace {

TEST(Gripper, BundledFileDescribesTheHgpl) {
  const Gripper g = read_gripper(test::up6_gripper());
  EXPECT_EQ(g.name(), "FESTO HGPL-25-60-A");
  EXPECT_TRUE(g.palm_size().isApprox(Eigen::Vector3d(0.046, 0.150, 0.070)));
  EXPECT_TRUE(g.finger_size().isApprox(Eigen::Vector3d(0.020, 0.012, 0.090)));
  EXPECT_DOUBLE_EQ(g.stroke(), 0.100);
  EXPECT_DOUBLE_EQ(g.tcp_offset(), 0.140);
  EXPECT_NEAR(g.fingertip_offset(), 0.020, 1e-15);
  EXPECT_EQ(g.urdf().mount_link, "flange");
  EXPECT_EQ(g.urdf().tcp_link, "tcp");
  EXPECT_EQ(g.urdf().finger_joints, (std::vector<std::string>{"finger_left_joint", "finger_right_joint"}));
}

TEST(Gripper, FingerPadsAreOpeningApartInTheTcpFrame) {
  const Gripper g = read_gripper(test::up6_gripper());
  const auto shapes = g.shapes(0.06);
  ASSERT_EQ(shapes.size(), 3u);
  // Left finger box: inner face at y = +0.03, spanning the finger's length from the palm.
  const auto& left = shapes[1];
  EXPECT_NEAR(left.pose.translation().y() - 0.5 * g.finger_size().y(), 0.03, 1e-15);
  EXPECT_NEAR(left.pose.translation().z() + 0.5 * g.finger_size().z(), g.fingertip_offset(), 1e-15);
  EXPECT_NEAR(shapes[0].pose.translation().z(), 0.035 - 0.14, 1e-15);
  const FingerPad pl = g.pad(FingerSide::kLeft, 0.04), pr = g.pad(FingerSide::kRight, 0.04);
  EXPECT_NEAR((pl.centre - pr.centre).norm(), 0.04, 1e-15);
  EXPECT_TRUE(pl.normal.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(pr.normal.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_DOUBLE_EQ(pl.length, 0.09);
  // Mount-frame shapes are the TCP-frame ones shifted by the TCP offset.
  const auto mount = g.shapes(0.06, true);
  EXPECT_NEAR(mount[1].pose.translation().z() - left.pose.translation().z(), 0.14, 1e-15);
  EXPECT_THROW(g.shapes(0.11), InvalidArgument);
  EXPECT_THROW(g.pad(FingerSide::kLeft, -0.01), InvalidArgument);
}

TEST(Gripper, AgreesWithTheUrdfAndDrivesItsFingers) {
  const Gripper g = read_gripper(test::up6_gripper());
  robot::RobotModel m = robot::RobotModel::load(test::up6_urdf());
  EXPECT_EQ(compare_with_model(g, m), "");
  g.apply_opening(m, 0.05);
  EXPECT_DOUBLE_EQ(m.passive_position("finger_left_joint"), 0.025);
  EXPECT_DOUBLE_EQ(m.passive_position("finger_right_joint"), 0.025);
  EXPECT_EQ(compare_with_model(g, m), "");
  // A gripper with another TCP does not match the URDF.
  const Gripper other("x", g.palm_size(), g.finger_size(), g.stroke(), 0.15, g.urdf());
  EXPECT_NE(compare_with_model(other, m).find("tcp"), std::string::npos);
  const Gripper fat("x", g.palm_size(), Eigen::Vector3d(0.02, 0.02, 0.09), g.stroke(), 0.14, g.urdf());
  EXPECT_NE(compare_with_model(fat, m).find("finger box"), std::string::npos);
  EXPECT_THROW(g.apply_opening(m, 0.12), InvalidArgument);
}

TEST(Gripper, BadFilesNameLineAndField) {
  test::TempDir dir("gripper");
  auto error_of = [&](const std::string& text) {
    try {
      read_gripper(dir.write("g.yaml", text));
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string head = "format: garrt-gripper\nversion: 1\n";
  EXPECT_EQ(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\nstroke: 0.06\ntcp: 0.14\n"), "(no error)");
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15]\n").find("g.yaml:3: palm: expected a sequence of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\nstroke: 0\ntcp: 0.14\n")
                .find("g.yaml:5: stroke: must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\nstroke: 0.06\n").find("tcp: missing"),
            std::string::npos);
  EXPECT_NE(error_of("format: garrt-scene\nversion: 1\n").find("g.yaml:1: format: expected 'garrt-gripper'"),
            std::string::npos);
  EXPECT_THROW(Gripper("x", Eigen::Vector3d(0, 1, 1), Eigen::Vector3d::Ones(), 1, 1), InvalidArgument);
  // Sizes beyond 2 m are refused at their field (a finger of 1e6 m filled the memory in garrt-graspmap).
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [1e6, 0.012, 0.09]\nstroke: 0.06\ntcp: 0.14\n")
                .find("g.yaml:4: finger[0]: 1e+06 m: a gripper's sizes are at most 2 m"),
            std::string::npos);
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 1e300]\nfinger: [0.02, 0.012, 0.09]\nstroke: 0.06\ntcp: 0.14\n")
                .find("g.yaml:3: palm[2]: 1e+300 m"),
            std::string::npos);
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\nstroke: 3\ntcp: 0.14\n").find("g.yaml:5: stroke: 3 m"),
            std::string::npos);
  EXPECT_NE(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 0.09]\nstroke: 0.06\ntcp: -2.5\n").find("g.yaml:6: tcp: -2.5 m"),
            std::string::npos);
  EXPECT_EQ(error_of(head + "palm: [0.05, 0.15, 0.07]\nfinger: [0.02, 0.012, 2]\nstroke: 2\ntcp: 2\n"), "(no error)");
}

}  // namespace
}  // namespace garrt::grasp
