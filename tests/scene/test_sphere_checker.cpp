// SphereChecker: the covering balls contain every shape (and their centres lie inside it), constructed
// contact cases, and conservativeness against FCL on random configurations of every shipped scene
// (env1–env5 and box1, whose object and post are meshes; 100,000 each in optimised builds; 2,000
// under the sanitizers or without NDEBUG), with the
// fraction of states left to FCL recorded.

#include "garrt/scene/sphere_checker.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/scene/scene.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::scene {
namespace {

#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr int kConfigurations = 2000;
#else
constexpr int kConfigurations = 100000;
#endif

bool covered(const Eigen::Vector3d& p, const std::vector<Ball>& balls) {
  for (const Ball& b : balls) {
    if ((p - b.centre).norm() <= b.radius + 1e-12) return true;
  }
  return false;
}

// Uniform points of the solid (primitives) or of the surface (meshes: vertices and triangle points).
std::vector<Eigen::Vector3d> points_of(const shape::Geometry& g, std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  if (const auto* m = std::get_if<shape::TriangleMesh>(&g)) {
    out = m->vertices;
    std::uniform_int_distribution<std::size_t> pick(0, m->triangles.size() - 1);
    for (int i = 0; i < n; ++i) {
      const auto& t = m->triangles[pick(rng)];
      double a = 0.5 * (u(rng) + 1.0), b = 0.5 * (u(rng) + 1.0);
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      out.push_back(m->vertices[t[0]] + a * (m->vertices[t[1]] - m->vertices[t[0]]) + b * (m->vertices[t[2]] - m->vertices[t[0]]));
    }
    return out;
  }
  const double r = shape::bounding_radius(g);
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d p(r * u(rng), r * u(rng), r * u(rng));
    const bool in = std::visit(shape::Overloaded{[&](const shape::Box& b) { return (p.cwiseAbs() - 0.5 * b.size).maxCoeff() <= 0.0; },
                                                 [&](const shape::Cylinder& c) {
                                                   return p.head<2>().norm() <= c.radius && std::fabs(p.z()) <= 0.5 * c.length;
                                                 },
                                                 [&](const shape::Sphere& s) { return p.norm() <= s.radius; },
                                                 [&](const shape::TriangleMesh&) { return false; }},
                               g);
    if (in) out.push_back(p);
  }
  // The corners and rims, where a cover is thinnest.
  if (const auto* b = std::get_if<shape::Box>(&g)) {
    for (int c = 0; c < 8; ++c) {
      out.emplace_back((c & 1 ? 0.5 : -0.5) * b->size.x(), (c & 2 ? 0.5 : -0.5) * b->size.y(), (c & 4 ? 0.5 : -0.5) * b->size.z());
    }
  }
  if (const auto* c = std::get_if<shape::Cylinder>(&g)) {
    for (int k = 0; k < 64; ++k) {
      const double a = 2.0 * kPi * k / 64.0;
      out.emplace_back(c->radius * std::cos(a), c->radius * std::sin(a), (k % 2 ? 0.5 : -0.5) * c->length);
    }
  }
  return out;
}

bool centre_inside(const shape::Geometry& g, const Eigen::Vector3d& p) {
  return std::visit(shape::Overloaded{[&](const shape::Box& b) { return (p.cwiseAbs() - 0.5 * b.size).maxCoeff() <= 1e-12; },
                                      [&](const shape::Cylinder& c) {
                                        return p.head<2>().norm() <= c.radius + 1e-12 && std::fabs(p.z()) <= 0.5 * c.length + 1e-12;
                                      },
                                      [&](const shape::Sphere& s) { return p.norm() <= s.radius + 1e-12; },
                                      [&](const shape::TriangleMesh&) { return true; }},
                    g);
}

TEST(SphereChecker, CoveringBallsContainEveryShape) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> len(0.005, 0.5);
  std::vector<shape::Geometry> shapes;
  for (int i = 0; i < 40; ++i) {
    shapes.push_back(shape::Box{Eigen::Vector3d(len(rng), len(rng), len(rng))});
    shapes.push_back(shape::Cylinder{len(rng), len(rng)});
    shapes.push_back(shape::Sphere{len(rng)});
  }
  shapes.push_back(shape::tessellate(shape::Cylinder{0.05, 0.2}, 24));
  shapes.push_back(shape::tessellate(shape::Sphere{0.1}, 16));
  for (const auto& g : shapes) {
    for (double excess : {0.002, 0.01, 0.05}) {
      const auto balls = covering_balls(g, excess, 48);
      ASSERT_FALSE(balls.empty());
      EXPECT_LE(balls.size(), 48u) << shape::describe(g);
      for (const auto& p : points_of(g, rng, 300)) ASSERT_TRUE(covered(p, balls)) << shape::describe(g) << " at " << p.transpose();
      for (const Ball& b : balls) {
        // The flag that lets a ball's centre prove a collision is set only when the centre is in the solid.
        if (b.centre_inside) {
          ASSERT_TRUE(centre_inside(g, b.centre)) << shape::describe(g);
        }
        if (std::holds_alternative<shape::TriangleMesh>(g)) {
          ASSERT_FALSE(b.centre_inside);
        }
      }
    }
  }
}

TEST(SphereChecker, FinerExcessGivesSmallerBalls) {
  const shape::Box plate{Eigen::Vector3d(0.3, 0.2, 0.02)};
  const auto coarse = covering_balls(plate, 0.05, 1000), fine = covering_balls(plate, 0.005, 1000);
  EXPECT_GT(fine.size(), coarse.size());
  EXPECT_LT(fine.front().radius, coarse.front().radius);
  EXPECT_LE(fine.front().radius - 0.01, 0.005 + 1e-12);  // radius − smallest half-edge ≤ excess
  EXPECT_THROW(covering_balls(plate, 0.0, 10), InvalidArgument);
  EXPECT_THROW(covering_balls(shape::Box{Eigen::Vector3d(0.0, 1.0, 1.0)}, 0.01, 10), InvalidArgument);
}

CollisionWorld slider(const shape::Shape& obstacle, double padding = 0.0) {
  CollisionOptions o;
  o.padding = padding;
  CollisionWorld w(robot::RobotModel::parse(test::slider_urdf(R"(<box size="0.2 0.1 0.1"/>)"), "slider.urdf"),
                   Eigen::Isometry3d::Identity(), o);
  w.add_environment("obstacle", {obstacle});
  return w;
}

BroadVerdict at_x(SphereChecker& c, double x) { return c.classify(Eigen::VectorXd::Constant(1, x)); }

TEST(SphereChecker, ConstructedCases) {
  for (const shape::Geometry& g : {shape::Geometry(shape::Box{Eigen::Vector3d(0.1, 0.1, 0.1)}),
                                   shape::Geometry(shape::Sphere{0.05}), shape::Geometry(shape::Cylinder{0.05, 0.1}),
                                   shape::Geometry(shape::tessellate(shape::Box{Eigen::Vector3d(0.1, 0.1, 0.1)}))}) {
    shape::Shape s{g, Eigen::Isometry3d::Identity()};
    s.pose.translation().x() = 1.0;
    for (double padding : {0.0, 0.02}) {
      CollisionWorld w = slider(s, padding);
      SphereChecker c(w);
      const bool mesh = std::holds_alternative<shape::TriangleMesh>(g);
      EXPECT_EQ(at_x(c, 0.0), BroadVerdict::kFree) << shape::describe(g);
      EXPECT_EQ(at_x(c, 1.0), mesh ? BroadVerdict::kUnknown : BroadVerdict::kCollision) << shape::describe(g);
      // Touching (0.1 + 0.05 apart) and 1 mm apart: undecided, FCL decides.
      EXPECT_EQ(at_x(c, 1.0 - 0.15 - padding), BroadVerdict::kUnknown) << shape::describe(g);
      EXPECT_EQ(at_x(c, 1.0 - 0.151 - padding), BroadVerdict::kUnknown) << shape::describe(g);
      for (double x = 0.5; x <= 1.5; x += 0.001) {
        const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, x);
        const BroadVerdict v = c.classify(q);
        const bool fcl = w.in_collision(q);
        if (fcl) {
          ASSERT_NE(v, BroadVerdict::kFree) << shape::describe(g) << " x " << x << " padding " << padding;
        }
        if (v == BroadVerdict::kCollision) {
          ASSERT_TRUE(fcl) << shape::describe(g) << " x " << x;
        }
      }
    }
  }
}

// A non-finite state is refused by every query (as by CollisionWorld's), not classified.
TEST(SphereChecker, NonFiniteStatesAreRefused) {
  const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml");
  CollisionWorld w(scene);
  SphereChecker c(w);
  Eigen::VectorXd q = scene.start;
  EXPECT_NO_THROW(c.classify(q));
  q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.classify(q), InvalidArgument);
  EXPECT_THROW(c.classify_rigid_with(q, scene.robot.tip_link()), InvalidArgument);
  std::vector<Ball> balls;
  std::vector<int> links;
  EXPECT_THROW(c.world_balls(q, balls, links), InvalidArgument);
  Eigen::MatrixXd states(6, 2);
  states.col(0) = scene.start;
  states.col(1) = q;
  BroadVerdict out[2];
  EXPECT_THROW(c.classify(states, out), InvalidArgument);
  EXPECT_THROW(c.classify(states, Eigen::MatrixXd::Zero(6, 2), out), InvalidArgument);
  states.col(1) = scene.start;
  Eigen::MatrixXd widths = Eigen::MatrixXd::Zero(6, 2);
  widths(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.classify(states, widths, out), InvalidArgument);
  EXPECT_THROW(in_collision_broad_first(c, w, q), InvalidArgument);
}

TEST(SphereChecker, BatchAgreesWithOneByOne) {
  const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env5.yaml");
  CollisionWorld w(scene);
  SphereChecker c(w);
  std::mt19937_64 rng(3);
  const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
  Eigen::MatrixXd states(6, SphereChecker::kBatch);
  int differ = 0;
  for (int rep = 0; rep < 200; ++rep) {
    for (Eigen::Index k = 0; k < states.cols(); ++k) {
      for (int i = 0; i < 6; ++i) states(i, k) = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    }
    std::array<BroadVerdict, SphereChecker::kBatch> batch{};
    c.classify(states, batch.data());
    for (Eigen::Index k = 0; k < states.cols(); ++k) {
      // "Free" does not depend on the other states of the batch; a batch stops early only once every
      // state is in collision or has more undecided pairs than noted, so one of them may prove a
      // collision the other left to FCL.
      const BroadVerdict one = c.classify(states.col(k)), in_batch = batch[static_cast<std::size_t>(k)];
      ASSERT_EQ(one == BroadVerdict::kFree, in_batch == BroadVerdict::kFree) << "state " << k;
      if (one != in_batch) ++differ;
    }
  }
  EXPECT_LT(differ, 200 * 8 / 10);
  EXPECT_THROW(c.classify(Eigen::MatrixXd::Zero(6, 9), nullptr), InvalidArgument);
  EXPECT_THROW(c.classify(Eigen::VectorXd::Zero(5)), InvalidArgument);
}

struct Tally {
  long free = 0, collision = 0, unknown = 0, fcl_collisions = 0, wrong_free = 0, wrong_collision = 0;
  long with_pairs = 0, wrong_pairs = 0;  // undecided states with noted pairs; FCL on them disagrees
};

Tally tally_random(const Scene& scene, int n, std::uint64_t seed) {
  CollisionWorld w(scene);
  SphereChecker c(w);
  std::mt19937_64 rng(seed);
  const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
  Eigen::VectorXd q(6);
  Tally t;
  for (int s = 0; s < n; ++s) {
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    const BroadVerdict v = c.classify(q);
    const bool fcl = w.in_collision(q);
    t.fcl_collisions += fcl;
    t.free += v == BroadVerdict::kFree;
    t.collision += v == BroadVerdict::kCollision;
    t.unknown += v == BroadVerdict::kUnknown;
    t.wrong_free += fcl && v == BroadVerdict::kFree;
    t.wrong_collision += !fcl && v == BroadVerdict::kCollision;
    std::size_t np = 0;
    bool complete = false;
    const ShapePair* pairs = c.undecided_pairs(0, np, &complete);
    if (v == BroadVerdict::kUnknown) {
      const bool noted = w.pairs_in_collision(q, pairs, np);
      t.wrong_pairs += noted && !fcl;  // a collision among the noted pairs is one
      if (complete) {
        ++t.with_pairs;
        t.wrong_pairs += noted != fcl;
      }
      t.wrong_pairs += fcl_undecided(c, w, 0, q) != fcl;
    }
  }
  return t;
}

TEST(SphereChecker, ConservativeOnRandomConfigurationsOfEveryScene) {
  for (const char* name : {"env1", "env2", "env3", "env4", "env5", "box1"}) {
    for (double padding : {0.0, 0.01}) {
      Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
      scene.collision.padding = padding;
      const int n = padding > 0.0 ? kConfigurations / 10 : kConfigurations;
      const Tally t = tally_random(scene, n, 11);
      const double fallback = static_cast<double>(t.unknown) / n;
      const double cleared = static_cast<double>(t.free) / static_cast<double>(n - t.fcl_collisions);
      std::printf("%s padding %.2f: %d configurations, FCL in collision %ld; broad free %ld (%.1f %% of the free), "
                  "collision %ld, to FCL %ld (%.2f %%, %ld of them on noted pairs); free where FCL collides %ld, "
                  "collision where FCL is free %ld, FCL on the noted pairs wrong %ld\n",
                  name, padding, n, t.fcl_collisions, t.free, 100.0 * cleared, t.collision, t.unknown, 100.0 * fallback,
                  t.with_pairs, t.wrong_free, t.wrong_collision, t.wrong_pairs);
      ::testing::Test::RecordProperty(std::string(name) + "_padding_" + std::to_string(padding) + "_fcl_fraction",
                                      std::to_string(fallback));
      EXPECT_EQ(t.wrong_free, 0) << name;
      EXPECT_EQ(t.wrong_collision, 0) << name;
      EXPECT_EQ(t.wrong_pairs, 0) << name;
      // Not hollow: the broad test clears most collision-free states and proves some collisions
      // (random states collide mostly with the robot itself, which it never proves).
      EXPECT_GT(cleared, padding > 0.0 ? 0.3 : 0.75) << name;
      EXPECT_GT(t.collision, t.fcl_collisions / 20) << name;
      EXPECT_GT(t.with_pairs, t.unknown / 4) << name;  // most undecided states go to FCL by their pairs
    }
  }
}

TEST(SphereChecker, BroadFirstAnswersAsFcl) {
  const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env4.yaml");
  CollisionWorld w(scene), fcl(scene);
  SphereChecker c(w);
  std::mt19937_64 rng(5);
  const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
  std::size_t calls = 0;
  Eigen::VectorXd q(6);
  for (int s = 0; s < 2000; ++s) {
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    ASSERT_EQ(in_collision_broad_first(c, w, q, &calls), fcl.in_collision(q));
  }
  // One FCL query per undecided state, two when its noted pairs were not all and are free.
  EXPECT_LE(calls, w.collision_checks());
  EXPECT_LE(w.collision_checks(), 2 * calls);
  EXPECT_LT(calls, 2000u);
}

TEST(SphereChecker, RigidWithTipJudgesTheToolAlone) {
  const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env5.yaml");
  CollisionWorld w(scene), fcl(scene);
  SphereChecker c(w);
  const robot::RobotModel& model = scene.robot;
  const int tip = model.tip_link();
  EXPECT_THROW(c.classify_rigid_with(Eigen::VectorXd::Zero(6), -1), InvalidArgument);
  EXPECT_THROW(c.classify_rigid_with(Eigen::VectorXd::Zero(6), static_cast<int>(model.links().size())), InvalidArgument);
  EXPECT_THROW(c.classify_rigid_with(Eigen::VectorXd::Zero(5), tip), InvalidArgument);
  std::mt19937_64 rng(9);
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  auto random_q = [&] {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    return q;
  };
  // The links rigid with the tip: their pose relative to it is the same at two configurations.
  std::vector<Eigen::Isometry3d> t1, t2;
  model.forward_kinematics(random_q(), t1);
  model.forward_kinematics(random_q(), t2);
  std::set<std::string> tool;
  for (std::size_t l = 0; l < t1.size(); ++l) {
    const Eigen::Isometry3d a = t1[static_cast<std::size_t>(tip)].inverse() * t1[l], b = t2[static_cast<std::size_t>(tip)].inverse() * t2[l];
    if ((a.matrix() - b.matrix()).norm() < 1e-9) tool.insert(model.links()[l].name);
  }
  ASSERT_GE(tool.size(), 2u);  // the last link and the gripper's
  int counts[3] = {0, 0, 0};
  for (int s = 0; s < 4000; ++s) {
    const Eigen::VectorXd q = random_q();
    const BroadVerdict v = c.classify_rigid_with(q, tip);
    ++counts[static_cast<int>(v)];
    bool tool_contact = false;
    for (const Contact& k : fcl.contacts(q)) {
      const bool env_pair = model.find_link(k.second) < 0;
      tool_contact = tool_contact || (env_pair && tool.count(k.first) > 0);
    }
    if (v == BroadVerdict::kCollision) {
      ASSERT_TRUE(tool_contact) << "state " << s;
    } else if (v == BroadVerdict::kFree) {
      ASSERT_FALSE(tool_contact) << "state " << s;
    } else {
      std::size_t n = 0;
      const ShapePair* pairs = c.undecided_pairs(0, n);
      ASSERT_GT(n, 0u);
      for (std::size_t i = 0; i < n; ++i) ASSERT_FALSE(pairs[i].other_is_robot);
      if (!tool_contact) {
        EXPECT_FALSE(fcl.pairs_in_collision(q, pairs, n)) << "state " << s;
      }
    }
  }
  std::printf("env5 tool alone, 4000 states: %d free, %d in collision, %d undecided\n", counts[0], counts[1], counts[2]);
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
}

TEST(SphereChecker, WorldBallsContainTheLinkShapes) {
  const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml");
  CollisionWorld w(scene);
  SphereChecker c(w);
  std::vector<Ball> balls;
  std::vector<int> links;
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.3, -0.2, 0.4, 1.0, -0.7, 2.0).finished();
  c.world_balls(q, balls, links);
  ASSERT_EQ(balls.size(), c.ball_count());
  std::vector<Eigen::Isometry3d> poses;
  w.link_poses(q, poses);
  std::mt19937_64 rng(9);
  const auto& model_links = w.model().links();
  for (std::size_t l = 0; l < model_links.size(); ++l) {
    std::vector<Ball> own;
    for (std::size_t i = 0; i < balls.size(); ++i) {
      if (links[i] == static_cast<int>(l)) own.push_back(balls[i]);
    }
    for (const auto& s : model_links[l].collision) {
      for (const auto& p : points_of(s.geometry, rng, 200)) ASSERT_TRUE(covered(poses[l] * (s.pose * p), own)) << model_links[l].name;
    }
  }
}

// travel(h) bounds how far every ball centre moves between q and q + d, |d_i| ≤ h_i, for the UP6
// (env1) and the UR5-like arm, whose chains differ; and it is not slack by orders of magnitude.
TEST(SphereChecker, TravelBoundsEveryBallCentre) {
  for (const char* name : {"env1", "ur5_env1"}) {
    const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
    CollisionWorld w(scene);
    SphereChecker c(w);
    std::mt19937_64 rng(17);
    const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
    std::vector<Ball> at_q, at_d;
    std::vector<int> links;
    double worst_ratio = 0.0;
    for (int rep = 0; rep < kConfigurations / 100; ++rep) {
      Eigen::VectorXd q(6), h(6), d(6);
      for (int i = 0; i < 6; ++i) {
        q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
        h[i] = std::uniform_real_distribution<double>(0.0, rep % 2 ? 0.02 : 0.3)(rng);
        d[i] = std::uniform_real_distribution<double>(-h[i], h[i])(rng);
      }
      c.world_balls(q, at_q, links);
      c.world_balls(q + d, at_d, links);
      double moved = 0.0;
      for (std::size_t i = 0; i < at_q.size(); ++i) moved = std::max(moved, (at_d[i].centre - at_q[i].centre).norm());
      const double bound = c.travel(h);
      ASSERT_LE(moved, bound) << name << " rep " << rep;
      worst_ratio = std::max(worst_ratio, moved / bound);
    }
    std::printf("%s: largest ball-centre motion / travel() bound %.3f\n", name, worst_ratio);
    EXPECT_GT(worst_ratio, 0.2) << name;  // a bound, not a wild over-estimate
    EXPECT_THROW(c.travel(Eigen::VectorXd::Zero(5)), InvalidArgument);
  }
}

// A joint box reported free holds no colliding configuration (its corners, its centre and random
// points inside, checked by FCL); a box reported in collision has a colliding centre; every scene,
// the robot's own collisions included.
TEST(SphereChecker, FreeJointBoxesHoldOnlyFreeConfigurations) {
  for (const char* name : {"env1", "env4", "env5", "box1"}) {
    const Scene scene = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
    CollisionWorld w(scene);
    SphereChecker c(w);
    std::mt19937_64 rng(19);
    const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
    Eigen::MatrixXd states(6, SphereChecker::kBatch), half(6, SphereChecker::kBatch);
    std::array<BroadVerdict, SphereChecker::kBatch> v{};
    long free = 0, collision = 0, boxes = 0, points = 0;
    for (int rep = 0; rep < kConfigurations / 200; ++rep) {
      for (Eigen::Index k = 0; k < states.cols(); ++k) {
        for (int i = 0; i < 6; ++i) {
          states(i, k) = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
          half(i, k) = std::uniform_real_distribution<double>(0.0, k % 2 ? 0.01 : 0.05)(rng);
        }
      }
      c.classify(states, half, v.data());
      for (Eigen::Index k = 0; k < states.cols(); ++k) {
        ++boxes;
        const BroadVerdict vk = v[static_cast<std::size_t>(k)];
        if (vk == BroadVerdict::kCollision) {
          ++collision;
          ASSERT_TRUE(w.in_collision(states.col(k))) << name;
        }
        if (vk != BroadVerdict::kFree) continue;
        ++free;
        for (int t = 0; t < 64 + 20; ++t) {
          Eigen::VectorXd q = states.col(k);
          for (int i = 0; i < 6; ++i) {
            const double u = t < 64 ? ((t >> i) & 1 ? 1.0 : -1.0) : std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
            q[i] += u * half(i, k);
          }
          ++points;
          ASSERT_FALSE(w.in_collision(q)) << name << " box " << boxes << " point " << t;
        }
      }
    }
    std::printf("%s: %ld joint boxes, %ld free (%ld configurations in them checked by FCL), %ld in collision\n", name, boxes,
                free, points, collision);
    EXPECT_GT(free, boxes / 10) << name;
    EXPECT_GT(collision, boxes / 50) << name;
    EXPECT_THROW(c.classify(states, -half, v.data()), InvalidArgument);
    EXPECT_THROW(c.classify(states, half.leftCols(2), v.data()), InvalidArgument);
  }
}

}  // namespace
}  // namespace garrt::scene
