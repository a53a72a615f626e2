#pragma once
/// @file
/// The joint-space planning problem of a scene, set up for OMPL: a RealVectorStateSpace with the
/// robot's joint limits (radians), state validity by the scene's CollisionWorld, motion checking
/// (workspace-bounded, or OMPL's DiscreteMotionValidator), and the inverse kinematics that turns a grasp pose in the object
/// frame into goal configurations: analytic (OPW) when the arm's geometry fits it, multi-start
/// damped least squares otherwise (robot::InverseKinematics decides from the URDF).
///
/// Motion checking (default, ContextOptions::motion_step > 0, 1 cm): a workspace-bounded check,
/// n = ⌈Σ_i r_i |Δq_i| / motion_step⌉ segments, where r_i bounds the distance of any robot collision
/// shape from joint axis i (its lever arm, from the model's geometry over 256 spread configurations,
/// plus 5 %): no robot point moves more than motion_step between two checks.
///
/// Alternative (motion_step ≤ 0): OMPL's DiscreteMotionValidator checks a straight joint-space
/// segment at states no more than ContextOptions::resolution_deg apart (Euclidean joint distance,
/// default 1°; setStateValidityCheckingResolution(resolution / getMaximumExtent())). 1° of shoulder
/// motion moves the arm's far end ~3 cm, so between two checked states a link can graze an
/// obstacle; a planning margin (ContextOptions::padding, default 0: none; e.g. 5 mm) makes such
/// grazes contacts of the grown shapes only: on env4, 60 of 60 paths planned this way with 5 mm
/// passed the unpadded re-check at 0.1° (without the margin, 57 of 60; at 0.5° without it, 59 of 60).
///
/// Broad phase (ContextOptions::broad_phase, default on): the workspace-bounded motion check
/// classifies a motion by a scene::SphereChecker of the planning world (free / in collision /
/// undecided), 8 tests at a time: the end state first, then the other states in spans of 8
/// consecutive states in bisection order, each span by one test of the joint box around its middle
/// state that holds the whole span (every ball grown by how far it can move in the box); only a
/// span whose box is not cleared has its states tested one by one, and only an undecided state
/// goes to FCL — on the shape pairs the broad test could not clear. A cleared box holds only free
/// states, so every answer is that of checking each state with FCL; the check stops at the first
/// collision found. The IK solutions of a goal
/// draw are checked together the same way (valid_states()). Single states (is_valid()) and
/// is_valid_exact() always use FCL on the whole robot.
///
/// A context owns one CollisionWorld, which is not thread-safe: use one context per thread (they are
/// cheap to build from the same Scene; the scene itself is only read).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "garrt/robot/ik_solutions.hpp"
#include "garrt/robot/inverse_kinematics.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::scene {
class SphereChecker;
enum class BroadVerdict : std::uint8_t;
}  // namespace garrt::scene

namespace garrt::planning {

/// Settings of a PlanningContext.
struct ContextOptions {
  /// Largest joint-space step (degrees, Euclidean over the joints) between two states checked
  /// along a motion, when motion_step ≤ 0 (OMPL's DiscreteMotionValidator); also sets OMPL's
  /// state validity checking resolution.
  double resolution_deg = 1.0;
  /// > 0: largest displacement (m) of any robot point between two states checked along a motion
  /// (the workspace-bounded check); ≤ 0: OMPL's DiscreteMotionValidator at resolution_deg.
  double motion_step = 0.01;
  /// Safety margin (m) added to the scene's collision padding while planning: every robot shape is
  /// grown by it (scene::CollisionOptions::padding), so a contact between two checked states of a
  /// motion shallower than the margin is never a real one. is_valid_exact() checks without it.
  double padding = 0.0;
  /// The workspace-bounded motion check (motion_step > 0) classifies a motion's states with the
  /// conservative sphere broad phase (scene::SphereChecker) in batches, the end state first and
  /// the others in spans of 8 cleared by one joint-box test each (file comment), and asks FCL only
  /// for the states it cannot decide (only on the shape pairs it left undecided); the answers are
  /// FCL's (see sphere_checker.hpp); valid_states() likewise. false: FCL for every state, in
  /// order. Single states (is_valid()) and is_valid_exact() are checked by FCL either way.
  bool broad_phase = true;
};

/// One scene's planning problem for one thread.
class PlanningContext {
 public:
  /// The context keeps a reference to `scene` (scene()): the scene must outlive the context, so a
  /// temporary is refused at compile time.
  /// @throws InvalidArgument if the scene has no object, the robot's chain is not 6 revolute joints
  ///         (robot::why_not_six_revolute(); the message names the URDF), or resolution_deg is not > 0.
  explicit PlanningContext(const scene::Scene& scene, const ContextOptions& options = {});
  explicit PlanningContext(const scene::Scene&& scene, const ContextOptions& options = {}) = delete;
  ~PlanningContext();
  PlanningContext(const PlanningContext&) = delete;
  PlanningContext& operator=(const PlanningContext&) = delete;

  const scene::Scene& scene() const { return *scene_; }
  const ContextOptions& options() const { return options_; }
  /// The OMPL space information (set up), state validity = !world().in_collision(q).
  const ompl::base::SpaceInformationPtr& space_information() const { return si_; }
  scene::CollisionWorld& world() { return *world_; }
  /// The inverse kinematics in use (analytic or numerical: kinematics().analytic()).
  const robot::InverseKinematics& kinematics() const { return kinematics_; }
  /// base_T_object = world_T_base⁻¹ · world_T_object.
  const Eigen::Isometry3d& base_T_object() const { return base_T_object_; }
  /// Joint limits (radians).
  const robot::Joints6& lower() const { return lower_; }
  const robot::Joints6& upper() const { return upper_; }

  /// Validity of q: within the limits and free of collision (counts as one collision check).
  bool is_valid(const robot::Joints6& q);
  /// Validity of n states (is_valid() of each, into ok[0..n)), several at once: with the broad
  /// phase, batches of up to SphereChecker::kBatch states, FCL only on the pairs it leaves
  /// undecided; a single state, or without the broad phase, by is_valid(). Returns the number valid.
  std::size_t valid_states(const robot::Joints6* qs, std::size_t n, bool* ok);
  /// Whether the shapes that ride rigidly with the tip link (the last link, the gripper and its
  /// jaws) touch the environment at q: the broad phase on those shapes only, FCL on the noted pairs
  /// it leaves undecided with primitives (not meshes: those are left to the full check). True
  /// means q collides, and so, up to rounding, does every q that puts the tip at the same pose:
  /// GoalSampler rejects all IK solutions of a pose at once by it. Without the broad phase: false.
  /// Counts as one collision check. @throws InvalidArgument for a non-finite q.
  bool tool_in_collision(const robot::Joints6& q);
  /// Validity without the planning margin (the scene's own padding only): for re-checking paths.
  bool is_valid_exact(const robot::Joints6& q);
  /// Number of states checked for collision through is_valid() and motion_valid() so far (by the
  /// broad phase or FCL).
  std::size_t collision_checks() const { return states_checked_; }
  /// How many of those went to FCL (all of them without the broad phase).
  std::size_t fcl_checks() const { return world_->collision_checks(); }

  /// The workspace-bounded motion check of the planner's motion validator (motion_step > 0): every
  /// state a + (b − a)·k/n, k = 1..n, n = motion_segments(a, b), valid (the start a is not checked).
  /// With broad_phase: the end first, then the others in bisection order, in batches. A non-finite
  /// a or b: false (no state of the motion is within the limits), as is_valid() of a non-finite q.
  bool motion_valid(const robot::Joints6& a, const robot::Joints6& b);
  /// As motion_valid(), in order from a: the largest k such that the states 1..k are valid
  /// (n when the motion is valid; 0 for a non-finite a or b).
  std::size_t motion_valid_prefix(const robot::Joints6& a, const robot::Joints6& b);

  /// While a deadline is set, validity and motion checks made after it answer "invalid" at once, so
  /// that a planner whose termination condition is checked between iterations stops at the time
  /// limit even when one motion check alone would take longer (a joint step of 1e-6°). The final
  /// re-check (is_valid_exact) never looks at it. clear_deadline() ends it.
  void set_deadline(std::chrono::steady_clock::time_point deadline) {
    deadline_ = deadline;
    has_deadline_ = true;
    deadline_hit_ = false;
  }
  void clear_deadline() { has_deadline_ = false; }
  /// Whether a check was cut short by the deadline since it was set.
  bool deadline_hit() const { return has_deadline_ && deadline_hit_; }
  /// Cancellation (ExperimentOptions::cancel): while a deadline is set, it counts as passed once
  /// *flag is true, so checks answer "invalid" as after the time limit. Null (the default): none.
  /// The flag must outlive the context's use of it.
  void set_cancel_flag(const std::atomic<bool>* flag) { cancel_ = flag; }
  const std::atomic<bool>* cancel_flag() const { return cancel_; }
  /// Whether the cancel flag is set and true.
  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }

  /// Inverse-kinematics solutions (within the limits, clamped onto them) for the TCP pose
  /// object_T_tcp (metres, object frame): all of them for an OPW arm, the distinct ones the
  /// numerical solver finds otherwise; `out` is cleared first. Collision is not checked.
  std::size_t solve_ik(const Eigen::Isometry3d& object_T_tcp, robot::IkSolutions& out) const;
  /// TCP pose in the object frame at q (forward kinematics).
  Eigen::Isometry3d object_T_tcp(const robot::Joints6& q) const;

  /// The lever arms r_i (m) of the motion check (see the file comment).
  const std::array<double, 6>& lever_arms() const { return lever_arms_; }
  /// Number of segments the workspace-bounded check splits a motion from a to b into (≥ 1; 1 when
  /// motion_step ≤ 0 or a, b are not finite; at most 2^53, the count of a motion far beyond the
  /// joint limits, which cannot be checked step by step anyway).
  std::size_t motion_segments(const robot::Joints6& a, const robot::Joints6& b) const;

  /// Conversions between OMPL states and joint vectors.
  static void to_state(const robot::Joints6& q, ompl::base::State* state);
  static robot::Joints6 from_state(const ompl::base::State* state);

 private:
  /// Index of the first invalid column of `batch` (≤ SphereChecker::kBatch states; its size when all
  /// are valid) by the broad phase and FCL; !in_order: a certain collision anywhere is returned first.
  std::size_t first_invalid(const Eigen::Ref<const Eigen::MatrixXd>& batch, bool in_order);
  /// Validity of lane `lane` of the broad phase's last batch, state q, whose verdict was v: within
  /// the limits and not in collision (FCL on the lane's undecided pairs when v is kUnknown).
  bool lane_valid(scene::BroadVerdict v, std::size_t lane, const Eigen::Ref<const Eigen::VectorXd>& q);
  /// motion_valid() by spans of states cleared by one joint box each (a and b within the limits,
  /// n = motion_segments(a, b)).
  bool motion_valid_spans(const robot::Joints6& a, const robot::Joints6& b, std::size_t n);
  /// True when the deadline is set and has passed or the cancel flag is true (both read every 16th call).
  bool past_deadline();

  const scene::Scene* scene_;
  ContextOptions options_;
  std::unique_ptr<scene::CollisionWorld> world_, exact_world_;
  std::unique_ptr<scene::SphereChecker> broad_;  // of world_, when options_.broad_phase
  std::vector<bool> env_mesh_;  // per environment shape (ShapePair numbering): a mesh
  std::size_t states_checked_ = 0;
  std::vector<std::size_t> order_;  // scratch of motion_valid()
  std::vector<std::pair<std::size_t, std::size_t>> spans_;  // scratch of motion_valid_spans()
  std::chrono::steady_clock::time_point deadline_{};
  bool has_deadline_ = false, deadline_hit_ = false;
  unsigned deadline_tick_ = 0;
  const std::atomic<bool>* cancel_ = nullptr;
  robot::InverseKinematics kinematics_;
  Eigen::Isometry3d base_T_object_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object_T_base_ = Eigen::Isometry3d::Identity();
  robot::Joints6 lower_, upper_;
  std::array<double, 6> lever_arms_{};
  ompl::base::SpaceInformationPtr si_;
};

}  // namespace garrt::planning
