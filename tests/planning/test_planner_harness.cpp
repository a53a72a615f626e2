// The planner harness (after OMPL's TestPlanner): every registered planner, with no test edits when
// one is added, on the shipped env1 scene with the density and map the scene names — solves it,
// respects the iteration cap, returns a valid path (from the scene's start to a goal configuration
// of the planner, passing the fine re-check), and repeats it for the same seed.

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cctype>
#include <map>
#include <string>

#include "garrt/planning/experiment.hpp"
#include "garrt/planning/planner_registry.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::planning {
namespace {

// A shipped scene and the inputs it names (density, map), read once.
struct Shipped {
  scene::Scene scene;
  ExperimentInputs inputs;
  explicit Shipped(const std::string& name)
      : scene(scene::load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml")) {
    inputs = resolve_inputs(scene, {}, registered_planner_names());
  }
};

const Shipped& env1() {
  static const Shipped e("env1");
  return e;
}
// env4: a bridge over the mug, so that no planner reaches a grasp in one iteration.
const Shipped& env4() {
  static const Shipped e("env4");
  return e;
}

class PlannerHarness : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
  ExperimentOptions options(int runs, std::uint64_t seed, std::size_t max_iterations = 20000) const {
    ExperimentOptions o;
    o.planners = {GetParam()};
    o.runs = runs;
    o.seed = seed;
    o.max_iterations = max_iterations;
    o.time_limit_s = 10.0;
    o.threads = 1;
    o.gr_rrt_max_components = 4;  // GR-RRT's EM fit, the slowest preparation: kept small here
    return o;
  }
  ExperimentResult run(const ExperimentOptions& o, const Shipped& where = env1()) const {
    return run_experiment(where.scene, where.inputs, o);
  }
  // The two runs of env1 with seed 1, once per planner (shared by the tests).
  const ExperimentResult& solved() const {
    static std::map<std::string, ExperimentResult> cache;
    auto it = cache.find(GetParam());
    if (it == cache.end()) it = cache.emplace(GetParam(), run(options(2, 1))).first;
    return it->second;
  }
};

TEST_P(PlannerHarness, SolvesEnv1WithAValidPathToAGoal) {
  const ExperimentOptions o = options(2, 1);
  const auto& r = solved();
  ASSERT_EQ(r.planners.size(), 1u);
  EXPECT_EQ(r.planners[0].planner, GetParam());
  for (const auto& run : r.planners[0].runs) {
    SCOPED_TRACE("run " + std::to_string(run.run));
    ASSERT_EQ(run.status, PlanStatus::kExactSolution) << to_string(run.status);
    ASSERT_GE(run.path.size(), 2u);
    EXPECT_EQ(run.path.front(), env1().scene.start);
    EXPECT_TRUE(run.ends_in_goal);
    EXPECT_TRUE(run.path_valid_fine);
    EXPECT_GE(run.iterations, 1u);
    EXPECT_LE(run.iterations, o.max_iterations);
    EXPECT_GE(run.goal_draws.valid, 1u);
    EXPECT_GT(run.collision_checks, 0u);
  }
}

// A cap of one iteration in env4 (in env1, GA-RRT's first goal draw may connect on the straight
// line at once): the run ends unsolved at the cap — iteration_limit, or no_goal when no goal
// configuration was valid by then (or timeout, see below).
TEST_P(PlannerHarness, RespectsTheIterationCap) {
  const ExperimentOptions o = options(3, 2, 1);
  const auto r = run(o, env4());
  for (const auto& run : r.planners[0].runs) {
    SCOPED_TRACE("run " + std::to_string(run.run));
    EXPECT_FALSE(run.success());
    // An OMPL planner stopped by the cap on its goal region's draws (the cap counts those too)
    // reports timeout (plan_with_ompl()); the clock did not stop it.
    const bool capped = run.status == PlanStatus::kIterationLimit || run.status == PlanStatus::kNoGoal ||
                        (run.status == PlanStatus::kTimeout && run.time_s < 0.5 * o.time_limit_s);
    EXPECT_TRUE(capped) << to_string(run.status) << " after " << run.time_s << " s";
    EXPECT_LE(run.iterations, o.max_iterations);
    EXPECT_TRUE(run.path.empty());
  }
}

TEST_P(PlannerHarness, SameSeedSamePath) {
  const auto& a = solved();
  const auto b = run(options(2, 1));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto &x = a.planners[0].runs[i], &y = b.planners[0].runs[i];
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.iterations, y.iterations);
    EXPECT_EQ(x.collision_checks, y.collision_checks);
    EXPECT_EQ(x.raw_vertices, y.raw_vertices);
    EXPECT_EQ(x.raw_length_rad, y.raw_length_rad);
    EXPECT_EQ(x.path, y.path);
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Registered, PlannerHarness, ::testing::ValuesIn(registered_planner_names()), test_name);

}  // namespace
}  // namespace garrt::planning
