// Damped-least-squares (Levenberg–Marquardt) inverse kinematics, and the IK front end.

#include "garrt/robot/numerical_ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/robot/inverse_kinematics.hpp"

namespace garrt::robot {

namespace {


Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

void clamp_to_limits(const RobotModel& model, Eigen::VectorXd& q) {
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Joint& j = model.active_joint(i);
    auto& v = q[static_cast<Eigen::Index>(i)];
    if (j.type == JointType::kContinuous) {
      v = std::remainder(v, 2.0 * kPi);
    } else {
      v = std::clamp(v, j.lower, j.upper);
    }
  }
}

double weyl(int n, std::size_t i) {
  // Fractional parts of n·√p for the first primes: a deterministic spread over the box.
  static constexpr double kAlpha[] = {0.41421356237309515, 0.7320508075688772, 0.2360679774997898,
                                      0.6457513110645907,  0.3166247903554,    0.6055512754639891,
                                      0.1231056256176606,  0.3588989435406736, 0.7958315233127191,
                                      0.3851648071345037,  0.5677643628300219, 0.0827625303112260};
  const double x = n * kAlpha[i % 12] + static_cast<double>(i / 12) * 0.5;
  return x - std::floor(x);
}

}  // namespace

NumericalIkResult solve_numerical_ik(const RobotModel& model, const Eigen::Isometry3d& base_T_tip,
                                     const Eigen::Ref<const Eigen::VectorXd>& seed, const NumericalIkOptions& options) {
  check_arg(static_cast<std::size_t>(seed.size()) == model.dof(), "garrt::robot::solve_numerical_ik", "seed has ",
            seed.size(), " entries, the model has ", model.dof(), " active joints");
  check_arg(base_T_tip.matrix().allFinite(), "garrt::robot::solve_numerical_ik", "target pose is not finite");
  NumericalIkResult r;
  r.q = seed;
  clamp_to_limits(model, r.q);
  const int tip = model.tip_link();
  Eigen::Matrix<double, 6, 1> e = pose_error(base_T_tip, model.link_pose(r.q, tip));
  double err = e.squaredNorm();
  double lambda = options.initial_damping;
  for (; r.iterations < options.max_iterations; ++r.iterations) {
    if (e.head<3>().norm() <= options.position_tolerance && e.tail<3>().norm() <= options.orientation_tolerance) {
      r.converged = true;
      break;
    }
    const Eigen::MatrixXd jac = model.jacobian(r.q, tip);
    Eigen::Matrix<double, 6, 6> a = jac * jac.transpose();
    a.diagonal().array() += lambda * lambda;
    Eigen::VectorXd dq = jac.transpose() * a.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > options.max_step) dq *= options.max_step / step;
    Eigen::VectorXd candidate = r.q + dq;
    clamp_to_limits(model, candidate);
    const Eigen::Matrix<double, 6, 1> e_new = pose_error(base_T_tip, model.link_pose(candidate, tip));
    const double err_new = e_new.squaredNorm();
    if (err_new < err) {
      r.q = candidate;
      e = e_new;
      err = err_new;
      lambda = std::max(lambda / 4.0, 1e-12);
    } else {
      lambda = std::min(lambda * 8.0, 1e3);
      if (lambda >= 1e3 && step < 1e-15) break;  // stuck at a limit or a singularity
    }
  }
  r.position_error = e.head<3>().norm();
  r.orientation_error = e.tail<3>().norm();
  return r;
}

InverseKinematics::InverseKinematics(RobotModel model, const OpwExtractionOptions& opw, const NumericalIkOptions& numerical)
    : model_(std::move(model)), opw_(OpwKinematics::from_model(model_, opw)), numerical_(numerical) {}

std::vector<Eigen::VectorXd> InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip, const Eigen::VectorXd* seed) const {
  std::vector<Eigen::VectorXd> out;
  if (opw_) {
    IkSolutions s;
    opw_->solve(base_T_tip, s);
    for (const auto& q : s) out.emplace_back(q);
    return out;
  }
  check_arg(seed == nullptr || static_cast<std::size_t>(seed->size()) == model_.dof(),
            "garrt::robot::InverseKinematics::solve", "seed has the wrong size");
  if (!base_T_tip.matrix().allFinite()) return out;
  std::vector<Eigen::VectorXd> seeds;
  if (seed != nullptr) seeds.push_back(*seed);
  const Eigen::VectorXd lo = model_.lower_limits(), hi = model_.upper_limits();
  for (int n = 1; n <= 8; ++n) {
    Eigen::VectorXd s(lo.size());
    for (Eigen::Index i = 0; i < lo.size(); ++i) s[i] = lo[i] + (hi[i] - lo[i]) * weyl(n, static_cast<std::size_t>(i));
    seeds.push_back(s);
  }
  for (const auto& s : seeds) {
    const NumericalIkResult r = solve_numerical_ik(model_, base_T_tip, s, numerical_);
    if (!r) continue;
    const bool duplicate =
        std::any_of(out.begin(), out.end(), [&](const Eigen::VectorXd& q) { return (q - r.q).norm() < 1e-6; });
    if (!duplicate) out.push_back(r.q);
  }
  return out;
}

}  // namespace garrt::robot
