#pragma once
/// @file
/// Goal configurations from grasp poses: draw a TCP pose in the object frame (from a density, a
/// fixed grasp or any other pose model), move it by the object's pose, solve the inverse kinematics
/// (every analytic solution), and keep the collision-free configurations (thesis §4.2, Fig. 4.1).
///
/// The jaws of the two-jaw gripper are identical, so a TCP pose and the same pose rolled 180° about
/// the approach axis (TCP z) are the same grasp; with GoalSamplerOptions::try_roll_180 (default on)
/// both are solved, and their IK solutions are different configurations.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/geometry/units.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/robot/ik_solutions.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::planning {

/// A pose model: draws one TCP pose in the object frame, in metres. Called from one thread at a time.
using PoseSource = std::function<Eigen::Isometry3d(stats::Engine&)>;

/// Pose (in `unit`) → isometry in metres, and back.
Eigen::Isometry3d to_metres(const geometry::Pose& pose, double metres_per_unit);
geometry::Pose from_metres(const Eigen::Isometry3d& pose, double metres_per_unit);

/// The pose rotated 180° about its own z axis (the approach axis of the TCP): the same grasp with
/// the jaws swapped.
Eigen::Isometry3d rolled_180(const Eigen::Isometry3d& object_T_tcp);

/// A density's mixture with its truncated sampler (which refers to that mixture), shared read-only by
/// the goal sources and tests made from it.
struct TruncatedDensity {
  TruncatedDensity(const density::Mixture& m, double sigma, double orientation_mass)
      : mixture(m), sampler(mixture, sigma, orientation_mass) {}
  density::Mixture mixture;
  density::TruncatedSampler sampler;
};

/// Truncated draws from a grasp density (density::TruncatedSampler: 3σ position region, 99.7 %
/// orientation mass), converted from the density's units to metres.
/// @throws InvalidArgument if the density's frame is not "object" or its unit is unknown.
PoseSource density_pose_source(const density::Mixture& mixture, double sigma = 3.0, double orientation_mass = 0.997);

/// Always the same pose.
PoseSource fixed_pose_source(const Eigen::Isometry3d& object_T_tcp);

/// Settings of a GoalSampler.
struct GoalSamplerOptions {
  /// Also solve each pose rolled 180° about the approach axis (the jaws are interchangeable).
  bool try_roll_180 = true;
};

/// How the goal draws went: poses drawn, poses with at least one IK solution, poses with at least
/// one collision-free solution; and the collision-free configurations produced.
struct GoalDrawCounts {
  std::size_t drawn = 0;
  std::size_t ik_solved = 0;
  std::size_t valid = 0;
  std::size_t configurations = 0;
};

/// Turns drawn poses into collision-free goal configurations of one PlanningContext.
class GoalSampler {
 public:
  /// @throws InvalidArgument for an empty source.
  GoalSampler(PlanningContext& context, PoseSource source, const GoalSamplerOptions& options = {});

  /// One draw: a pose from the source, its IK solutions (and those of its 180° roll), each checked
  /// for collision — first the tool once per pose (PlanningContext::tool_in_collision() on the
  /// first solution: when it touches the environment, no solution of that pose is kept), then
  /// every solution; the valid ones are appended to `out`. @returns how many were appended.
  /// `object_T_tcp`, if given, receives the pose drawn.
  std::size_t draw(stats::Engine& g, std::vector<robot::Joints6>& out, Eigen::Isometry3d* object_T_tcp = nullptr);

  /// The collision-free configurations of one given pose (and its roll), not counted as a draw.
  std::size_t configurations_of(const Eigen::Isometry3d& object_T_tcp, std::vector<robot::Joints6>& out,
                                bool* had_ik = nullptr);

  const GoalDrawCounts& counts() const { return counts_; }
  void reset_counts() { counts_ = {}; }
  PlanningContext& context() { return *context_; }
  const GoalSamplerOptions& options() const { return options_; }

 private:
  PlanningContext* context_;
  PoseSource source_;
  GoalSamplerOptions options_;
  GoalDrawCounts counts_;
  robot::IkSolutions ik_;
  std::vector<robot::Joints6> candidates_;  // scratch of configurations_of()
  std::array<bool, 2 * robot::IkSolutions::kCapacity> valid_{};
};

}  // namespace garrt::planning
