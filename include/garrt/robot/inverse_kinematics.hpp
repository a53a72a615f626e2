#pragma once
/// @file
/// One inverse-kinematics front for any model: the analytic OPW solver when the URDF's geometry is
/// an ortho-parallel arm with a spherical wrist (detected and verified by
/// OpwKinematics::from_model()); when it is one only nearly (OpwExtractionOptions::near_tolerance:
/// rounded angles in the URDF), the ideal OPW arm's solutions refined on the exact chain by a few
/// damped Gauss–Newton steps (solve_numerical_ik()); multi-start damped least squares
/// (solve_multi_start_ik()) otherwise. Callers — the planner, the goal sampler, the tools, the
/// Python bindings — use it the same way for all three; which one applies is decided from the model
/// alone.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "garrt/robot/ik_solutions.hpp"
#include "garrt/robot/kinematic_chain.hpp"
#include "garrt/robot/numerical_ik.hpp"
#include "garrt/robot/opw_kinematics.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::robot {

/// Inverse kinematics of a RobotModel's tip link. Copyable; solve() is const and thread-safe.
class InverseKinematics {
 public:
  /// Tries OpwKinematics::from_model(model, opw), then OpwKinematics::idealised_from_model(model,
  /// opw) with refinement; falls back to numerical IK when both fail.
  /// @throws InvalidArgument if the model has no active joint or more than KinematicChain::kMaxJoints.
  explicit InverseKinematics(RobotModel model, const OpwExtractionOptions& opw = {},
                             const MultiStartIkOptions& numerical = {});

  /// True when the analytic solver is used, exact or refined.
  bool analytic() const { return opw_.has_value(); }
  /// True when the model is OPW only within near_tolerance: the analytic solver is the ideal arm's
  /// (its limits opened by kRefineMargin) and each of its solutions is refined on the model's chain,
  /// kept only when it converges to 1e-12 m and 1e-12 rad within the limits (near a singular
  /// wrist some of the arm's solutions can be missed: docs/robot.md).
  bool refined() const { return refined_; }
  /// The analytic solver, when there is one (when refined(), the ideal arm's, whose poses are not
  /// quite the model's).
  const std::optional<OpwKinematics>& opw() const { return opw_; }
  /// Why the analytic solver does not apply, with the deviation ("axis 6 does not pass through the
  /// wrist centre (0.095 m from it)"), or "".
  const std::string& why_not_analytic() const { return why_not_; }
  /// When refined(): why the model is not exactly OPW ("axis 2 is 3.7e-06 rad from perpendicular
  /// to axis 1"); else "".
  const std::string& why_refined() const { return why_refined_; }
  /// "analytic (OPW)", "analytic (OPW, refined on the exact model)" or "numerical (multi-start
  /// damped least squares)".
  std::string method() const;
  /// How far beyond the joint limits the ideal arm's solutions are still refined (rad): the model's
  /// solution near a limit may have its ideal counterpart just outside.
  static constexpr double kRefineMargin = 1e-3;
  const RobotModel& model() const { return model_; }
  const KinematicChain& chain() const { return chain_; }
  const MultiStartIkOptions& numerical_options() const { return numerical_; }

  /// How far a target's rotation R may be from one (every entry of RᵀR − I, and det R − 1).
  static constexpr double kRotationTolerance = 1e-6;

  /// Solutions for a tip pose in the base frame. Analytic: every solution within the limits (refined:
  /// every one the ideal arm's solutions converge to).
  /// Numerical: the distinct converged solutions of solve_multi_start_ik() (the one from `seed`
  /// first, if given; the analytic solvers do not use it) — a sample of the solutions, not all.
  /// @throws InvalidArgument, whichever solver is used, if `seed` has the wrong size, or the pose
  ///         is not finite or its rotation not orthonormal within kRotationTolerance.
  std::vector<Eigen::VectorXd> solve(const Eigen::Isometry3d& base_T_tip, const Eigen::VectorXd* seed = nullptr) const;
  /// The same for a 6-joint model into a fixed-capacity list (cleared first). Allocation-free on
  /// the exact analytic path. @returns out.size(). @throws InvalidArgument if dof() != 6, or for a
  /// pose as above.
  std::size_t solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const;

  /// Tip pose in the base frame at q.
  Eigen::Isometry3d forward(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  /// The ideal arm's solutions refined on chain_ (refined() only).
  std::size_t solve_refined(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const;

  RobotModel model_;
  KinematicChain chain_;
  std::optional<OpwKinematics> opw_;
  std::string why_not_, why_refined_;
  bool refined_ = false;
  MultiStartIkOptions numerical_;
};

}  // namespace garrt::robot
