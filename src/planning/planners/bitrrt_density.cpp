// "bitrrt-density": OMPL's BiTRRT (Devaurs, Siméon, Cortés, "Enhancing the transition-based RRT to
// deal with complex cost spaces", ICRA 2013) with the grasp density's goal region, which BiTRRT
// samples while its goal tree is small (as RRTConnect does).
//
// No optimization objective is set, so BiTRRT takes OMPL's default, MechanicalWorkOptimizationObjective
// with the default (constant) state cost: a motion costs 1e-5 × its length, below BiTRRT's 1e-4
// "always accept", so the transition test accepts every motion and BiTRRT is a bidirectional RRT
// with its frontier/refinement expansion control. One setting is not OMPL's: BiTRRT tries to
// connect the trees only within 10 × the longest valid segment, which OMPL's default validity
// resolution (1 % of the space's extent) makes 0.1 × the extent (≈ 1.5 rad for the UP6) but the
// experiment's 1° joint resolution makes 0.17 rad, under one extension step — the trees then
// practically never connect (every env1 run timed out). The range is set back to 0.1 × the
// extent. The others are OMPL's defaults. BiTRRT has no RNG of its own: the run's randomness is
// the seeded sampler's (and the region's).

#include <ompl/geometric/planners/rrt/BiTRRT.h>

#include "common.hpp"

namespace garrt::planning::planners {

namespace {

class BiTrrt : public ompl::geometric::BiTRRT {
 public:
  using ompl::geometric::BiTRRT::BiTRRT;
  void setup() override {
    ompl::geometric::BiTRRT::setup();
    connectionRange_ = 0.1 * si_->getMaximumExtent();
  }
};

}  // namespace

Definition bitrrt_density() {
  Definition d;
  d.info = {"bitrrt-density", "geometric_BiTRRT-density", "OMPL's BiTRRT to the grasp density's goal region", true,
            false};
  d.prepare = [](const PrepareInputs& in) -> std::shared_ptr<const Prepared> {
    const SharedModels* models = &in.models;
    const ExperimentOptions options = in.options;
    return std::make_shared<PreparedBy>([models, options](PlanningContext& context) {
      const double range = options.range;
      const OmplPlannerFactory make = [range](const ompl::base::SpaceInformationPtr& si, std::uint64_t) {
        auto planner = std::make_shared<BiTrrt>(si);
        if (range > 0.0) planner->setRange(range);
        return ompl::base::PlannerPtr(planner);
      };
      return std::make_unique<RegionInstance>(
          context, make_density_goal(context, *models, options),
          [make](PlanningContext& c, const RunRequest& run, const std::shared_ptr<DensityGoalRegion>& region) {
            return plan_with_ompl(c, run, make, region);
          });
    });
  };
  return d;
}

}  // namespace garrt::planning::planners
