#pragma once
/// @file
/// Damped-least-squares inverse kinematics for any chain: the fallback for arms without an
/// analytic (OPW) solution.
///
/// Levenberg–Marquardt iteration on the tip pose error (Wampler 1986, "Manipulator inverse
/// kinematic solutions based on vector formulations and damped least-squares methods"; Buss 2004,
/// "Introduction to inverse kinematics with Jacobian transpose, pseudoinverse and damped least
/// squares methods", §5): Δq = Jᵀ(J Jᵀ + λ² I)⁻¹ e with e = [p* − p; log(R* Rᵀ)] in the base frame, λ
/// lowered after a step that reduces |e| and raised after one that does not; q is clamped to the
/// joint limits after every step. It finds one solution near the seed, not all of them.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "garrt/robot/robot_model.hpp"

namespace garrt::robot {

/// Settings of solve_numerical_ik().
struct NumericalIkOptions {
  int max_iterations = 200;             ///< step attempts, accepted or not
  double position_tolerance = 1e-10;    ///< m
  double orientation_tolerance = 1e-10; ///< rad
  double initial_damping = 1e-2;        ///< λ at the start (m or rad)
  double max_step = 0.3;                ///< largest joint change per step (rad or m, infinity norm)
};

/// Outcome of solve_numerical_ik(): converts to true when it converged.
struct NumericalIkResult {
  Eigen::VectorXd q;                 ///< the last iterate (within the limits)
  bool converged = false;
  int iterations = 0;
  double position_error = 0.0;       ///< |p* − p| at q (m)
  double orientation_error = 0.0;    ///< rotation angle between R* and R at q (rad)
  explicit operator bool() const { return converged; }
};

/// Solves tip_pose(q) = base_T_tip from `seed` by damped least squares.
/// @param model any chain; @param base_T_tip the target tip pose in the base frame;
/// @param seed start configuration (dof() entries; clamped into the limits).
/// @throws InvalidArgument if seed.size() != model.dof() or the target is not finite.
NumericalIkResult solve_numerical_ik(const RobotModel& model, const Eigen::Isometry3d& base_T_tip,
                                     const Eigen::Ref<const Eigen::VectorXd>& seed,
                                     const NumericalIkOptions& options = {});

}  // namespace garrt::robot
