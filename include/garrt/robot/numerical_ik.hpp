#pragma once
/// @file
/// Damped-least-squares inverse kinematics for any chain: the fallback for arms without an
/// analytic (OPW) solution.
///
/// One descent (solve_numerical_ik): Levenberg–Marquardt iteration on the tip pose error (Wampler
/// 1986, "Manipulator inverse kinematic solutions based on vector formulations and damped
/// least-squares methods"; Buss 2004, "Introduction to inverse kinematics with Jacobian transpose,
/// pseudoinverse and damped least squares methods", §5): Δq = Jᵀ(J Jᵀ + λ² I)⁻¹ e with
/// e = [p* − p; log(R* Rᵀ)] in the base frame, λ lowered after a step that reduces |e| and raised
/// after one that does not; q is clamped to the joint limits after every step. It finds one
/// solution near the seed, not all of them.
///
/// Several solutions (solve_multi_start_ik): descents from the caller's seed and then from a
/// scrambled Halton sequence of starts spread over the joint box (deterministic for
/// MultiStartIkOptions::seed); converged results farther than distinct_tolerance (infinity norm)
/// from every earlier one are kept, until max_solutions are found or the starts run out. A pose
/// farther from the first joint than the chain's reach is refused without iterating, and a pose for
/// which give_up_after starts in a row found nothing is declared unreachable.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "garrt/robot/kinematic_chain.hpp"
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
/// The same on a prepared chain (no allocation per iteration).
NumericalIkResult solve_numerical_ik(const KinematicChain& chain, const Eigen::Isometry3d& base_T_tip,
                                     const Eigen::Ref<const Eigen::VectorXd>& seed,
                                     const NumericalIkOptions& options = {});

/// NumericalIkOptions{} with another iteration limit.
inline NumericalIkOptions with_iterations(int max_iterations) {
  NumericalIkOptions o;
  o.max_iterations = max_iterations;
  return o;
}

/// Settings of solve_multi_start_ik().
struct MultiStartIkOptions {
  /// Each descent. 50 iterations, not 200: from a random start a descent that converges does so in
  /// 20 on average, and one still short after 50 rarely gets there (on the UR5-like arm, 200
  /// iterations convert 52 % of the starts at 190 µs per failed one, 50 about 44 % at a quarter of
  /// that), so more starts find more solutions in the same time.
  NumericalIkOptions descent = with_iterations(50);
  int max_solutions = 8;               ///< stop after this many distinct solutions
  int max_starts = 32;                 ///< descents at most (the caller's seed counts as one)
  int give_up_after = 16;              ///< starts in a row without any solution: unreachable
  double distinct_tolerance = 1e-3;    ///< solutions closer than this (infinity norm, rad or m) are one
  std::uint64_t seed = 0;              ///< scrambles the start sequence; same seed, same answers
};

/// Distinct converged solutions for base_T_tip, in the order found (the one from `seed` first when
/// it converges); `out` is cleared first. Non-finite targets give none.
/// @throws InvalidArgument if `seed` has the wrong size or an option is out of range.
std::size_t solve_multi_start_ik(const KinematicChain& chain, const Eigen::Isometry3d& base_T_tip,
                                 const Eigen::VectorXd* seed, const MultiStartIkOptions& options,
                                 std::vector<Eigen::VectorXd>& out);

}  // namespace garrt::robot
