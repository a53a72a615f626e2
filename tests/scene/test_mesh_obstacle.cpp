// Mesh obstacles in scene files (`mesh:`, `units:`, `pose:`): FCL distances against analytic ones
// for a box and a cylinder mesh (axis-aligned and turned), the sphere broad phase never "free" where
// FCL collides, and the messages for bad entries.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "garrt/error.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/scene/sphere_checker.hpp"
#include "robot/robot_test_util.hpp"
#include "shape/mesh_test_util.hpp"

namespace garrt::scene {
namespace {

using ::testing::HasSubstr;

// A ball of radius 0.05 m sliding along x (q = its centre's x), and the obstacle entry.
Scene slider_scene(const test::MeshDir& dir, const std::string& obstacle) {
  dir.text("slider.urdf", test::slider_urdf(R"(<sphere radius="0.05"/>)"));
  const std::string yaml = "robot: { urdf: slider.urdf, tip: body }\nstart: [0]\nobstacles:\n  - " + obstacle + "\n";
  SceneLoadOptions o;
  o.require_arm = false;  // a one-joint rig
  return load_scene(dir.text("scene.yaml", yaml), o);
}

Eigen::VectorXd x(double v) { return Eigen::VectorXd::Constant(1, v); }

TEST(MeshObstacle, BoxMeshInMillimetresAgainstAnalyticDistances) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d::Constant(200.0)})}}, shape::MeshFormat::kStlBinary);
  Scene s = slider_scene(dir, "{ name: crate, mesh: box.stl, units: mm, pose: { xyz: [1, 0, 0] } }");
  ASSERT_EQ(s.obstacles.size(), 1u);
  CollisionWorld w(s);
  for (double q : {-1.0, 0.0, 0.3, 0.7, 0.84}) EXPECT_NEAR(w.clearance(x(q)), 0.85 - q, 1e-6) << q;
  EXPECT_FALSE(w.in_collision(x(0.849)));
  EXPECT_TRUE(w.in_collision(x(0.851)));
  EXPECT_TRUE(w.in_collision(x(1.1)));  // crossing the far face
}

TEST(MeshObstacle, ScaleMultipliesTheUnits) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d::Constant(20.0)})}}, shape::MeshFormat::kStlBinary);
  Scene s = slider_scene(dir, "{ name: crate, mesh: box.stl, units: mm, scale: 10, pose: { xyz: [1, 0, 0] } }");
  CollisionWorld w(s);
  for (double q : {0.0, 0.5}) EXPECT_NEAR(w.clearance(x(q)), 0.85 - q, 1e-6) << q;
  EXPECT_THAT(test::message_of([&] { slider_scene(dir, "{ name: a, mesh: box.stl, scale: -1 }"); }),
              HasSubstr("obstacles[0].scale: must be > 0"));
  EXPECT_THAT(test::message_of([&] { slider_scene(dir, "{ name: a, box: [1, 1, 1], scale: 2 }"); }),
              HasSubstr("obstacles[0].scale: only a mesh obstacle has scale"));
}

TEST(MeshObstacle, TurnedBoxAndCylinderMeshes) {
  test::MeshDir dir;
  dir.write("box.obj", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d::Constant(0.2)})}}, shape::MeshFormat::kObj);
  {
    // Turned 45 degrees about z: the nearest feature is an edge at x = 1 - 0.1 sqrt 2.
    Scene s = slider_scene(dir, "{ name: crate, mesh: box.obj, pose: { xyz: [1, 0, 0], rpy: [0, 0, 45] } }");
    CollisionWorld w(s);
    for (double q : {0.0, 0.5, 0.8}) EXPECT_NEAR(w.clearance(x(q)), 1.0 - 0.1 * std::sqrt(2.0) - 0.05 - q, 1e-6) << q;
  }
  {
    // A 64-gon prism of radius 10 cm (in cm) about z: a vertex lies on the -x side at x = 1 - 0.1.
    dir.write("post.ply", {{"post", shape::tessellate(shape::Cylinder{10.0, 30.0}, 64)}}, shape::MeshFormat::kPly);
    Scene s = slider_scene(dir, "{ name: post, mesh: post.ply, units: cm, pose: { xyz: [1, 0, 0] } }");
    CollisionWorld w(s);
    for (double q : {0.0, 0.4, 0.83}) EXPECT_NEAR(w.clearance(x(q)), 0.85 - q, 1e-6) << q;
  }
}

TEST(MeshObstacle, SphereCheckerIsConservativeWithAMeshObstacle) {
  test::MeshDir dir;
  dir.write("post.stl", {{"post", shape::tessellate(shape::Cylinder{0.1, 0.3}, 40)}}, shape::MeshFormat::kStlAscii);
  Scene s = slider_scene(dir, "{ name: post, mesh: post.stl, pose: { xyz: [1, 0.02, 0], rpy: [30, 0, 0] } }");
  CollisionWorld w(s);
  SphereChecker c(w);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  int fcl = 0, free = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::VectorXd q = x(u(rng));
    const bool hit = w.in_collision(q);
    const BroadVerdict v = c.classify(q);
    fcl += hit;
    free += v == BroadVerdict::kFree;
    ASSERT_FALSE(hit && v == BroadVerdict::kFree) << "q = " << q[0];
  }
  EXPECT_GT(fcl, 100);    // the samples reach the post
  EXPECT_GT(free, 5000);  // and the broad phase clears most free states
}

using test::message_of;

TEST(MeshObstacle, BadEntriesNameFileLineAndField) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d::Constant(0.2)})}}, shape::MeshFormat::kStlAscii);
  const std::string scene = dir.path("scene.yaml").string();
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, mesh: nope.stl }"); }),
              HasSubstr(scene + ":4: obstacles[0].mesh: " + dir.path("nope.stl").string() + ": mesh file does not exist"));
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, mesh: box.stl, units: inch }"); }),
              HasSubstr(scene + ":4: obstacles[0].units: must be m, cm or mm, got 'inch'"));
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, box: [1, 1, 1], units: mm }"); }),
              HasSubstr("obstacles[0].units: only a mesh obstacle has units"));
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, mesh: box.stl, box: [1, 1, 1] }"); }),
              HasSubstr("obstacles[0]: needs exactly one of box, cylinder, sphere, mesh"));
  dir.text("empty.stl", "");
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, mesh: empty.stl }"); }), HasSubstr("empty.stl: empty file"));
  EXPECT_THAT(message_of([&] { slider_scene(dir, "{ name: a, mesh: box.stl, units: mm }"); }),
              HasSubstr("box.stl: mesh is 0.0002 m across in units 'mm'"));
}

}  // namespace
}  // namespace garrt::scene
