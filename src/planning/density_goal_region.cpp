#include "garrt/planning/density_goal_region.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"

namespace garrt::planning {

DensityGoalRegion::PoseTest density_pose_test(const density::Mixture& mixture, double sigma, double orientation_mass) {
  const double scale = geometry::metres_per_unit(mixture.units());
  auto model = std::make_shared<const TruncatedDensity>(mixture, sigma, orientation_mass);
  return [model, scale](const Eigen::Isometry3d& object_T_tcp, double* distance) {
    const geometry::Pose poses[2] = {from_metres(object_T_tcp, scale), from_metres(rolled_180(object_T_tcp), scale)};
    double best = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (std::size_t j = 0; j < model->mixture.size() && !inside; ++j) {
      const auto& c = model->mixture.component(j);
      for (const auto& p : poses) {
        if (model->sampler.accepts(j, p)) {
          inside = true;
          break;
        }
        const geometry::Pose mean{c.position().mean(), c.orientation().mean()};
        best = std::min(best, geometry::se3_distance(p, mean, 1.0 / scale) * scale);
      }
    }
    if (distance) *distance = inside ? 0.0 : best;
    return inside;
  };
}

DensityGoalRegion::DensityGoalRegion(PlanningContext& context, const density::Mixture& mixture,
                                     const GoalSamplerOptions& options, std::uint64_t seed, double sigma,
                                     double orientation_mass)
    : DensityGoalRegion(context, density_pose_source(mixture, sigma, orientation_mass),
                        density_pose_test(mixture, sigma, orientation_mass), options, seed) {}

DensityGoalRegion::DensityGoalRegion(PlanningContext& context, PoseSource source, PoseTest test,
                                     const GoalSamplerOptions& options, std::uint64_t seed)
    : ompl::base::GoalSampleableRegion(context.space_information()),
      context_(&context),
      sampler_(std::make_unique<GoalSampler>(context, std::move(source), options)),
      test_(std::move(test)),
      engine_(stats::make_engine(seed, 0)) {
  check_arg(static_cast<bool>(test_), "garrt::planning::DensityGoalRegion", "the membership test is empty");
  setThreshold(0.0);
}

void DensityGoalRegion::set_seed(std::uint64_t seed) {
  engine_ = stats::make_engine(seed, 0);
  pending_.clear();
  next_ = 0;
}

void DensityGoalRegion::sampleGoal(ompl::base::State* state) const {
  for (std::size_t d = 0; next_ >= pending_.size() && d < max_draws_; ++d) {
    pending_.clear();
    next_ = 0;
    sampler_->draw(engine_, pending_);
  }
  if (next_ < pending_.size()) {
    PlanningContext::to_state(pending_[next_++], state);
    return;
  }
  // Nothing valid: a state outside the bounds, which OMPL's PlannerInputStates rejects.
  PlanningContext::to_state(context_->upper().array() + 1.0, state);
}

unsigned int DensityGoalRegion::maxSampleCount() const { return std::numeric_limits<unsigned int>::max(); }

bool DensityGoalRegion::contains(const Eigen::Isometry3d& object_T_tcp, double* distance) const {
  return test_(object_T_tcp, distance);
}

bool DensityGoalRegion::isSatisfied(const ompl::base::State* state, double* distance) const {
  return contains(context_->object_T_tcp(PlanningContext::from_state(state)), distance);
}

bool DensityGoalRegion::isSatisfied(const ompl::base::State* state) const { return isSatisfied(state, nullptr); }

double DensityGoalRegion::distanceGoal(const ompl::base::State* state) const {
  double d = 0.0;
  isSatisfied(state, &d);
  return d;
}

}  // namespace garrt::planning
