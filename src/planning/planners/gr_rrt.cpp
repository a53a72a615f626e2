// "gr-rrt": GaRrt with GR-RRT-style goals (Reshef et al. 2014) — a 6-D Gaussian mixture over
// position + Z-Y'-X'' Euler angles of the map's successful grasps (grade ≥ success_grade), fitted
// by EM with BIC, sampled with 3σ rejection: the same planner as ga-rrt, another goal model.

#include <limits>

#include "common.hpp"
#include "garrt/error.hpp"
#include "garrt/planning/gr_rrt_goals.hpp"

namespace garrt::planning::planners {

namespace {

/// The map must hold two grasps at the success grade for GR-RRT's mixture: bad input, naming the map
/// file (the message came from inside the fit, with the grade in 17 digits).
void require_successful_rows(const io::PoseTable& map, double grade, const std::string& source) {
  if (!map.has_quality()) return;  // fit_gr_rrt_goals says so
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.size(); ++i) n += map.quality[i] >= grade;
  if (n >= 2) return;
  throw ParseError(detail::concat(source, ": gr-rrt fits its goals to the map's grasps of quality >= ", grade,
                                  ": it needs at least 2, the map has ", n));
}

}  // namespace

Definition gr_rrt() {
  Definition d;
  d.info = {"gr-rrt", "geometric_GR-RRT",
            "GA-RRT to GR-RRT goals: a Gaussian mixture fitted to the map's successful grasps", false, true};
  d.prepare = [](const PrepareInputs& in) -> std::shared_ptr<const Prepared> {
    const ExperimentOptions& o = in.options;
    require_successful_rows(*in.inputs.map, o.success_grade, in.inputs.map_source);
    auto gr = std::make_shared<const GrRrtGoals>(fit_gr_rrt_goals(
        *in.inputs.map, o.success_grade, in.models.map_scale, o.gr_rrt_max_components, stream_seed(o.seed, 0x6772ULL)));
    const GoalSamplerOptions sampler_options = in.models.sampler_options;
    return std::make_shared<PreparedBy>(
        [gr, sampler_options](PlanningContext& context) {
          const auto test = [gr](const Eigen::Isometry3d& pose, double* distance) {
            const bool inside = gr->contains(pose) || gr->contains(rolled_180(pose));
            if (distance) *distance = inside ? 0.0 : std::numeric_limits<double>::infinity();
            return inside;
          };
          return std::make_unique<RegionInstance>(
              context, std::make_shared<DensityGoalRegion>(context, gr->source, test, sampler_options),
              plan_with_ga_rrt);
        },
        nlohmann::json{{"fitted_rows", gr->fitted}, {"gmm", gr->model}});
  };
  return d;
}

}  // namespace garrt::planning::planners
