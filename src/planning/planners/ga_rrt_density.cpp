// "ga-rrt": the thesis's planner — GaRrt with the grasp density's goal region (DensityGoalRegion),
// goal configurations added with probability p_sample per iteration.

#include "common.hpp"

namespace garrt::planning::planners {

Definition ga_rrt_density() {
  Definition d;
  d.info = {"ga-rrt", "geometric_GA-RRT", "GA-RRT to the grasp density's goal region (the thesis's planner)", true,
            false};
  d.prepare = [](const PrepareInputs& in) -> std::shared_ptr<const Prepared> {
    const SharedModels* models = &in.models;
    const ExperimentOptions options = in.options;
    return std::make_shared<PreparedBy>([models, options](PlanningContext& context) {
      return std::make_unique<RegionInstance>(context, make_density_goal(context, *models, options), plan_with_ga_rrt);
    });
  };
  return d;
}

}  // namespace garrt::planning::planners
