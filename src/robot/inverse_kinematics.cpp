// The IK front end: OPW when the geometry fits, OPW refined on the model when it nearly fits,
// multi-start damped least squares otherwise.

#include "garrt/robot/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "garrt/constants.hpp"

#include "garrt/error.hpp"

namespace garrt::robot {

namespace {

/// One refinement: Gauss–Newton steps (the damping starts at 1e-9 and grows only after a step that
/// fails) to 1e-12 m and rad. From an ideal arm's solution ~1e-5 off the model's it takes 2–3
/// steps; 50 attempts leave room for the damping to grow near a singularity (23–29 there). A step is capped at
/// 0.05 rad: a refinement that wants to go farther is heading for another solution.
NumericalIkOptions refinement() {
  NumericalIkOptions o;
  o.max_iterations = 50;  // near the shoulder singularity 20 left a few solutions 6e-7 m short
  o.position_tolerance = 1e-12;
  o.orientation_tolerance = 1e-12;
  o.initial_damping = 1e-9;
  o.max_step = 0.05;
  return o;
}

/// Two refined solutions closer than this (infinity norm, rad) are one the ideal arm split in two
/// (two of its branches near a singularity converging to the same solution of the model, each
/// stopped within 1e-12 of the pose but up to ~1e-7 rad apart along a flat direction).
constexpr double kSameSolution = 1e-6;

/// The ideal arm's solution q refined on the chain. Near a singular wrist (|sin q5| < 1e-2) the
/// ideal q4 and q6 are set by the model's deviation more than by the pose, and can be far from the
/// model's along the flat direction of q4 ± q6, where the capped steps do not reach: there seeds
/// with q4 turned by kπ/4 and q6 turned back (keeping q4 + q6, or q4 − q6) are tried as well.
std::optional<Eigen::VectorXd> refine(const KinematicChain& chain, const Eigen::Isometry3d& target, const Joints6& q) {
  const NumericalIkOptions o = refinement();
  NumericalIkResult r = solve_numerical_ik(chain, target, q, o);
  if (r) return std::move(r.q);
  if (std::abs(std::sin(q[4])) >= 1e-2) return std::nullopt;
  for (int k = 1; k < 8; ++k) {
    for (const double sense : {1.0, -1.0}) {
      Eigen::VectorXd seed = q;
      seed[3] += k * kPi / 4.0;
      seed[5] -= sense * k * kPi / 4.0;
      r = solve_numerical_ik(chain, target, seed, o);
      if (r) return std::move(r.q);
    }
  }
  return std::nullopt;
}

/// q with every joint wrapped into [−π, π] (the ideal arm lists a solution and its 2π copies).
Joints6 wrapped(const Joints6& q) {
  Joints6 w;
  for (int i = 0; i < 6; ++i) w[i] = std::remainder(q[i], 2.0 * kPi);
  return w;
}

/// A refined solution, kept for the ideal arm's 2π copies of the solution it came from.
struct Refined {
  Joints6 base, shift;  // the ideal solution, wrapped, and what its copy added
  Eigen::VectorXd q;
};

bool listed(const IkSolutions& out, const Eigen::VectorXd& q) {
  return std::any_of(out.begin(), out.end(),
                     [&](const Joints6& s) { return (s - q).cwiseAbs().maxCoeff() <= kSameSolution; });
}

}  // namespace

InverseKinematics::InverseKinematics(RobotModel model, const OpwExtractionOptions& opw,
                                     const MultiStartIkOptions& numerical)
    : model_(std::move(model)), chain_(model_), numerical_(numerical) {
  opw_ = OpwKinematics::from_model(model_, opw);
  if (opw_) return;
  if (!(opw.near_tolerance > opw.tolerance)) {  // refinement off (near_tolerance 0): numerical
    why_not_ = OpwKinematics::why_not_opw(model_, opw);
    return;
  }
  std::string why_not_exactly = OpwKinematics::why_not_opw(model_, opw);
  const auto ideal = OpwKinematics::idealised_from_model(model_, opw, &why_not_);
  if (!ideal) return;  // why_not_: why not even nearly (the first test the chain fails at that tolerance)
  why_refined_ = std::move(why_not_exactly);
  why_not_.clear();
  refined_ = true;
  const Joints6 margin = Joints6::Constant(kRefineMargin);
  opw_ = OpwKinematics(ideal->parameters(), ideal->lower() - margin, ideal->upper() + margin, ideal->wraps());
}

std::string InverseKinematics::method() const {
  if (refined_) return "analytic (OPW, refined on the exact model)";
  return analytic() ? "analytic (OPW)" : "numerical (multi-start damped least squares)";
}

std::size_t InverseKinematics::solve_refined(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const {
  IkSolutions ideal;
  opw_->solve(base_T_tip, ideal);
  out.clear();
  const Eigen::VectorXd lower = model_.lower_limits(), upper = model_.upper_limits();
  std::vector<Refined> done;
  for (const auto& q : ideal) {
    const Joints6 base = wrapped(q), shift = q - base;
    // A 2π copy of a solution refined already is that solution's copy: exact, no refinement —
    // unless it falls a rounding beyond a limit (a solution at the limit): then it is refined.
    const auto same = std::find_if(done.begin(), done.end(),
                                   [&](const Refined& d) { return (d.base - base).cwiseAbs().maxCoeff() <= 1e-9; });
    if (same != done.end()) {
      const Eigen::VectorXd copy = same->q + (shift - same->shift);
      if ((copy.array() >= lower.array()).all() && (copy.array() <= upper.array()).all()) {
        if (!listed(out, copy)) out.push_back(Joints6(copy));
        continue;
      }
    }
    // solve_numerical_ik keeps q within the limits (clamped), so a kept solution is within them.
    std::optional<Eigen::VectorXd> r = refine(chain_, base_T_tip, q);
    if (!r) continue;  // a copy of it within the limits may still converge: not remembered
    if (!listed(out, *r)) out.push_back(Joints6(*r));
    done.push_back({base, shift, std::move(*r)});
  }
  if (ideal.truncated()) out.mark_truncated();  // the ideal arm's dropped copies are the model's too
  return out.size();
}

std::vector<Eigen::VectorXd> InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip,
                                                      const Eigen::VectorXd* seed) const {
  std::vector<Eigen::VectorXd> out;
  if (opw_) {
    IkSolutions s;
    if (refined_) {
      solve_refined(base_T_tip, s);
    } else {
      opw_->solve(base_T_tip, s);
    }
    for (const auto& q : s) out.emplace_back(q);
    return out;
  }
  solve_multi_start_ik(chain_, base_T_tip, seed, numerical_, out);
  return out;
}

std::size_t InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const {
  check_arg(model_.dof() == 6, "garrt::robot::InverseKinematics::solve", "a list of 6-joint solutions needs a 6-joint ",
            "model; ", model_.source(), " has ", model_.dof(), " active joints");
  if (refined_) return solve_refined(base_T_tip, out);
  if (opw_) return opw_->solve(base_T_tip, out);
  out.clear();
  std::vector<Eigen::VectorXd> found;
  solve_multi_start_ik(chain_, base_T_tip, nullptr, numerical_, found);
  for (const auto& q : found) out.push_back(q);
  return out.size();
}

Eigen::Isometry3d InverseKinematics::forward(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (opw_ && !refined_ && q.size() == 6) return opw_->forward(q);  // (the ideal arm's poses are not the model's)
  return chain_.tip_pose(q);
}

}  // namespace garrt::robot
