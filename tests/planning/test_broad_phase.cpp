// The sphere broad phase in planning: motion checks answer as FCL's (bisection order and batches
// change only how many states are checked), the experiment plans the same paths with and without
// it, and every state along the paths GA-RRT plans in the five scenes is never "free" by the broad
// test where FCL reports a collision.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/planning/experiment.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/scene/sphere_checker.hpp"
#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr int kRunsPerScene = 2;
constexpr int kMotions = 300;
#else
constexpr int kRunsPerScene = 6;
constexpr int kMotions = 1000;
#endif

robot::Joints6 random_q(const PlanningContext& c, std::mt19937_64& rng) {
  robot::Joints6 q;
  for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(c.lower()[i], c.upper()[i])(rng);
  return q;
}

TEST(BroadPhase, MotionChecksAnswerAsFcl) {
  for (const char* name : {"env4", "env5"}) {
    const auto scene = testing::load_test_scene(name);
    PlanningContext fast(scene), exact(scene, ContextOptions{1.0, 0.01, 0.0, false});
    std::mt19937_64 rng(21);
    int valid = 0, invalid = 0;
    for (int m = 0; m < kMotions; ++m) {
      const robot::Joints6 a = random_q(fast, rng);
      robot::Joints6 b = random_q(fast, rng);
      if (m % 2) b = a + (b - a).normalized() * 0.3;  // an RRT extension step
      b = b.cwiseMax(fast.lower()).cwiseMin(fast.upper());
      const bool ok = exact.motion_valid(a, b);
      ASSERT_EQ(fast.motion_valid(a, b), ok) << name << " motion " << m;
      ASSERT_EQ(fast.motion_valid_prefix(a, b), exact.motion_valid_prefix(a, b)) << name << " motion " << m;
      ++(ok ? valid : invalid);
    }
    EXPECT_GT(valid, kMotions / 20) << name;
    EXPECT_GT(invalid, kMotions / 20) << name;
    EXPECT_EQ(exact.fcl_checks(), exact.collision_checks());
    EXPECT_LT(fast.fcl_checks(), fast.collision_checks() / 2) << name;
    std::printf("%s: %d motions (%d valid); states checked %zu broad-first (%zu by FCL), %zu FCL only\n", name, kMotions,
                valid, fast.collision_checks(), fast.fcl_checks(), exact.collision_checks());
  }
}

// Non-finite states: invalid for every check, with or without the broad phase (the SphereChecker
// refuses them), and motion_segments() of a motion far outside the limits was an undefined cast
// (it gave 0, below the promised 1).
TEST(BroadPhase, NonFiniteAndFarStatesAreInvalid) {
  const auto scene = testing::load_test_scene("env1");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const bool broad : {true, false}) {
    PlanningContext c(scene, ContextOptions{1.0, 0.01, 0.0, broad});
    const robot::Joints6 a = scene.start;
    robot::Joints6 bad = a, far = a;
    bad[1] = nan;
    far[1] = 1e300;
    EXPECT_FALSE(c.is_valid(bad));
    EXPECT_FALSE(c.motion_valid(a, bad));
    EXPECT_FALSE(c.motion_valid(bad, a));
    EXPECT_EQ(c.motion_valid_prefix(a, bad), 0u);
    EXPECT_EQ(c.motion_valid_prefix(bad, a), 0u);
    const robot::Joints6 qs[3] = {a, bad, a};
    bool ok[3] = {false, true, false};
    EXPECT_EQ(c.valid_states(qs, 3, ok), 2u);
    EXPECT_TRUE(ok[0] && !ok[1] && ok[2]);
    EXPECT_THROW(c.tool_in_collision(bad), InvalidArgument);
    EXPECT_EQ(c.motion_segments(a, far), std::size_t{1} << 53);
    robot::Joints6 infinite = a;
    infinite[0] = inf;
    EXPECT_EQ(c.motion_segments(a, infinite), std::size_t{1} << 53);
    EXPECT_EQ(c.motion_segments(a, bad), 1u);
    EXPECT_FALSE(c.motion_valid(a, far));
    EXPECT_EQ(c.motion_valid_prefix(a, far), 0u);
  }
}

// A context keeps a reference to its scene: a temporary scene would dangle, so it does not compile.
TEST(BroadPhase, AContextRefusesATemporaryScene) {
  static_assert(std::is_constructible_v<PlanningContext, const scene::Scene&>);
  static_assert(!std::is_constructible_v<PlanningContext, scene::Scene>);
  static_assert(!std::is_constructible_v<PlanningContext, scene::Scene&&, const ContextOptions&>);
  EXPECT_FALSE((std::is_constructible_v<PlanningContext, scene::Scene>));
}

TEST(BroadPhase, ValidStatesAnswersAsIsValid) {
  for (const char* name : {"env2", "env5"}) {
    const auto scene = testing::load_test_scene(name);
    PlanningContext fast(scene), exact(scene, ContextOptions{1.0, 0.01, 0.0, false});
    std::mt19937_64 rng(23);
    std::vector<robot::Joints6> qs;
    std::array<bool, 20> ok{};
    long valid = 0, total = 0;
    for (int rep = 0; rep < kMotions / 4; ++rep) {
      const std::size_t n = 1 + static_cast<std::size_t>(rep % 20);
      qs.clear();
      for (std::size_t i = 0; i < n; ++i) {
        robot::Joints6 q = random_q(fast, rng);
        if (i == 3) q[1] = fast.upper()[1] + 0.01;  // outside the limits
        qs.push_back(q);
      }
      const std::size_t got = fast.valid_states(qs.data(), n, ok.data());
      std::size_t expect = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const bool v = exact.is_valid(qs[i]);
        ASSERT_EQ(ok[i], v) << name << " batch " << rep << " state " << i;
        expect += v ? 1 : 0;
      }
      EXPECT_EQ(got, expect);
      valid += static_cast<long>(expect);
      total += static_cast<long>(n);
    }
    EXPECT_GT(valid, total / 20) << name;
    EXPECT_LT(valid, total - total / 20) << name;
    EXPECT_LT(fast.fcl_checks(), exact.fcl_checks() / 2) << name;
  }
}

TEST(BroadPhase, TheExperimentPlansTheSamePaths) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env4");
  ExperimentInputs in;
  in.density = density::DensityDocument{testing::handle_density(), {{"object", "mug"}}};
  in.map = testing::test_map();
  ExperimentOptions o;
  o.planners = {"ga-rrt", "rrtconnect-density"};
  o.runs = 3;
  o.seed = 5;
  const auto fast = run_experiment(scene, in, o);
  o.broad_phase = false;
  const auto exact = run_experiment(scene, in, o);
  for (std::size_t p = 0; p < fast.planners.size(); ++p) {
    for (std::size_t r = 0; r < fast.planners[p].runs.size(); ++r) {
      const RunResult &x = fast.planners[p].runs[r], &y = exact.planners[p].runs[r];
      EXPECT_EQ(x.status, y.status);
      EXPECT_EQ(x.iterations, y.iterations);
      EXPECT_EQ(x.path, y.path);
      EXPECT_EQ(y.fcl_checks, y.collision_checks);
      EXPECT_LT(x.fcl_checks, x.collision_checks);
    }
  }
  EXPECT_EQ(results_to_json(fast)["settings"]["collision_check"], "spheres+fcl");
  EXPECT_EQ(results_to_json(exact)["settings"]["collision_check"], "fcl");
}

TEST(BroadPhase, NeverFreeWhereFclCollidesAlongPlannedPaths) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  for (const char* name : {"env1", "env2", "env3", "env4", "env5"}) {
    const auto scene = scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
    const auto in = resolve_inputs(scene, {}, {"ga-rrt"});
    ExperimentOptions o;
    o.runs = kRunsPerScene;
    o.goal_min_map_grade = 0.7;
    const auto result = run_experiment(scene, in, o);
    scene::CollisionWorld world(scene);
    scene::SphereChecker checker(world);
    long states = 0, undecided = 0, solved = 0;
    for (const auto& run : result.planners[0].runs) {
      solved += run.success();
      for (std::size_t i = 1; i < run.path.size(); ++i) {
        const robot::Joints6 &a = run.path[i - 1], &b = run.path[i];
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.1 * kPi / 180.0))));
        for (int k = 0; k <= n; ++k) {
          const robot::Joints6 q = a + (b - a) * (static_cast<double>(k) / n);
          const scene::BroadVerdict v = checker.classify(q);
          if (world.in_collision(q)) {
            ASSERT_NE(v, scene::BroadVerdict::kFree) << name << " run " << run.run;
          }
          ++states;
          undecided += v == scene::BroadVerdict::kUnknown;
        }
      }
    }
    EXPECT_GT(solved, 0) << name;
    std::printf("%s: %ld states along %ld paths, %.1f %% left to FCL\n", name, states, solved,
                states ? 100.0 * static_cast<double>(undecided) / static_cast<double>(states) : 0.0);
  }
}

}  // namespace
}  // namespace garrt::planning
