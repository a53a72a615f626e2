// "rrtconnect-density": OMPL's RRTConnect with the grasp density's goal region (DensityGoalRegion),
// which RRTConnect samples while its goal tree is small.

#include "common.hpp"

namespace garrt::planning::planners {

Definition rrtconnect_density() {
  Definition d;
  d.info = {"rrtconnect-density", "geometric_RRTConnect-density",
            "OMPL's RRTConnect to the grasp density's goal region", true, false};
  d.prepare = [](const PrepareInputs& in) -> std::shared_ptr<const Prepared> {
    const SharedModels* models = &in.models;
    const ExperimentOptions options = in.options;
    return std::make_shared<PreparedBy>([models, options](PlanningContext& context) {
      const double range = options.range;
      return std::make_unique<RegionInstance>(
          context, make_density_goal(context, *models, options),
          [range](PlanningContext& c, const RunRequest& run, const std::shared_ptr<DensityGoalRegion>& region) {
            return plan_with_ompl(
                c, run, [range](const auto& si, std::uint64_t seed) { return make_rrtconnect(si, seed, range); }, region);
          });
    });
  };
  return d;
}

}  // namespace garrt::planning::planners
