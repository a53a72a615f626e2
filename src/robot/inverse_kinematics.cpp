// The IK front end: OPW when the geometry fits, multi-start damped least squares otherwise.

#include "garrt/robot/inverse_kinematics.hpp"

#include "garrt/error.hpp"

namespace garrt::robot {

InverseKinematics::InverseKinematics(RobotModel model, const OpwExtractionOptions& opw,
                                     const MultiStartIkOptions& numerical)
    : model_(std::move(model)), chain_(model_), numerical_(numerical) {
  opw_ = OpwKinematics::from_model(model_, opw);
  if (!opw_) why_not_ = OpwKinematics::why_not_opw(model_, opw);
}

std::string InverseKinematics::method() const {
  return analytic() ? "analytic (OPW)" : "numerical (multi-start damped least squares)";
}

std::vector<Eigen::VectorXd> InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip,
                                                      const Eigen::VectorXd* seed) const {
  std::vector<Eigen::VectorXd> out;
  if (opw_) {
    IkSolutions s;
    opw_->solve(base_T_tip, s);
    for (const auto& q : s) out.emplace_back(q);
    return out;
  }
  solve_multi_start_ik(chain_, base_T_tip, seed, numerical_, out);
  return out;
}

std::size_t InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip, IkSolutions& out) const {
  check_arg(model_.dof() == 6, "garrt::robot::InverseKinematics::solve", "a list of 6-joint solutions needs a 6-joint ",
            "model; ", model_.source(), " has ", model_.dof(), " active joints");
  if (opw_) return opw_->solve(base_T_tip, out);
  out.clear();
  std::vector<Eigen::VectorXd> found;
  solve_multi_start_ik(chain_, base_T_tip, nullptr, numerical_, found);
  for (const auto& q : found) out.push_back(q);
  return out.size();
}

Eigen::Isometry3d InverseKinematics::forward(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (opw_ && q.size() == 6) return opw_->forward(q);
  return chain_.tip_pose(q);
}

}  // namespace garrt::robot
