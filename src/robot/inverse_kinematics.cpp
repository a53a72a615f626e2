// The IK front end: OPW when the geometry fits, OPW refined on the model when it nearly fits,
// multi-start damped least squares otherwise.

#include "garrt/robot/inverse_kinematics.hpp"

#include <algorithm>
#include <utility>

#include "garrt/error.hpp"

namespace garrt::robot {

namespace {

/// One refinement: Gauss–Newton steps (the damping starts at 1e-9 and grows only after a step that
/// fails) to 1e-12 m and rad. From an ideal arm's solution ~1e-5 off the model's it takes 2–3
/// steps; 20 attempts leave room for the damping to grow near a singularity. A step is capped at
/// 0.05 rad: a refinement that wants to go farther is heading for another solution.
NumericalIkOptions refinement() {
  NumericalIkOptions o;
  o.max_iterations = 20;
  o.position_tolerance = 1e-12;
  o.orientation_tolerance = 1e-12;
  o.initial_damping = 1e-9;
  o.max_step = 0.05;
  return o;
}

/// Two refined solutions closer than this (infinity norm, rad) are one the ideal arm split in two
/// (two of its branches near a singularity converging to the same solution of the model).
constexpr double kSameSolution = 1e-9;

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
  for (const auto& q : ideal) {
    // solve_numerical_ik keeps q within the limits (clamped), so a kept solution is within them.
    const NumericalIkResult r = solve_numerical_ik(chain_, base_T_tip, q, refinement());
    if (r && !listed(out, r.q)) out.push_back(Joints6(r.q));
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
