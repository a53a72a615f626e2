// CollisionWorld: constructed contact cases (touching, 1 mm apart, one inside the other), clearance,
// allowed pairs of the UP6, self-collision, padding, copies.

#include "garrt/scene/collision_world.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <tuple>

#include "garrt/error.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::scene {
namespace {

using shape::Box;
using shape::Geometry;
using shape::Shape;
using shape::Sphere;
using shape::tessellate;

using robot::RobotModel;

Shape at(Geometry g, double x, double y = 0.0, double z = 0.0) {
  Shape s;
  s.geometry = std::move(g);
  s.pose.translation() = Eigen::Vector3d(x, y, z);
  return s;
}

std::vector<Shape> one(Geometry g, double x) { return {at(std::move(g), x)}; }

/// A world with one sliding body (its x position is q) and one obstacle.
CollisionWorld slider(const std::string& body, const Shape& obstacle, double padding = 0.0) {
  CollisionOptions o;
  o.padding = padding;
  CollisionWorld w(RobotModel::parse(test::slider_urdf(body), "slider.urdf"), Eigen::Isometry3d::Identity(), o);
  w.add_environment("obstacle", {obstacle});
  return w;
}

Eigen::VectorXd x(double v) { return Eigen::VectorXd::Constant(1, v); }

TEST(CollisionCases, BoxesTouchingApartAndInside) {
  // Body: a 0.2 m cube centred at x = q. Obstacle: a 0.2 m cube at x = 1, faces meet at q = 0.8.
  CollisionWorld w = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  EXPECT_TRUE(w.in_collision(x(0.8)));     // touching: closed sets
  EXPECT_FALSE(w.in_collision(x(0.799)));  // 1 mm apart
  EXPECT_NEAR(w.clearance(x(0.799)), 0.001, 1e-9);
  EXPECT_TRUE(w.in_collision(x(0.9)));     // overlapping
  EXPECT_DOUBLE_EQ(w.clearance(x(0.9)), 0.0);
  // One inside the other.
  CollisionWorld inside = slider(R"(<box size="0.05 0.05 0.05"/>)", at(Box{Eigen::Vector3d::Constant(0.5)}, 1.0));
  EXPECT_TRUE(inside.in_collision(x(1.0)));
  const auto c = inside.contacts(x(1.0));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].first, "body");
  EXPECT_EQ(c[0].second, "obstacle");
  EXPECT_GE(w.collision_checks(), 3u);
}

TEST(CollisionCases, SpheresTouchingApartAndInside) {
  CollisionWorld w = slider(R"(<sphere radius="0.1"/>)", at(Sphere{0.1}, 1.0));
  EXPECT_TRUE(w.in_collision(x(0.8)));
  EXPECT_FALSE(w.in_collision(x(0.799)));
  EXPECT_NEAR(w.clearance(x(0.799)), 0.001, 1e-9);
  CollisionWorld inside = slider(R"(<sphere radius="0.01"/>)", at(Sphere{0.3}, 1.0));
  EXPECT_TRUE(inside.in_collision(x(1.05)));
}

TEST(CollisionCases, CylinderAgainstBoxAndSphere) {
  // Cylinder r = 0.1 (axis z) against a box face at x = 0.9: touching at q = 0.8.
  CollisionWorld w = slider(R"(<cylinder radius="0.1" length="0.4"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  EXPECT_FALSE(w.in_collision(x(0.799)));
  EXPECT_NEAR(w.clearance(x(0.799)), 0.001, 1e-6);  // GJK: accurate to its tolerance
  EXPECT_TRUE(w.in_collision(x(0.8005)));
  EXPECT_TRUE(w.in_collision(x(1.0)));
  CollisionWorld s = slider(R"(<cylinder radius="0.1" length="0.4"/>)", at(Sphere{0.05}, 1.0));
  EXPECT_NEAR(s.clearance(x(0.849)), 0.001, 1e-6);
  EXPECT_TRUE(s.in_collision(x(0.86)));
}

TEST(CollisionCases, MeshObstaclesAreSurfaces) {
  // A box-shaped mesh: crossing its surface collides; a body wholly inside touches no triangle.
  CollisionWorld w = slider(R"(<box size="0.1 0.1 0.1"/>)", at(tessellate(Box{Eigen::Vector3d::Constant(0.6)}), 1.0));
  EXPECT_FALSE(w.in_collision(x(0.649)));
  EXPECT_NEAR(w.clearance(x(0.649)), 0.001, 1e-6);
  EXPECT_TRUE(w.in_collision(x(0.7)));
  EXPECT_FALSE(w.in_collision(x(1.0)));  // documented: meshes are surfaces, not solids
}

TEST(CollisionCases, MeshAgainstPrimitivesAnswersAsItsDistance) {
  // Robot primitives against a turned, moved mesh: collide() (an oriented-box tree for primitive
  // pairs) and clearance() (FCL's distance on the OBBRSS tree) tell the same story everywhere
  // but within GJK's tolerance of a touching contact.
  Shape ball = at(tessellate(Sphere{0.3}, 24), 1.0, 0.05, -0.02);
  ball.pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  for (const char* body : {R"(<box size="0.1 0.2 0.05"/>)", R"(<cylinder radius="0.04" length="0.3"/>)",
                           R"(<sphere radius="0.06"/>)"}) {
    CollisionWorld w = slider(body, ball);
    int colliding = 0, apart = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double v = 0.3 + 1.4 * i / 2000.0;
      const double c = w.clearance(x(v));
      if (c > 0.0 && c < 1e-6) continue;  // touching
      const bool hit = w.in_collision(x(v));
      ASSERT_EQ(hit, c == 0.0) << body << " at x = " << v << ", clearance " << c;
      ++(hit ? colliding : apart);
    }
    EXPECT_GT(colliding, 100) << body;
    EXPECT_GT(apart, 100) << body;
  }
}

TEST(CollisionCases, PaddingGrowsTheRobot) {
  CollisionWorld w = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0), 0.002);
  EXPECT_TRUE(w.in_collision(x(0.799)));   // 1 mm apart < 2 mm padding
  EXPECT_FALSE(w.in_collision(x(0.795)));  // 5 mm apart
  EXPECT_NEAR(w.clearance(x(0.795)), 0.003, 1e-9);
  EXPECT_THROW(slider(R"(<sphere radius="0.1"/>)", at(Sphere{0.1}, 1.0), -0.1), InvalidArgument);
}

TEST(CollisionCases, AllowingAPairIgnoresIt) {
  CollisionWorld w = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  w.allow("body", "obstacle");
  EXPECT_TRUE(w.is_allowed("obstacle", "body"));
  EXPECT_FALSE(w.in_collision(x(1.0)));
  EXPECT_TRUE(std::isinf(w.clearance(x(1.0))));  // nothing left to compare
  w.allow("body", "obstacle", false);
  EXPECT_TRUE(w.in_collision(x(1.0)));
  EXPECT_THROW(w.allow("body", "ghost"), InvalidArgument);
  const auto ball = one(Sphere{1}, 0), bad_ball = one(Sphere{-1}, 0);
  EXPECT_THROW(w.add_environment("obstacle", ball), InvalidArgument);  // duplicate
  EXPECT_THROW(w.add_environment("body", ball), InvalidArgument);      // a link's name
  EXPECT_THROW(w.add_environment("neg", bad_ball), InvalidArgument);
  EXPECT_THROW(w.in_collision(Eigen::VectorXd::Zero(2)), InvalidArgument);
}

TEST(CollisionCases, CopiesAreIndependent) {
  CollisionWorld a = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  a.allow("body", "obstacle");
  CollisionWorld b = a;
  b.allow("body", "obstacle", false);
  EXPECT_FALSE(a.in_collision(x(1.0)));
  EXPECT_TRUE(b.in_collision(x(1.0)));
  CollisionWorld c = std::move(b);
  EXPECT_TRUE(c.in_collision(x(1.0)));
  EXPECT_EQ(c.environment_names(), std::vector<std::string>{"obstacle"});
}

// A non-finite q: in_collision answered false and contacts nothing (FCL placed the links at NaN),
// clearance and closest aborted inside FCL's GJK. Every query refuses it.
TEST(CollisionCases, EveryQueryRefusesANonFiniteQ) {
  CollisionWorld w = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  const ShapePair pair{0, 0, false};
  std::vector<Eigen::Isometry3d> poses;
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    const Eigen::VectorXd q = x(bad);
    EXPECT_THROW(w.in_collision(q), InvalidArgument);
    EXPECT_THROW(w.pairs_in_collision(q, &pair, 1), InvalidArgument);
    EXPECT_THROW(w.contacts(q), InvalidArgument);
    EXPECT_THROW(w.clearance(q), InvalidArgument);
    EXPECT_THROW(w.closest(q), InvalidArgument);
    EXPECT_THROW(w.link_poses(q, poses), InvalidArgument);
  }
  try {
    w.clearance(x(std::numeric_limits<double>::quiet_NaN()));
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("garrt::scene::CollisionWorld::closest: q must be finite", 0), 0u) << e.what();
  }
  EXPECT_EQ(w.collision_checks(), 0u);
  EXPECT_TRUE(w.in_collision(x(1.0)));
}

// A moved-from world crashed on environment_names() and the other accessors (its state is gone):
// they throw, and assigning to it makes it a world again.
TEST(CollisionCases, AMovedFromWorldThrowsUntilAssigned) {
  CollisionWorld a = slider(R"(<box size="0.2 0.2 0.2"/>)", at(Box{Eigen::Vector3d::Constant(0.2)}, 1.0));
  CollisionWorld b = std::move(a);
  auto what = [&](auto f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(what([&] { a.environment_names(); }),
            "garrt::scene::CollisionWorld::environment_names: the world was moved from (it may only be assigned to or "
            "destroyed)");
  EXPECT_NE(what([&] { a.model(); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.world_T_base(); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.options(); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.collision_checks(); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.environment_shapes(0); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.is_allowed("body", "obstacle"); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.allowed_link_pairs(); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.allow("body", "obstacle"); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.in_collision(x(1.0)); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { a.clearance(x(1.0)); }).find("moved from"), std::string::npos);
  EXPECT_NE(what([&] { CollisionWorld c(a); }).find("moved from"), std::string::npos);
  a = b;
  EXPECT_EQ(a.environment_names(), std::vector<std::string>{"obstacle"});
  EXPECT_TRUE(a.in_collision(x(1.0)));
}

// ---- the UP6 ------------------------------------------------------------------------------------

class Up6World : public ::testing::Test {
 protected:
  Up6World() : world_(RobotModel::load(test::up6_urdf()), Eigen::Isometry3d::Identity()) {}
  CollisionWorld world_;
};

TEST_F(Up6World, AllowedPairsAreAdjacentOrTouchingAtZero) {
  auto allowed = [&](const char* a, const char* b) { return world_.is_allowed(a, b); };
  EXPECT_TRUE(allowed("base_link", "link_s"));
  EXPECT_TRUE(allowed("link_s", "link_l"));
  EXPECT_TRUE(allowed("link_r", "link_b"));
  EXPECT_TRUE(allowed("link_b", "link_t"));
  EXPECT_TRUE(allowed("link_t", "gripper_palm"));    // one rigid body through fixed joints
  EXPECT_TRUE(allowed("link_b", "gripper_palm"));    // adjacent to that body
  EXPECT_TRUE(allowed("gripper_palm", "finger_left"));
  EXPECT_TRUE(allowed("finger_left", "finger_right"));  // touching when the gripper is closed
  EXPECT_FALSE(allowed("link_l", "link_r"));
  EXPECT_FALSE(allowed("link_r", "gripper_palm"));
  EXPECT_FALSE(allowed("base_link", "link_u"));
  EXPECT_FALSE(allowed("link_s", "finger_left"));
  for (const auto& [a, b] : world_.allowed_link_pairs()) EXPECT_LT(a, b);
}

TEST_F(Up6World, ZeroAndStartAreFreeFoldedArmCollidesWithItself) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_FALSE(world_.in_collision(q));
  q[4] = test::deg(-90);
  EXPECT_FALSE(world_.in_collision(q));
  EXPECT_GT(world_.clearance(q), 0.01);
  // U folded down brings the forearm onto the upper arm; at B = 135 the gripper just clears the
  // forearm's fork (clearance 6 mm with these estimated shapes).
  for (const auto& [joint, angle, a, b] : {std::tuple{2, -160.0, "link_l", "link_r"}}) {
    Eigen::VectorXd folded = Eigen::VectorXd::Zero(6);
    folded[joint] = test::deg(angle);
    ASSERT_TRUE(world_.in_collision(folded)) << joint;
    const auto c = world_.contacts(folded);
    bool found = false;
    for (const auto& p : c) {
      EXPECT_FALSE(world_.is_allowed(p.first, p.second)) << p.first << " " << p.second;
      found = found || (p.first == a && p.second == b) || (p.first == b && p.second == a);
    }
    EXPECT_TRUE(found) << a << " / " << b;
    EXPECT_DOUBLE_EQ(world_.clearance(folded), 0.0);
  }
  Eigen::VectorXd bent = Eigen::VectorXd::Zero(6);
  bent[4] = test::deg(135);
  EXPECT_FALSE(world_.in_collision(bent));
  EXPECT_LT(world_.clearance(bent), 0.02);
}

TEST_F(Up6World, ClosestPairWitnessPointsAreThatFarApart) {
  const std::vector<Shape> wall{at(Box{Eigen::Vector3d(0.1, 2.0, 2.0)}, 1.15, 0.0, 1.0)};
  world_.add_environment("wall", wall);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Proximity p = world_.closest(q);
  // The TCP is at x = 1.025, the fingertips at 1.045; the wall's face at 1.10 (closer than any
  // self pair: link_r and link_t are 0.14 m apart).
  EXPECT_EQ(p.second, "wall");
  EXPECT_NEAR(p.distance, 1.10 - 1.045, 1e-6);
  EXPECT_NEAR((p.point_first - p.point_second).norm(), p.distance, 1e-6);
  EXPECT_NEAR(p.point_second.x(), 1.10, 1e-6);
}

}  // namespace
}  // namespace garrt::scene
