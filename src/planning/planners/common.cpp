#include "common.hpp"

#include <atomic>
#include <chrono>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "garrt/planning/ga_rrt.hpp"

namespace garrt::planning::planners {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A uniform joint-space sampler seeded by the run, counting its draws (= the OMPL planners' iterations).
class CountingSampler : public ob::RealVectorStateSampler {
 public:
  CountingSampler(const ob::StateSpace* space, std::uint64_t seed, std::size_t* count)
      : ob::RealVectorStateSampler(space), count_(count) {
    rng_.setLocalSeed(seed32(seed));
  }
  void sampleUniform(ob::State* state) override {
    ++*count_;
    ob::RealVectorStateSampler::sampleUniform(state);
  }

 private:
  std::size_t* count_;
};

// OMPL's RRTConnect with its RNG seeded by the run.
class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed32(seed));
  }
};

// Goal screening: a draw that `grade` scores below min_grade for both jaw orders is drawn again, at
// most 1000 times (then the last draw is kept).
PoseSource screened(PoseSource source, double min_grade, std::function<double(const Eigen::Isometry3d&)> grade) {
  return [source = std::move(source), min_grade, grade = std::move(grade)](stats::Engine& g) {
    Eigen::Isometry3d pose = source(g);
    for (int k = 0; k < 1000; ++k) {
      if (grade(pose) >= min_grade || grade(rolled_180(pose)) >= min_grade) break;
      pose = source(g);
    }
    return pose;
  };
}

std::shared_ptr<ob::ProblemDefinition> problem(PlanningContext& context, const scene::Scene& scene) {
  const ob::SpaceInformationPtr& si = context.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  PlanningContext::to_state(scene.start, start.get());
  pdef->addStartState(start);
  return pdef;
}

// The time limit as a clock duration (saturated: a limit of 1e300 s is "no limit" in practice).
std::chrono::steady_clock::duration limit_duration(double seconds) {
  const double cap = 1e9;  // ~30 years
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(std::min(seconds, cap)));
}

// Sets the context's deadline t0 + seconds and returns a termination condition of that same
// deadline: state checks past it answer "invalid", so a condition counted from a later start
// (OMPL's timed condition starts when solve() does, after setup) let a short limit's end pass
// for an invalid start or for no goal. The context's cancel flag ends both at once.
ob::PlannerTerminationCondition until_deadline(PlanningContext& context, std::chrono::steady_clock::time_point t0,
                                               double seconds) {
  const auto deadline = t0 + limit_duration(seconds);
  context.set_deadline(deadline);
  const std::atomic<bool>* cancel = context.cancel_flag();
  return ob::PlannerTerminationCondition([deadline, cancel] {
    return std::chrono::steady_clock::now() >= deadline || (cancel != nullptr && cancel->load(std::memory_order_relaxed));
  });
}

// The common part of plan_with_ompl(): `goal` set on the problem, `region` (or null) counted.
PlanOutcome plan_ompl(PlanningContext& context, const RunRequest& run, const OmplPlannerFactory& make,
                      const std::shared_ptr<ob::ProblemDefinition>& pdef, DensityGoalRegion* region, bool any_goal,
                      const GoalDrawCounts& fixed_counts, std::size_t& samples,
                      std::chrono::steady_clock::time_point t0) {
  const ExperimentOptions& o = run.options;
  const ob::SpaceInformationPtr& si = context.space_information();
  bool solved = false, timed_out = false;
  if (any_goal) {
    const ob::PlannerPtr planner = make(si, run.planner_seed);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const std::size_t cap = o.max_iterations;
    const ob::PlannerTerminationCondition limit([&samples, region, cap] {
      return samples >= cap || (region != nullptr && region->sampler().counts().drawn >= cap);
    });
    const ob::PlannerTerminationCondition timed = until_deadline(context, t0, o.time_limit_s);
    const ob::PlannerStatus st = planner->solve(ob::plannerOrTerminationCondition(timed, limit));
    context.clear_deadline();
    solved = st == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
    timed_out = !solved && timed();
  }
  PlanOutcome out;
  out.time_s = seconds_since(t0);
  si->getStateSpace()->clearStateSamplerAllocator();
  out.iterations = samples;
  out.goal_draws = region ? region->sampler().counts() : fixed_counts;
  if (solved) {
    out.status = PlanStatus::kExactSolution;
    const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) out.path.push_back(PlanningContext::from_state(path->getState(i)));
  } else if (!any_goal || (out.goal_draws.valid == 0 && !timed_out)) {
    out.status = PlanStatus::kNoGoal;
  } else if (samples >= o.max_iterations) {
    out.status = PlanStatus::kIterationLimit;
  } else {
    out.status = PlanStatus::kTimeout;
  }
  return out;
}

void count_samples(PlanningContext& context, std::uint64_t seed, std::size_t& samples) {
  context.space_information()->getStateSpace()->setStateSamplerAllocator(
      [&samples, seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
        return std::make_shared<CountingSampler>(s, seed, &samples);
      });
}

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  auto e = stats::make_engine(seed, stream);
  return e();
}

std::uint_fast32_t seed32(std::uint64_t s) {
  const auto v = static_cast<std::uint_fast32_t>((s ^ (s >> 32)) & 0xffffffffULL);
  return v == 0 ? 1 : v;
}

ob::PlannerPtr make_rrtconnect(const ob::SpaceInformationPtr& si, std::uint64_t seed, double range) {
  auto planner = std::make_shared<SeededRrtConnect>(si, seed);
  if (range > 0.0) planner->setRange(range);
  return planner;
}

std::shared_ptr<DensityGoalRegion> make_density_goal(PlanningContext& context, const SharedModels& models,
                                                     const ExperimentOptions& o) {
  const double sigma = o.truncation_sigma, mass = o.orientation_mass;
  PoseSource source = density_pose_source(*models.mixture, sigma, mass);
  if (o.goal_min_map_grade > 0.0 && models.lookup) {
    const grasp::GradeLookup* lookup = &*models.lookup;
    const double scale = models.map_scale, max_distance = o.goal_max_map_distance;
    // A draw farther than max_distance from its nearest entry has no grade the map vouches for.
    source = screened(std::move(source), o.goal_min_map_grade, [lookup, scale, max_distance](const Eigen::Isometry3d& pose) {
      const auto m = lookup->nearest_within(from_metres(pose, scale), max_distance);
      return m ? m->quality : 0.0;
    });
  }
  if (o.goal_min_measure_grade > 0.0 && models.quality) {
    const grasp::GraspQuality* quality = &*models.quality;
    source = screened(std::move(source), o.goal_min_measure_grade,
                      [quality](const Eigen::Isometry3d& pose) { return quality->quality(pose); });
  }
  return std::make_shared<DensityGoalRegion>(context, source, density_pose_test(*models.mixture, sigma, mass),
                                             models.sampler_options);
}

PlanOutcome plan_with_ga_rrt(PlanningContext& context, const RunRequest& run,
                             const std::shared_ptr<DensityGoalRegion>& region) {
  const ExperimentOptions& o = run.options;
  const auto pdef = problem(context, run.scene);
  const auto t0 = std::chrono::steady_clock::now();
  region->set_seed(run.goal_seed);
  region->sampler().reset_counts();
  pdef->setGoal(region);
  GaRrtOptions go;
  go.p_sample = o.p_sample;
  go.max_iterations = o.max_iterations;
  go.range = o.range;
  GaRrt planner(context.space_information(), go, run.planner_seed);
  planner.setProblemDefinition(pdef);
  planner.setup();
  planner.solve(until_deadline(context, t0, o.time_limit_s));
  context.clear_deadline();
  PlanOutcome out;
  out.time_s = seconds_since(t0);
  out.status = planner.status();
  out.iterations = planner.iterations();
  out.goal_draws = planner.goal_draws();
  out.path = planner.solution();
  return out;
}

PlanOutcome plan_with_ompl(PlanningContext& context, const RunRequest& run, const OmplPlannerFactory& make,
                           const std::shared_ptr<DensityGoalRegion>& region) {
  const auto pdef = problem(context, run.scene);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t samples = 0;
  count_samples(context, run.planner_seed, samples);
  region->set_seed(run.goal_seed);
  region->sampler().reset_counts();
  pdef->setGoal(region);
  return plan_ompl(context, run, make, pdef, region.get(), true, {}, samples, t0);
}

PlanOutcome plan_with_ompl(PlanningContext& context, const RunRequest& run, const OmplPlannerFactory& make,
                           const std::vector<robot::Joints6>& goal_states, const GoalDrawCounts& counts) {
  const auto pdef = problem(context, run.scene);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t samples = 0;
  count_samples(context, run.planner_seed, samples);
  const ob::SpaceInformationPtr& si = context.space_information();
  auto goal = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> g(si->getStateSpace());
  for (const auto& q : goal_states) {
    PlanningContext::to_state(q, g.get());
    goal->addState(g);
  }
  pdef->setGoal(goal);
  return plan_ompl(context, run, make, pdef, nullptr, !goal_states.empty(), counts, samples, t0);
}

bool RegionInstance::is_goal(const robot::Joints6& q) const {
  ob::ScopedState<> s(context_->space_information()->getStateSpace());
  PlanningContext::to_state(q, s.get());
  return region_->isSatisfied(s.get());
}

}  // namespace garrt::planning::planners
