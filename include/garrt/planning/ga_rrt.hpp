#pragma once
/// @file
/// GA-RRT: grasp-affordance RRT (thesis ch. 4, Fig. 4.1), an ompl::base::Planner.
///
/// Bidirectional RRT-Connect (Kuffner & LaValle, "RRT-Connect: An efficient approach to
/// single-query path planning", ICRA 2000) whose goal tree is a forest rooted at goal
/// configurations. Each iteration, with probability p_sample (thesis: 0.15), the planner adds goal
/// configurations instead of extending: it draws a pose from the goal model (a truncated draw from
/// the grasp density), moves it by the object's pose, solves the IK (every solution, both jaw
/// orders) and adds the collision-free solutions as new roots of the goal tree; the start tree then
/// tries to CONNECT to each new root in turn, which finds the straight line at once in an open scene.
/// Otherwise it does one RRT-Connect step: a uniform random configuration q, EXTEND(T_a, q), and
/// CONNECT(T_b, q_new), swapping the trees after every step.
///
/// Until the first goal root exists there is nothing to connect to, so goals are drawn every
/// iteration. OMPL's own RRTConnect draws new goals only while its goal tree is small (while it has
/// fewer than twice as many states as goals sampled), which is why this is a planner of its own.
///
/// One iteration = one goal draw or one EXTEND+CONNECT step. Termination: an exact solution, the
/// iteration cap (default 20,000) or the termination condition (time limit), whichever comes first.
/// Random numbers come from the planner's own stats::Engine (set_seed()), never from OMPL's RNG, so
/// a run is repeated bit for bit by its seed.
///
/// Goals: the problem definition's goal must be a DensityGoalRegion (its GoalSampler is used, one
/// draw = all the configurations of a pose) or, more generally, any GoalSampleableRegion (one
/// sampleGoal() = one configuration). The solution path ends at a goal root.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <ompl/base/Planner.h>
#include <string_view>
#include <vector>

#include "garrt/planning/goal_sampler.hpp"
#include "garrt/robot/ik_solutions.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::planning {

/// How a plan ended (an enum class: compare with PlanStatus::kExactSolution for success;
/// to_ompl_status() gives OMPL's status, which converts to bool).
enum class PlanStatus {
  kExactSolution,   ///< a collision-free path from the start to a goal configuration
  kNoGoal,          ///< no collision-free goal configuration was ever found
  kIterationLimit,  ///< the iteration cap was reached with goals but no connection
  kTimeout,         ///< the time limit (termination condition) was reached first
  kInvalidStart,    ///< the start configuration is invalid (in collision, outside the limits)
  kInvalidPath,     ///< a path was found but failed the experiment's fine collision re-check
};

/// "exact_solution", "no_goal", "iteration_limit", "timeout", "invalid_start", "invalid_path".
std::string_view to_string(PlanStatus status);
/// The OMPL status of a PlanStatus (no_goal → INVALID_GOAL, both limits → TIMEOUT).
ompl::base::PlannerStatus to_ompl_status(PlanStatus status);

/// Settings of GaRrt.
struct GaRrtOptions {
  /// Probability of adding goal configurations instead of extending (thesis §4.3.2: 0.15).
  double p_sample = 0.15;
  /// Iteration cap (thesis: 20,000).
  std::size_t max_iterations = 20000;
  /// Largest EXTEND step (radians, Euclidean joint distance); ≤ 0: 0.2 × the space's maximum extent
  /// (OMPL's RRTConnect default, ≈ 3 rad for the UP6 — far too long in clutter: most of its
  /// collision checks then go into extensions that fail).
  double range = 0.3;
  /// CONNECT the start tree to every new goal root.
  bool connect_new_goals = true;
};

/// The GA-RRT planner.
///
/// OMPL parameters (params(), for OMPL's benchmarking tools; the same settings as GaRrtOptions):
/// "range" (double, rad; ≤ 0: 0.2 × the space's maximum extent), "p_sample" (double in [0, 1]),
/// "max_iterations" (decimal digits only, ≥ 1: "-5" is refused), "connect_new_goals" (bool). E.g.
/// `planner.params().setParam("range", "0.5")`. A value out of range is refused (the setters throw
/// InvalidArgument, which OMPL's setParam() turns into a warning and a false return).
class GaRrt : public ompl::base::Planner {
 public:
  /// @throws InvalidArgument for p_sample outside [0, 1] or max_iterations = 0.
  explicit GaRrt(const ompl::base::SpaceInformationPtr& si, const GaRrtOptions& options = {}, std::uint64_t seed = 1);
  ~GaRrt() override;

  /// Plans from every start state of the problem definition; each call starts afresh (new trees,
  /// the engine continuing), so solve() may be called again without clear().
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Reseeds the planner's engine: random states, the p_sample coin, and the goal draws (a
  /// DensityGoalRegion's GoalSampler is driven by this engine, not by the region's own).
  void set_seed(std::uint64_t seed);
  const GaRrtOptions& options() const { return options_; }
  void set_options(const GaRrtOptions& options);

  /// The settings one by one (OMPL's naming, as RRTConnect's setRange()/getRange()); each also is an
  /// OMPL parameter. @throws InvalidArgument as set_options().
  void setRange(double range);
  double getRange() const { return options_.range; }
  void setPSample(double p_sample);
  double getPSample() const { return options_.p_sample; }
  void setMaxIterations(std::size_t max_iterations);
  std::size_t getMaxIterations() const { return options_.max_iterations; }
  void setConnectNewGoals(bool connect);
  bool getConnectNewGoals() const { return options_.connect_new_goals; }
  /// The EXTEND step in use (rad): the range, or its default when the range is ≤ 0; 0 before setup().
  double effective_range() const { return range_; }

  /// Outcome of the last solve().
  PlanStatus status() const { return status_; }
  std::size_t iterations() const { return iterations_; }
  /// Goal draws of the last solve() (for a generic GoalSampleableRegion: drawn = sampleGoal() calls).
  const GoalDrawCounts& goal_draws() const { return draws_; }
  std::size_t goal_roots() const;
  std::size_t start_tree_size() const;
  std::size_t goal_tree_size() const;
  /// The solution's vertices (radians), start first; empty without a solution.
  const std::vector<robot::Joints6>& solution() const { return solution_; }

 private:
  /// set_options() with one field changed (the OMPL parameter setters).
  template <class T>
  void set_option(T GaRrtOptions::*field, T value);
  struct Tree;
  enum class Grow { kTrapped, kAdvanced, kReached };
  Grow extend(Tree& tree, const robot::Joints6& target, std::size_t& added);
  Grow connect(Tree& tree, const robot::Joints6& target, std::size_t& added);
  std::size_t draw_goals(std::vector<robot::Joints6>& out);
  /// Where a solution joins the trees: the start tree's node, and the goal tree's node of the same
  /// configuration (−1 when the start node is itself a copy of a goal root).
  struct Junction {
    std::size_t start_node = 0;
    int goal_node = -1;
  };
  /// One iteration: new goal roots (connected to the start tree if so configured), or an RRT-Connect
  /// step from tree a to tree b. A junction when the trees met.
  std::optional<Junction> goal_step(std::vector<robot::Joints6>& scratch);
  std::optional<Junction> tree_step(bool a_is_start);
  /// solution_ and the OMPL path through the junction.
  void publish_solution(const Junction& j);

  GaRrtOptions options_;
  std::uint64_t seed_;
  stats::Engine engine_;
  std::unique_ptr<Tree> start_, goal_;
  PlanStatus status_ = PlanStatus::kNoGoal;
  std::size_t iterations_ = 0;
  GoalDrawCounts draws_;
  std::vector<robot::Joints6> solution_;
  double range_ = 0.0;
  robot::Joints6 lower_, upper_;
  ompl::base::State* scratch_a_ = nullptr;
  ompl::base::State* scratch_b_ = nullptr;
};

}  // namespace garrt::planning
