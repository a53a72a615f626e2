#pragma once
/// @file
/// One inverse-kinematics front for any model: the analytic OPW solver when the chain is an
/// ortho-parallel arm with a spherical wrist, damped least squares from several seeds otherwise.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "garrt/robot/numerical_ik.hpp"
#include "garrt/robot/opw_kinematics.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::robot {

/// Inverse kinematics of a RobotModel's tip link.
class InverseKinematics {
 public:
  /// Tries OpwKinematics::from_model(model, opw); falls back to numerical IK when it fails.
  explicit InverseKinematics(RobotModel model, const OpwExtractionOptions& opw = {},
                             const NumericalIkOptions& numerical = {});

  /// True when the analytic solver is used.
  bool analytic() const { return opw_.has_value(); }
  /// The analytic solver, when there is one.
  const std::optional<OpwKinematics>& opw() const { return opw_; }
  const RobotModel& model() const { return model_; }

  /// Solutions for a tip pose in the base frame. Analytic: every solution within the limits.
  /// Numerical: the distinct converged solutions (joint distance > 1e-6) from `seed` (if given) and
  /// 8 seeds spread over the joint ranges — a sample of the solutions, not all of them.
  /// @throws InvalidArgument if `seed` has the wrong size.
  std::vector<Eigen::VectorXd> solve(const Eigen::Isometry3d& base_T_tip, const Eigen::VectorXd* seed = nullptr) const;

 private:
  RobotModel model_;
  std::optional<OpwKinematics> opw_;
  NumericalIkOptions numerical_;
};

}  // namespace garrt::robot
