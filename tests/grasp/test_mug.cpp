// grasp::Mug (tested here with the scene module that loads it): dimensions, membership, meshes,
// volumes, and its file.

#include "garrt/constants.hpp"
#include "garrt/grasp/mug.hpp"
#include "garrt/grasp/object.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "garrt/error.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::grasp {
namespace {


TEST(Mug, BundledFileHasTheStandardDimensions) {
  const Mug m = read_mug(test::mug_yaml());
  const MugDimensions& d = m.dimensions();
  EXPECT_DOUBLE_EQ(d.outer_radius, 0.041);
  EXPECT_DOUBLE_EQ(d.height, 0.095);
  EXPECT_DOUBLE_EQ(d.wall, 0.004);
  EXPECT_DOUBLE_EQ(d.bottom, 0.006);
  EXPECT_DOUBLE_EQ(d.handle_major_radius, 0.030);
  EXPECT_EQ(m.name(), "mug 0.3 l");
  // Brim-full capacity about 0.38 l: a "0.3 l" mug filled to 2 cm below the rim.
  const double capacity = kPi * m.inner_radius() * m.inner_radius() * (d.height - d.bottom);
  EXPECT_NEAR(capacity, 3.83e-4, 1e-6);
  EXPECT_NEAR(kPi * m.inner_radius() * m.inner_radius() * (d.height - d.bottom - 0.02), 2.97e-4, 1e-6);
  // The handle reaches 35 mm out from the body and spans z = 20..80 mm.
  EXPECT_NEAR(m.handle_reach() - d.outer_radius, 0.033, 1e-12);
  const Eigen::Vector3d top = m.handle_point(m.handle_half_angle());
  EXPECT_NEAR(top.x(), d.outer_radius - 0.5 * d.wall, 1e-12);
  EXPECT_NEAR(top.z(), 0.05 + 0.03 * std::sin(m.handle_half_angle()), 1e-12);
}

TEST(Mug, ContainsIsExact) {
  const Mug m;
  EXPECT_TRUE(m.contains({0.039, 0.0, 0.05}));     // in the wall
  EXPECT_FALSE(m.contains({0.0, 0.0, 0.05}));      // in the cavity
  EXPECT_TRUE(m.in_cavity({0.0, 0.0, 0.05}));
  EXPECT_TRUE(m.contains({0.0, 0.0, 0.003}));      // in the bottom
  EXPECT_FALSE(m.contains({0.0, 0.0, 0.096}));     // above the rim
  EXPECT_FALSE(m.contains({0.0, 0.0, -0.001}));    // below the bottom
  EXPECT_TRUE(m.contains({0.069, 0.0, 0.05}));     // handle's outermost centre line
  EXPECT_TRUE(m.contains({0.0735, 0.0, 0.05}));    // inside its tube
  EXPECT_FALSE(m.contains({0.0745, 0.0, 0.05}));   // just outside
  EXPECT_FALSE(m.contains({0.069, 0.006, 0.05}));  // beside the tube
  EXPECT_FALSE(m.contains({0.05, 0.0, 0.05}));     // in the finger gap between handle and body
  EXPECT_FALSE(m.contains({0.0, 0.069, 0.05}));    // the handle is on +x only
  EXPECT_FALSE(m.contains({-0.069, 0.0, 0.05}));
}

TEST(Mug, MeshesAreClosedWithTheExpectedVolumes) {
  const Mug m;
  const shape::TriangleMesh body = m.body_mesh(), handle = m.handle_mesh();
  EXPECT_TRUE(body.is_closed());
  EXPECT_TRUE(handle.is_closed());
  EXPECT_NEAR(body.volume(), m.body_mesh_volume_expected(), 1e-18);
  EXPECT_NEAR(body.volume() / m.body_volume(), 1.0, 2e-3);  // 64-gon against the circle
  // Pappus: a swept disc of radius r along an arc of length 2 φe R has volume π r² · 2 φe R.
  const auto& d = m.dimensions();
  const double pappus = kPi * d.handle_tube_radius * d.handle_tube_radius * 2.0 * m.handle_half_angle() * d.handle_major_radius;
  EXPECT_NEAR(handle.volume() / pappus, 1.0, 0.05);
  EXPECT_GT(handle.volume(), 0.0);
  // Every body vertex lies on the parametric surface: on a radius R or R − wall, or on z = 0, b, H.
  for (const auto& v : body.vertices) {
    const double r = std::hypot(v.x(), v.y());
    const bool radial = std::abs(r - d.outer_radius) < 1e-15 || std::abs(r - m.inner_radius()) < 1e-15 || r == 0.0;
    const bool level = v.z() == 0.0 || v.z() == d.bottom || v.z() == d.height;
    EXPECT_TRUE(radial && level) << v.transpose();
  }
  EXPECT_EQ(m.collision_shapes().size(), 2u);
  EXPECT_NEAR(m.bounds().max().x(), m.handle_reach(), 1e-15);
}

TEST(Mug, InvalidDimensionsAreRejected) {
  MugDimensions d;
  d.wall = 0.05;
  EXPECT_THROW(Mug{d}, InvalidArgument);
  d = {};
  d.handle_centre_x = 0.2;  // arc never reaches the wall
  EXPECT_THROW(Mug{d}, InvalidArgument);
  d = {};
  d.handle_centre_x = 0.02;  // tube would touch the body between its ends
  d.handle_major_radius = 0.025;
  EXPECT_THROW(Mug{d}, InvalidArgument);
  d = {};
  d.handle_centre_z = 0.08;  // sticks out above the rim
  EXPECT_THROW(Mug{d}, InvalidArgument);
  d = {};
  d.height = -1;
  EXPECT_THROW(Mug{d}, InvalidArgument);
  d = {};
  d.body_segments = 2;
  EXPECT_THROW(Mug{d}, InvalidArgument);
}

TEST(Mug, BadFilesNameLineAndField) {
  test::TempDir dir("mug");
  auto error_of = [&](const std::string& text) {
    try {
      read_mug(dir.write("m.yaml", text));
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string head = "format: garrt-object\nversion: 1\ntype: mug\n";
  const std::string body = "body: { outer_radius: 0.041, height: 0.095, wall: 0.004, bottom: 0.006 }\n";
  const std::string handle = "handle: { centre: [0.039, 0.05], major_radius: 0.03, tube_radius: 0.005 }\n";
  EXPECT_EQ(error_of(head + body + handle), "(no error)");
  EXPECT_NE(error_of(head + handle).find("m.yaml:1: body: missing"), std::string::npos) << error_of(head + handle);
  const std::string neg = error_of(head + "body: { outer_radius: -0.041, height: 0.095, wall: 0.004, bottom: 0.006 }\n" + handle);
  EXPECT_NE(neg.find("m.yaml:4: body.outer_radius: must be > 0"), std::string::npos) << neg;
  const std::string off = error_of(head + body + "handle: { centre: [0.2, 0.05], major_radius: 0.03, tube_radius: 0.005 }\n");
  EXPECT_NE(off.find("m.yaml:5: handle: its arc does not cross"), std::string::npos) << off;
  EXPECT_NE(error_of("format: garrt-object\nversion: 1\ntype: cup\n" + body + handle).find("m.yaml:3: type: unsupported"),
            std::string::npos);
  EXPECT_NE(error_of(head + body + handle + "colour: blue\n").find("m.yaml:6: colour: unknown field"), std::string::npos);
  EXPECT_NE(error_of("format: garrt-object\nversion: 2\n").find("m.yaml:2: version: unsupported version '2'"), std::string::npos);
  EXPECT_NE(error_of(head + body + handle + "mesh: { body_segments: 2 }\n").find("mesh.body_segments: must be in [3, 1024]"),
            std::string::npos);
  EXPECT_THROW(read_mug(dir.path() / "absent.yaml"), IoError);
}

// read_object() read the file, then read_mug() opened it again: from a pipe the second read found
// nothing ("/dev/stdin:1: document: empty file"), from a FIFO it waited forever. It reads once.
TEST(Mug, AnObjectFileIsReadOnceSoAPipeWorks) {
  std::ifstream in(test::mug_yaml(), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 100u);
  ASSERT_LT(text.size(), 60000u) << "must fit in a pipe's buffer";
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  ASSERT_EQ(::write(fd[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  ::close(fd[1]);
  try {
    const ObjectModel o = read_object("/dev/fd/" + std::to_string(fd[0]));
    EXPECT_TRUE(o.is_mug());
    EXPECT_EQ(o.mug().dimensions().outer_radius, read_mug(test::mug_yaml()).dimensions().outer_radius);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  ::close(fd[0]);
}

}  // namespace
}  // namespace garrt::grasp
