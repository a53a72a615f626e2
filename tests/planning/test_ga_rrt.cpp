#include "garrt/planning/ga_rrt.hpp"

#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "garrt/error.hpp"
#include "garrt/planning/density_goal_region.hpp"
#include "garrt/planning/smoothing.hpp"
#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

namespace ob = ompl::base;

struct Plan {
  PlanStatus status;
  std::size_t iterations;
  GoalDrawCounts draws;
  std::vector<robot::Joints6> path;
};

Plan plan(PlanningContext& ctx, const density::Mixture& mixture, std::uint64_t seed, const GaRrtOptions& options = {},
          double time_limit = 30.0) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto& si = ctx.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(ctx.scene().start, start.get());
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<DensityGoalRegion>(ctx, mixture));
  GaRrt planner(si, options, seed);
  planner.setProblemDefinition(pdef);
  planner.setup();
  const ob::PlannerStatus st = planner.solve(ob::timedPlannerTerminationCondition(time_limit));
  EXPECT_EQ(st == ob::PlannerStatus::EXACT_SOLUTION, planner.status() == PlanStatus::kExactSolution);
  if (planner.status() == PlanStatus::kExactSolution) {
    EXPECT_TRUE(pdef->hasExactSolution());
    EXPECT_EQ(pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>()->getStateCount(), planner.solution().size());
  }
  return {planner.status(), planner.iterations(), planner.goal_draws(), planner.solution()};
}

TEST(PlanStatus, Names) {
  EXPECT_EQ(to_string(PlanStatus::kExactSolution), "exact_solution");
  EXPECT_EQ(to_string(PlanStatus::kNoGoal), "no_goal");
  EXPECT_EQ(to_string(PlanStatus::kIterationLimit), "iteration_limit");
  EXPECT_EQ(to_string(PlanStatus::kTimeout), "timeout");
  EXPECT_EQ(to_ompl_status(PlanStatus::kNoGoal), ob::PlannerStatus::INVALID_GOAL);
}

TEST(GaRrt, OpenSceneIsSolvedOnTheStraightLine) {
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  const Plan p = plan(ctx, testing::handle_density(), 1);
  ASSERT_EQ(p.status, PlanStatus::kExactSolution);
  ASSERT_GE(p.path.size(), 2u);
  EXPECT_NEAR((p.path.front() - scene.start).norm(), 0.0, 0.0);
  // The last vertex is a goal configuration: its TCP pose lies in the density's region.
  DensityGoalRegion region(ctx, testing::handle_density());
  EXPECT_TRUE(region.contains(ctx.object_T_tcp(p.path.back())));
  // Vertex removal leaves the straight line, and it is free of collision at 0.1°.
  std::vector<robot::Joints6> smoothed = p.path;
  smooth_path(ctx.space_information(), smoothed, {}, 7);
  EXPECT_EQ(smoothed.size(), 2u);
  EXPECT_NEAR((smoothed.back() - p.path.back()).norm(), 0.0, 0.0);  // the grasp is kept
  EXPECT_TRUE(path_valid_at_resolution(ctx, smoothed, 0.1));
  EXPECT_TRUE(path_valid_at_resolution(ctx, p.path, 0.1));
  EXPECT_LE(p.draws.valid, p.draws.ik_solved);
  EXPECT_LE(p.draws.ik_solved, p.draws.drawn);
  EXPECT_GE(p.draws.valid, 1u);
}

// The planner's settings as OMPL parameters (what OMPL's benchmarking tools set).
TEST(GaRrt, SettingsAreOmplParameters) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto solve = [&](const std::string& range, std::string* reported) {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace());
    PlanningContext::to_state(scene.start, start.get());
    pdef->addStartState(start);
    pdef->setGoal(std::make_shared<DensityGoalRegion>(ctx, testing::handle_density()));
    GaRrt planner(si, {}, 3);
    for (const char* name : {"range", "p_sample", "max_iterations", "connect_new_goals"}) {
      EXPECT_TRUE(planner.params().hasParam(name)) << name;
    }
    EXPECT_TRUE(planner.params().setParam("range", range));
    *reported = planner.params()["range"].getValue();
    planner.setProblemDefinition(pdef);
    planner.setup();
    EXPECT_EQ(planner.effective_range(), std::stod(range));
    planner.solve(ob::timedPlannerTerminationCondition(30.0));
    EXPECT_EQ(planner.status(), PlanStatus::kExactSolution);
    return planner.solution();
  };
  std::string reported;
  const auto coarse = solve("0.5", &reported);
  EXPECT_EQ(std::stod(reported), 0.5);
  const auto fine = solve("0.1", &reported);
  EXPECT_EQ(std::stod(reported), 0.1);
  // Every EXTEND step is at most the range: the path's segments are, and the finer range needs
  // more of them.
  auto longest = [](const std::vector<robot::Joints6>& path) {
    double l = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) l = std::max(l, (path[i] - path[i - 1]).norm());
    return l;
  };
  ASSERT_GE(coarse.size(), 2u);
  EXPECT_LE(longest(coarse), 0.5 + 1e-12);
  EXPECT_LE(longest(fine), 0.1 + 1e-12);
  EXPECT_GT(fine.size(), coarse.size());

  // The other parameters reach the options; a bad value is refused.
  GaRrt planner(si, {}, 3);
  EXPECT_TRUE(planner.params().setParam("p_sample", "0.4"));
  EXPECT_TRUE(planner.params().setParam("max_iterations", "123"));
  EXPECT_TRUE(planner.params().setParam("connect_new_goals", "0"));
  EXPECT_EQ(planner.options().p_sample, 0.4);
  EXPECT_EQ(planner.options().max_iterations, 123u);
  EXPECT_FALSE(planner.options().connect_new_goals);
  EXPECT_EQ(planner.getPSample(), 0.4);
  EXPECT_FALSE(planner.params().setParam("p_sample", "1.5"));  // InvalidArgument, caught by OMPL
  // OMPL's std::size_t parameter read "-5" as 2^64 − 5.
  for (const char* bad : {"-5", "-0", "0", "", "12x", " 7", "1e3", "99999999999999999999999"}) {
    EXPECT_FALSE(planner.params().setParam("max_iterations", bad)) << bad;
    EXPECT_EQ(planner.options().max_iterations, 123u) << bad;
  }
  EXPECT_EQ(planner.params()["max_iterations"].getValue(), "123");
  EXPECT_EQ(planner.options().p_sample, 0.4);
  EXPECT_THROW(planner.setPSample(1.5), InvalidArgument);
}

// A second solve() without clear() plans again (it reported invalid_start: the first had consumed
// the problem's start states).
TEST(GaRrt, SolvingTwiceWithoutClearPlansTwice) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<DensityGoalRegion>(ctx, testing::handle_density()));
  GaRrt planner(si, {}, 5);
  planner.setProblemDefinition(pdef);
  planner.setup();
  for (int run = 0; run < 2; ++run) {
    EXPECT_EQ(planner.solve(ob::timedPlannerTerminationCondition(30.0)), ob::PlannerStatus::EXACT_SOLUTION) << run;
    ASSERT_EQ(planner.status(), PlanStatus::kExactSolution) << run;
    ASSERT_GE(planner.solution().size(), 2u);
    EXPECT_EQ((planner.solution().front() - scene.start).norm(), 0.0) << run;
  }
}

// The iteration cap set as an OMPL parameter: a caged object ends after exactly that many.
TEST(GaRrt, MaxIterationsParameterCapsTheRun) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env1", testing::kCage);
  PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<DensityGoalRegion>(ctx, testing::handle_density()));
  GaRrt planner(si, {}, 3);
  ASSERT_TRUE(planner.params().setParam("max_iterations", "7"));
  planner.setProblemDefinition(pdef);
  planner.setup();
  planner.solve(ob::timedPlannerTerminationCondition(30.0));
  EXPECT_EQ(planner.iterations(), 7u);
  EXPECT_EQ(planner.status(), PlanStatus::kNoGoal);
}

TEST(GaRrt, EnclosedObjectEndsWithNoGoalWithinTheCap) {
  const auto scene = testing::load_test_scene("env1", testing::kCage);
  PlanningContext ctx(scene);
  GaRrtOptions o;
  o.max_iterations = 300;
  const Plan p = plan(ctx, testing::handle_density(), 1, o);
  EXPECT_EQ(p.status, PlanStatus::kNoGoal);
  EXPECT_EQ(p.iterations, 300u);
  EXPECT_EQ(p.draws.drawn, 300u);  // no goal root: a draw every iteration
  EXPECT_EQ(p.draws.valid, 0u);
  EXPECT_GT(p.draws.ik_solved, 0u);
  EXPECT_TRUE(p.path.empty());
}

TEST(GaRrt, TimeLimitStopsBeforeTheFirstIteration) {
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  const Plan p = plan(ctx, testing::handle_density(), 2, {}, 0.0);
  EXPECT_EQ(p.status, PlanStatus::kTimeout);  // stopped by the limit before any goal was drawn (not no_goal)
  EXPECT_EQ(p.iterations, 0u);
  EXPECT_TRUE(p.path.empty());
}

TEST(GaRrt, IterationCapWithGoalsButNoConnection) {
  // env4 with p_sample = 1: every iteration draws goals, so the start tree only grows by CONNECT
  // towards new roots; with connect_new_goals off it never grows and cannot reach them.
  const auto scene = testing::load_test_scene("env4");
  PlanningContext ctx(scene);
  GaRrtOptions o;
  o.p_sample = 1.0;
  o.connect_new_goals = false;
  o.max_iterations = 50;
  const Plan p = plan(ctx, testing::handle_density(), 2, o);
  EXPECT_EQ(p.status, PlanStatus::kIterationLimit);
  EXPECT_EQ(p.iterations, 50u);
  EXPECT_EQ(p.draws.drawn, 50u);
}

TEST(GaRrt, SameSeedSameBitsDifferentSeedDifferentPath) {
  // env4: a bridge over the mug, so the trees grow and randomness matters.
  const auto scene = testing::load_test_scene("env4");
  PlanningContext ctx(scene);
  const auto d = testing::handle_density();
  const Plan a = plan(ctx, d, 42);
  const Plan b = plan(ctx, d, 42);
  PlanningContext other(scene);  // a fresh context: no state carried between runs
  const Plan c = plan(other, d, 42);
  ASSERT_EQ(a.status, PlanStatus::kExactSolution);
  ASSERT_EQ(a.path.size(), b.path.size());
  ASSERT_EQ(a.path.size(), c.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i], b.path[i]);  // bit-identical
    EXPECT_EQ(a.path[i], c.path[i]);
  }
  EXPECT_EQ(a.iterations, b.iterations);
  bool differs = false;
  for (std::uint64_t s = 43; s < 48 && !differs; ++s) {
    const Plan e = plan(ctx, d, s);
    differs = e.path.size() != a.path.size() || e.path.back() != a.path.back();
  }
  EXPECT_TRUE(differs);
}

TEST(GaRrt, ReturnedPathsAreCollisionFreeAtAFineResolution) {
  const auto scene = testing::load_test_scene("env4");
  PlanningContext ctx(scene);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Plan p = plan(ctx, testing::handle_density(), seed);
    if (p.status != PlanStatus::kExactSolution) continue;
    EXPECT_TRUE(path_valid_at_resolution(ctx, p.path, 0.1)) << "seed " << seed;
    std::vector<robot::Joints6> s = p.path;
    smooth_path(ctx.space_information(), s, {}, seed);
    EXPECT_TRUE(path_valid_at_resolution(ctx, s, 0.1)) << "seed " << seed;
    EXPECT_LE(s.size(), p.path.size());
  }
}

TEST(GaRrt, PlannerDataHoldsBothTrees) {
  const auto scene = testing::load_test_scene("env4");
  PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<DensityGoalRegion>(ctx, testing::handle_density()));
  GaRrt planner(si, {}, 3);
  planner.setProblemDefinition(pdef);
  planner.setup();
  planner.solve(ob::timedPlannerTerminationCondition(30.0));
  ob::PlannerData data(si);
  planner.getPlannerData(data);
  EXPECT_EQ(data.numVertices(), planner.start_tree_size() + planner.goal_tree_size());
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.numGoalVertices(), planner.goal_roots());
  EXPECT_EQ(data.numEdges(), data.numVertices() - 1 - planner.goal_roots());
}

TEST(GaRrt, RejectsBadOptions) {
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  GaRrtOptions o;
  o.p_sample = 1.5;
  EXPECT_THROW(GaRrt(ctx.space_information(), o), InvalidArgument);
  o.p_sample = 0.1;
  o.max_iterations = 0;
  EXPECT_THROW(GaRrt(ctx.space_information(), o), InvalidArgument);
}

}  // namespace
}  // namespace garrt::planning
