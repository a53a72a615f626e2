#pragma once
// Building blocks shared by the planner files: the density goal region (ga-rrt,
// rrtconnect-density, bitrrt-density), a run of GaRrt, and a run of any OMPL geometric planner
// under the experiment's rules (seeded sampler, iteration cap, status).

#include <cstdint>
#include <functional>
#include <memory>
#include <ompl/base/Planner.h>
#include <vector>

#include "garrt/planning/density_goal_region.hpp"
#include "planner.hpp"

namespace garrt::planning::planners {

/// A 32-bit seed for OMPL's RNG::setLocalSeed from a 64-bit one (never 0).
std::uint_fast32_t seed32(std::uint64_t seed);

/// The goal of the density planners: truncated draws from models.mixture (options.truncation_sigma,
/// orientation_mass), screened by options.goal_min_map_grade (with models.lookup) and
/// goal_min_measure_grade (with models.quality) when those are > 0; membership = the density's
/// truncation region (density_pose_test()). Requires models.mixture.
std::shared_ptr<DensityGoalRegion> make_density_goal(PlanningContext& context, const SharedModels& models,
                                                     const ExperimentOptions& options);

/// One run of GaRrt (options.p_sample, max_iterations, range, time_limit_s) to `region`, seeded
/// with run.planner_seed (the region with run.goal_seed, unused by GaRrt's own draws).
PlanOutcome plan_with_ga_rrt(PlanningContext& context, const RunRequest& run,
                             const std::shared_ptr<DensityGoalRegion>& region);

/// Makes an OMPL planner for one run: its RNG (if it has one) seeded from `seed`, its range set
/// from the options (if > 0).
using OmplPlannerFactory =
    std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr& si, std::uint64_t seed)>;

/// OMPL's RRTConnect, its RNG seeded from `seed`, its range `range` if > 0 (else OMPL's default).
ompl::base::PlannerPtr make_rrtconnect(const ompl::base::SpaceInformationPtr& si, std::uint64_t seed, double range);

/// One run of an OMPL planner to the density goal `region` (seeded with run.goal_seed; its draws
/// are the run's goal draws). Iterations = uniform joint-space samples (a sampler seeded with
/// run.planner_seed counts them); the run stops at options.max_iterations samples or region
/// draws, or at the time limit. Status: exact_solution, no_goal (no valid goal drawn),
/// iteration_limit (max_iterations samples) or timeout — also when the cap on the region's draws
/// stopped it (as before the registry; kept so that the results stay the same).
PlanOutcome plan_with_ompl(PlanningContext& context, const RunRequest& run, const OmplPlannerFactory& make,
                           const std::shared_ptr<DensityGoalRegion>& region);
/// The same to fixed goal states (ompl::base::GoalStates); `counts` are the run's goal draws. No
/// goal state: no_goal without planning.
PlanOutcome plan_with_ompl(PlanningContext& context, const RunRequest& run, const OmplPlannerFactory& make,
                           const std::vector<robot::Joints6>& goal_states, const GoalDrawCounts& counts);

/// A Prepared whose instances are made by a function (for planners without a shared goal model
/// beyond SharedModels).
class PreparedBy : public Prepared {
 public:
  using Make = std::function<std::unique_ptr<Instance>(PlanningContext&)>;
  explicit PreparedBy(Make make, nlohmann::json goal_model = nullptr)
      : make_(std::move(make)), goal_model_(std::move(goal_model)) {}
  nlohmann::json goal_model() const override { return goal_model_; }
  std::unique_ptr<Instance> instance(PlanningContext& context) const override { return make_(context); }

 private:
  Make make_;
  nlohmann::json goal_model_;
};

/// An Instance planning to a DensityGoalRegion made per thread, with a plan function.
class RegionInstance : public Instance {
 public:
  using Plan = std::function<PlanOutcome(PlanningContext&, const RunRequest&, const std::shared_ptr<DensityGoalRegion>&)>;
  RegionInstance(PlanningContext& context, std::shared_ptr<DensityGoalRegion> region, Plan plan)
      : context_(&context), region_(std::move(region)), plan_(std::move(plan)) {}
  PlanOutcome plan(const RunRequest& run) override { return plan_(*context_, run, region_); }
  bool is_goal(const robot::Joints6& q) const override;

 private:
  PlanningContext* context_;
  std::shared_ptr<DensityGoalRegion> region_;
  Plan plan_;
};

}  // namespace garrt::planning::planners
