#include "garrt/planning/goal_sampler.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "garrt/density/density_json.hpp"
#include "garrt/error.hpp"
#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

using testing::handle_density;
using testing::handle_grasp_m;
using testing::load_test_scene;

TEST(Units, ToAndFromMetres) {
  geometry::Pose p{Eigen::Vector3d(6.9, 0, 5), testing::handle_quaternion()};
  const Eigen::Isometry3d m = to_metres(p, 0.01);
  EXPECT_NEAR(m.translation().x(), 0.069, 1e-15);
  EXPECT_NEAR((from_metres(m, 0.01).position - p.position).norm(), 0.0, 1e-12);
}

TEST(Roll, RolledPoseKeepsApproachAndFlipsJaws) {
  const Eigen::Isometry3d a = handle_grasp_m();
  const Eigen::Isometry3d b = rolled_180(a);
  EXPECT_NEAR((a.translation() - b.translation()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.linear().col(2) - b.linear().col(2)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.linear().col(1) + b.linear().col(1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((rolled_180(b).matrix() - a.matrix()).norm(), 0.0, 1e-15);
}

TEST(PlanningContext, IkSolutionsReachThePoseAndRespectLimits) {
  const auto scene = load_test_scene("env1");
  PlanningContext ctx(scene);
  robot::IkSolutions ik;
  ASSERT_GT(ctx.solve_ik(handle_grasp_m(), ik), 0u);
  for (const auto& q : ik) {
    EXPECT_TRUE((q.array() >= ctx.lower().array()).all() && (q.array() <= ctx.upper().array()).all());
    EXPECT_NEAR((ctx.object_T_tcp(q).matrix() - handle_grasp_m().matrix()).norm(), 0.0, 1e-9);
  }
  EXPECT_TRUE(ctx.is_valid(scene.start));
  EXPECT_FALSE(ctx.is_valid(ctx.upper().array() + 0.1));
  const std::size_t before = ctx.collision_checks();
  ctx.is_valid(scene.start);
  EXPECT_EQ(ctx.collision_checks(), before + 1);
  // OMPL's resolution: 1° of joint motion relative to the space's extent.
  const auto& si = ctx.space_information();
  EXPECT_NEAR(si->getStateValidityCheckingResolution() * si->getMaximumExtent(), 3.14159265358979323846 / 180.0, 1e-12);
}

TEST(PlanningContext, LeverArmsBoundTheDisplacementOfTheTcp) {
  const auto scene = load_test_scene("env1");
  ContextOptions o;
  o.motion_step = 0.01;
  PlanningContext ctx(scene, o);
  const auto& r = ctx.lever_arms();
  // The shoulder joints carry the whole arm (> 1.2 m), the wrist only the gripper (< 0.5 m).
  EXPECT_GT(r[0], 1.2);
  EXPECT_GT(r[1], 1.2);
  EXPECT_LT(r[4], 0.5);
  EXPECT_LT(r[5], 0.3);
  EXPECT_GT(r[5], 0.05);  // the palm is wider than 5 cm about the tool axis
  // Along any small motion, the TCP moves at most Σ r_i |Δq_i|.
  stats::Engine g = stats::make_engine(8);
  for (int k = 0; k < 200; ++k) {
    robot::Joints6 a, d;
    for (int i = 0; i < 6; ++i) {
      a[i] = stats::uniform(g, ctx.lower()[i], ctx.upper()[i]);
      d[i] = stats::uniform(g, -0.01, 0.01);
    }
    const double moved = (ctx.object_T_tcp(a + d).translation() - ctx.object_T_tcp(a).translation()).norm();
    double bound = 0.0;
    for (int i = 0; i < 6; ++i) bound += r[static_cast<std::size_t>(i)] * std::fabs(d[i]);
    EXPECT_LE(moved, bound);
  }
  robot::Joints6 a = scene.start, b = scene.start;
  b[0] += 0.1;  // 0.1 rad of the shoulder: > 12 cm at the far end → > 12 segments of 1 cm
  EXPECT_GT(ctx.motion_segments(a, b), 12u);
  b = scene.start;
  b[5] += 0.1;  // 0.1 rad of the tool roll: < 3 cm
  EXPECT_LE(ctx.motion_segments(a, b), 3u);
  EXPECT_EQ(ctx.motion_segments(a, a), 1u);
}

TEST(PlanningContext, RejectsBadOptions) {
  const auto scene = load_test_scene("env1");
  EXPECT_THROW(PlanningContext(scene, ContextOptions{0.0}), InvalidArgument);
}

TEST(GoalSampler, DrawsCollisionFreeConfigurationsOfTheGrasp) {
  const auto scene = load_test_scene("env1");
  PlanningContext ctx(scene);
  GoalSampler sampler(ctx, fixed_pose_source(handle_grasp_m()));
  stats::Engine g = stats::make_engine(3);
  std::vector<robot::Joints6> out;
  Eigen::Isometry3d drawn;
  const std::size_t n = sampler.draw(g, out, &drawn);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(out.size(), n);
  EXPECT_NEAR((drawn.matrix() - handle_grasp_m().matrix()).norm(), 0.0, 0.0);
  bool saw_rolled = false;
  for (const auto& q : out) {
    EXPECT_TRUE(ctx.is_valid(q));
    const Eigen::Isometry3d t = ctx.object_T_tcp(q);
    const bool same = (t.matrix() - handle_grasp_m().matrix()).norm() < 1e-9;
    const bool rolled = (t.matrix() - rolled_180(handle_grasp_m()).matrix()).norm() < 1e-9;
    EXPECT_TRUE(same || rolled);
    saw_rolled = saw_rolled || rolled;
  }
  EXPECT_TRUE(saw_rolled);
  EXPECT_EQ(sampler.counts().drawn, 1u);
  EXPECT_EQ(sampler.counts().ik_solved, 1u);
  EXPECT_EQ(sampler.counts().valid, 1u);
  EXPECT_EQ(sampler.counts().configurations, n);

  // Without the roll: only the pose itself, fewer configurations.
  GoalSampler plain(ctx, fixed_pose_source(handle_grasp_m()), GoalSamplerOptions{false});
  std::vector<robot::Joints6> only;
  plain.draw(g, only);
  EXPECT_LT(only.size(), n);
  for (const auto& q : only) EXPECT_NEAR((ctx.object_T_tcp(q).matrix() - handle_grasp_m().matrix()).norm(), 0.0, 1e-9);
}

TEST(GoalSampler, CagedObjectHasIkButNoValidConfiguration) {
  const auto scene = load_test_scene("env1", testing::kCage);
  PlanningContext ctx(scene);
  GoalSampler sampler(ctx, density_pose_source(handle_density()));
  stats::Engine g = stats::make_engine(5);
  std::vector<robot::Joints6> out;
  for (int i = 0; i < 20; ++i) sampler.draw(g, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(sampler.counts().drawn, 20u);
  EXPECT_GT(sampler.counts().ik_solved, 0u);
  EXPECT_EQ(sampler.counts().valid, 0u);
}

// The tool check (once per pose, on its first IK solution) rejects a pose only when every one of
// its solutions collides: the sampler keeps exactly the configurations that checking each solution
// by FCL keeps, in the mug's cluttered scenes, on draws from the shipped density.
TEST(GoalSampler, ToolCheckKeepsEveryValidConfiguration) {
  const auto doc = density::read_density(std::string(GARRT_DATA_DIR) + "/objects/mug/density.json");
  for (const char* name : {"env1", "env4", "env5"}) {
    const auto scene = load_test_scene(name);
    PlanningContext fast(scene), exact(scene, ContextOptions{1.0, 0.01, 0.0, false});
    GoalSampler a(fast, density_pose_source(doc.mixture)), b(exact, density_pose_source(doc.mixture));
    stats::Engine ga = stats::make_engine(17), gb = stats::make_engine(17), gp = stats::make_engine(18);
    const PoseSource poses = density_pose_source(doc.mixture);
    std::vector<robot::Joints6> qa, qb;
    robot::IkSolutions ik;
    int tool_hits = 0, kept = 0;
    constexpr int kDraws = 200;
    for (int i = 0; i < kDraws; ++i) {
      qa.clear();
      qb.clear();
      a.draw(ga, qa);
      b.draw(gb, qb);
      ASSERT_EQ(qa, qb) << name << " draw " << i;
      kept += qa.empty() ? 0 : 1;
      // Directly: a pose whose tool collides has no valid solution.
      fast.solve_ik(poses(gp), ik);
      if (ik.empty() || !fast.tool_in_collision(ik[0])) continue;
      ++tool_hits;
      for (const auto& q : ik) ASSERT_FALSE(exact.is_valid(q)) << name << " draw " << i;
    }
    EXPECT_EQ(a.counts().configurations, b.counts().configurations);
    EXPECT_GT(kept, 0) << name;
    std::printf("%s: %d of %d draws kept, %d poses with the tool in collision\n", name, kept, kDraws, tool_hits);
    if (std::string(name) == "env5") {
      EXPECT_GT(tool_hits, kDraws / 4);  // env5's blocks stop most approaches
    }
  }
}

TEST(DensityPoseSource, ConvertsUnitsAndChecksTheFrame) {
  stats::Engine g1 = stats::make_engine(11), g2 = stats::make_engine(11);
  const Eigen::Isometry3d a = density_pose_source(handle_density(200.0, "cm"))(g1);
  const Eigen::Isometry3d b = density_pose_source(handle_density(200.0, "mm"))(g2);
  EXPECT_NEAR((a.matrix() - b.matrix()).norm(), 0.0, 1e-12);  // the same density in other units
  EXPECT_NEAR((a.translation() - handle_grasp_m().translation()).norm(), 0.0, 0.02);
  const density::Mixture world({density::Component(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                                   testing::handle_quaternion(), 10.0)},
                               density::OrientationModel::kAntipodalVmf, "cm", "world");
  EXPECT_THROW(density_pose_source(world), InvalidArgument);
  const density::Mixture feet({density::Component(1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                                  testing::handle_quaternion(), 10.0)},
                              density::OrientationModel::kAntipodalVmf, "ft", "object");
  EXPECT_THROW(density_pose_source(feet), InvalidArgument);
}

}  // namespace
}  // namespace garrt::planning
