#pragma once
/// @file
/// One inverse-kinematics front for any model: the analytic OPW solver when the URDF's geometry is
/// an ortho-parallel arm with a spherical wrist (detected and verified by
/// OpwKinematics::from_model()), multi-start damped least squares (solve_multi_start_ik())
/// otherwise. Callers — the planner, the goal sampler, the tools, the Python bindings — use it the
/// same way for both; which one applies is decided from the model alone.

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
  /// Tries OpwKinematics::from_model(model, opw); falls back to numerical IK when it fails.
  /// @throws InvalidArgument if the model has no active joint or more than KinematicChain::kMaxJoints.
  explicit InverseKinematics(RobotModel model, const OpwExtractionOptions& opw = {},
                             const MultiStartIkOptions& numerical = {});

  /// True when the analytic solver is used.
  bool analytic() const { return opw_.has_value(); }
  /// The analytic solver, when there is one.
  const std::optional<OpwKinematics>& opw() const { return opw_; }
  /// Why the analytic solver does not apply ("axis 6 does not pass through the wrist centre"), or "".
  const std::string& why_not_analytic() const { return why_not_; }
  /// "analytic (OPW)" or "numerical (multi-start damped least squares)".
  std::string method() const;
  const RobotModel& model() const { return model_; }
  const KinematicChain& chain() const { return chain_; }
  const MultiStartIkOptions& numerical_options() const { return numerical_; }

  /// Solutions for a tip pose in the base frame. Analytic: every solution within the limits.
  /// Numerical: the distinct converged solutions of solve_multi_start_ik() (the one from `seed`
  /// first, if given) — a sample of the solutions, not all of them.
  /// @throws InvalidArgument if `seed` has the wrong size.
  std::vector<Eigen::VectorXd> solve(const Eigen::Isometry3d& base_T_tip, const Eigen::VectorXd* seed = nullptr) const;
  /// The same for a 6-joint model into a fixed-capacity list (cleared first). Allocation-free on
  /// the analytic path. @returns out.size(). @throws InvalidArgument if dof() != 6.
  std::size_t solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const;

  /// Tip pose in the base frame at q.
  Eigen::Isometry3d forward(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  RobotModel model_;
  KinematicChain chain_;
  std::optional<OpwKinematics> opw_;
  std::string why_not_;
  MultiStartIkOptions numerical_;
};

}  // namespace garrt::robot
