#pragma once
/// @file
/// A grasp density offered to any OMPL planner as an ompl::base::GoalSampleableRegion.
///
/// sampleGoal() returns collision-free goal configurations made by a GoalSampler (density draw →
/// object pose → all IK solutions, both jaw orders): the configurations of one draw are handed out
/// one by one before the next pose is drawn. isSatisfied(q) holds when the TCP pose at q, in the
/// object frame, lies in the truncation region of some density component (either jaw order);
/// distanceGoal(q) is 0 there and otherwise the smallest |Δp| (m) + angle (rad) to a component mean.
///
/// Randomness: the region has its own stats::Engine (set_seed()), so a run does not depend on how
/// many OMPL RNGs exist in the process. Not thread-safe (neither is the context it samples in).

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "garrt/density/mixture.hpp"
#include "garrt/planning/goal_sampler.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::planning {

/// A goal region drawn from a pose model (a grasp density by default).
class DensityGoalRegion : public ompl::base::GoalSampleableRegion {
 public:
  /// Membership test of a TCP pose (object frame, metres): true when it is a goal pose; `distance`
  /// receives a distance to the region (0 inside).
  using PoseTest = std::function<bool(const Eigen::Isometry3d& object_T_tcp, double* distance)>;

  /// The goal of a grasp density (truncated draws; membership = inside a component's truncation region).
  /// @throws InvalidArgument as density_pose_source().
  /// sigma and orientation_mass: the truncation (density::TruncatedSampler).
  DensityGoalRegion(PlanningContext& context, const density::Mixture& mixture, const GoalSamplerOptions& options = {},
                    std::uint64_t seed = 1, double sigma = 3.0, double orientation_mass = 0.997);
  /// A goal of any pose model with its membership test.
  DensityGoalRegion(PlanningContext& context, PoseSource source, PoseTest test, const GoalSamplerOptions& options = {},
                    std::uint64_t seed = 1);

  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override;
  bool couldSample() const override { return true; }
  double distanceGoal(const ompl::base::State* state) const override;
  bool isSatisfied(const ompl::base::State* state) const override;
  bool isSatisfied(const ompl::base::State* state, double* distance) const override;

  /// Reseeds the region's engine and forgets pending configurations.
  void set_seed(std::uint64_t seed);
  /// Draws tried per sampleGoal() call before giving up (the state is then left outside the bounds,
  /// so OMPL rejects it as invalid). Default 100.
  void set_max_draws_per_sample(std::size_t n) { max_draws_ = n; }
  /// The goal sampler (its counts: draws, IK, valid).
  GoalSampler& sampler() const { return *sampler_; }
  stats::Engine& engine() const { return engine_; }
  /// Membership of a TCP pose in the object frame (metres).
  bool contains(const Eigen::Isometry3d& object_T_tcp, double* distance = nullptr) const;

 private:
  PlanningContext* context_;
  std::unique_ptr<GoalSampler> sampler_;
  PoseTest test_;
  mutable stats::Engine engine_;
  mutable std::vector<robot::Joints6> pending_;
  mutable std::size_t next_ = 0;
  std::size_t max_draws_ = 100;
};

/// The membership test of a density: the pose (or its 180° roll) lies in some component's
/// truncation region; distance = min over components of |Δp| (m) + rotation angle (rad) to the mean.
DensityGoalRegion::PoseTest density_pose_test(const density::Mixture& mixture, double sigma = 3.0,
                                              double orientation_mass = 0.997);

}  // namespace garrt::planning
