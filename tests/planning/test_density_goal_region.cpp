#include "garrt/planning/density_goal_region.hpp"

#include <gtest/gtest.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "garrt/planning/smoothing.hpp"
#include "planning_test_util.hpp"

namespace garrt::planning {
namespace {

namespace ob = ompl::base;

TEST(DensityGoalRegion, SampledGoalsAreValidAndSatisfyTheRegion) {
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  DensityGoalRegion region(ctx, testing::handle_density(), {}, 9);
  const auto& si = ctx.space_information();
  ob::ScopedState<> s(si->getStateSpace());
  for (int i = 0; i < 20; ++i) {
    region.sampleGoal(s.get());
    ASSERT_TRUE(si->satisfiesBounds(s.get()));
    EXPECT_TRUE(si->isValid(s.get()));
    double d = -1.0;
    EXPECT_TRUE(region.isSatisfied(s.get(), &d));
    EXPECT_EQ(d, 0.0);
    EXPECT_EQ(region.distanceGoal(s.get()), 0.0);
  }
  EXPECT_GT(region.sampler().counts().drawn, 0u);
  EXPECT_TRUE(region.couldSample());
  EXPECT_GT(region.maxSampleCount(), 1000000u);
  // The start (tool pointing down, far from the handle) is not a goal; its distance is positive.
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  EXPECT_FALSE(region.isSatisfied(start.get()));
  EXPECT_GT(region.distanceGoal(start.get()), 0.1);
}

TEST(DensityGoalRegion, SameSeedSameGoals) {
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  DensityGoalRegion a(ctx, testing::handle_density(), {}, 4), b(ctx, testing::handle_density(), {}, 4);
  const auto& si = ctx.space_information();
  ob::ScopedState<> sa(si->getStateSpace()), sb(si->getStateSpace());
  for (int i = 0; i < 10; ++i) {
    a.sampleGoal(sa.get());
    b.sampleGoal(sb.get());
    EXPECT_EQ(PlanningContext::from_state(sa.get()), PlanningContext::from_state(sb.get()));
  }
}

TEST(DensityGoalRegion, CagedObjectGivesOnlyInvalidSamples) {
  const auto scene = testing::load_test_scene("env1", testing::kCage);
  PlanningContext ctx(scene);
  DensityGoalRegion region(ctx, testing::handle_density(), {}, 1);
  region.set_max_draws_per_sample(10);
  const auto& si = ctx.space_information();
  ob::ScopedState<> s(si->getStateSpace());
  region.sampleGoal(s.get());
  EXPECT_FALSE(si->satisfiesBounds(s.get()));
  EXPECT_EQ(region.sampler().counts().drawn, 10u);
}

TEST(DensityGoalRegion, OmplRrtConnectSolvesWithIt) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto scene = testing::load_test_scene("env1");
  PlanningContext ctx(scene);
  const auto& si = ctx.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  pdef->addStartState(start);
  auto region = std::make_shared<DensityGoalRegion>(ctx, testing::handle_density(), GoalSamplerOptions{}, 2);
  pdef->setGoal(region);
  ompl::geometric::RRTConnect planner(si);
  planner.setProblemDefinition(pdef);
  planner.setup();
  ASSERT_EQ(planner.solve(ob::timedPlannerTerminationCondition(10.0)), ob::PlannerStatus::EXACT_SOLUTION);
  const auto* path = pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
  const ob::State* last = path->getState(path->getStateCount() - 1);
  EXPECT_TRUE(region->isSatisfied(last));
  std::vector<robot::Joints6> q;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) q.push_back(PlanningContext::from_state(path->getState(i)));
  EXPECT_TRUE(path_valid_at_resolution(ctx, q, 0.1));
}

TEST(DensityPoseTest, AcceptsTheMeanAndItsRollRejectsFarPoses) {
  const auto test = density_pose_test(testing::handle_density());
  double d = -1.0;
  EXPECT_TRUE(test(testing::handle_grasp_m(), &d));
  EXPECT_EQ(d, 0.0);
  EXPECT_TRUE(test(rolled_180(testing::handle_grasp_m()), nullptr));
  Eigen::Isometry3d far = testing::handle_grasp_m();
  far.translation().x() += 0.05;
  EXPECT_FALSE(test(far, &d));
  EXPECT_NEAR(d, 0.05, 1e-9);  // position only: the orientation is the mean's
}

}  // namespace
}  // namespace garrt::planning
