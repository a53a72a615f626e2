#pragma once
// The interface of the experiment's planners (private to garrt::planning; the public side is
// garrt/planning/planner_registry.hpp). One planner = one file in this folder defining
// `Definition <name>()`, listed once in registry.cpp.
//
// Life cycle in run_experiment():
// 1. prepare(): once per experiment, on the calling thread, in the order of
//    ExperimentOptions::planners — the shared, read-only goal model (e.g. the best grasp of the
//    map, the fitted GR-RRT mixture). May throw (InvalidArgument "…: object unreachable: …").
// 2. Prepared::instance(): once per worker thread, bound to the thread's PlanningContext — the
//    mutable goal state (e.g. a DensityGoalRegion sampling in that context).
// 3. Instance::plan(): one run from scene.start with the run's seeds; the experiment then counts
//    the collision checks, smooths, re-checks and grades the path.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/grasp/grade_lookup.hpp"
#include "garrt/grasp/grasp_quality.hpp"
#include "garrt/planning/experiment.hpp"
#include "garrt/planning/planner_registry.hpp"
#include "garrt/planning/planning_context.hpp"

namespace garrt::planning::planners {

/// The models every planner may use, built once by run_experiment() (which outlives every
/// Prepared and Instance made from them).
struct SharedModels {
  std::optional<density::Mixture> mixture;     ///< the grasp density (if given)
  std::optional<grasp::GradeLookup> lookup;    ///< grades by map projection (if a map is given)
  std::optional<grasp::GraspQuality> quality;  ///< the grasp-quality measure (if on)
  GoalSamplerOptions sampler_options;
  double map_scale = 0.01;  ///< metres per map unit
};

/// What prepare() sees.
struct PrepareInputs {
  const scene::Scene& scene;
  const ExperimentInputs& inputs;
  const ExperimentOptions& options;
  const SharedModels& models;
  PlanningContext& context;  ///< the calling thread's context, for IK and collision checks
};

/// One run: the options and the seeds the experiment derived for it (common random numbers).
struct RunRequest {
  const scene::Scene& scene;
  const ExperimentOptions& options;
  std::uint64_t planner_seed = 0;  ///< seeds the planner (GA-RRT: also its goal draws)
  std::uint64_t goal_seed = 0;     ///< seeds a goal region sampled by OMPL's planners
};

/// What planning produced, before smoothing.
struct PlanOutcome {
  PlanStatus status = PlanStatus::kNoGoal;
  double time_s = 0.0;  ///< wall time of the planner's construction, setup and solve()
  std::size_t iterations = 0;
  GoalDrawCounts goal_draws;
  std::vector<robot::Joints6> path;  ///< the planner's path (radians), empty unless solved
};

/// A planner's per-thread state. Not thread-safe.
class Instance {
 public:
  virtual ~Instance() = default;
  /// Plans one run.
  virtual PlanOutcome plan(const RunRequest& run) = 0;
  /// Whether q satisfies this planner's goal (its goal region's test, or one of its goal states).
  virtual bool is_goal(const robot::Joints6& q) const = 0;
};

/// A planner prepared for one experiment: read-only, shared by the threads.
class Prepared {
 public:
  virtual ~Prepared() = default;
  /// The goal model for the results ("goal_model"); null for none.
  virtual nlohmann::json goal_model() const { return nullptr; }
  /// A new per-thread instance planning in `context` (which outlives it).
  virtual std::unique_ptr<Instance> instance(PlanningContext& context) const = 0;
};

/// A registered planner.
struct Definition {
  PlannerInfo info;
  std::function<std::shared_ptr<const Prepared>(const PrepareInputs&)> prepare;
};

/// The first output of stats::make_engine(seed, stream): the seed of one random stream (run r's
/// planner, goal and smoothing seeds are streams 1, 2, 3 of its seed).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

/// The registry (registry.cpp), in registry order.
const std::vector<Definition>& definitions();
/// @throws InvalidArgument as planner_info().
const Definition& definition(std::string_view name);

}  // namespace garrt::planning::planners
