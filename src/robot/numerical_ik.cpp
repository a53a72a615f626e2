// Damped-least-squares (Levenberg–Marquardt) inverse kinematics, one descent and multi-start.

#include "garrt/robot/numerical_ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::robot {

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6 e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

void clamp_to_limits(const KinematicChain& chain, Eigen::VectorXd& q) {
  for (std::size_t i = 0; i < chain.dof(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (chain.continuous(i)) {
      q[k] = std::remainder(q[k], 2.0 * kPi);
    } else {
      q[k] = std::clamp(q[k], chain.lower()[k], chain.upper()[k]);
    }
  }
}

bool within_tolerance(const Vector6& e, const NumericalIkOptions& o) {
  return e.head<3>().norm() <= o.position_tolerance && e.tail<3>().norm() <= o.orientation_tolerance;
}

/// Radical inverse of n in base b: the Halton sequence's coordinate.
double radical_inverse(std::uint64_t n, unsigned b) {
  double inv = 1.0 / b, f = inv, x = 0.0;
  for (; n > 0; n /= b, f *= inv) x += f * static_cast<double>(n % b);
  return x;
}

/// A uniform number in [0, 1) from a 64-bit hash of (seed, i) (SplitMix64's finaliser).
double hash_unit(std::uint64_t seed, std::uint64_t i) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (i + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

/// Start n (n ≥ 1) of the scrambled Halton sequence over the joint box.
void start_configuration(const KinematicChain& chain, std::uint64_t seed, std::uint64_t n, Eigen::VectorXd& q) {
  static constexpr unsigned kPrimes[KinematicChain::kMaxJoints] = {2, 3, 5, 7, 11, 13, 17, 19};
  q.resize(static_cast<Eigen::Index>(chain.dof()));
  for (std::size_t i = 0; i < chain.dof(); ++i) {
    double u = radical_inverse(n, kPrimes[i]) + hash_unit(seed, i);  // Cranley–Patterson rotation
    u -= std::floor(u);
    const auto k = static_cast<Eigen::Index>(i);
    q[k] = chain.lower()[k] + (chain.upper()[k] - chain.lower()[k]) * u;
  }
}

bool is_new(const std::vector<Eigen::VectorXd>& found, const Eigen::VectorXd& q, double tolerance) {
  return std::none_of(found.begin(), found.end(),
                      [&](const Eigen::VectorXd& s) { return (s - q).cwiseAbs().maxCoeff() <= tolerance; });
}

void check_options(const MultiStartIkOptions& o) {
  constexpr const char* kWhere = "garrt::robot::solve_multi_start_ik";
  check_arg(o.max_solutions >= 1, kWhere, "max_solutions must be >= 1, got ", o.max_solutions);
  check_arg(o.max_starts >= 1, kWhere, "max_starts must be >= 1, got ", o.max_starts);
  check_arg(o.give_up_after >= 1, kWhere, "give_up_after must be >= 1, got ", o.give_up_after);
  check_arg(std::isfinite(o.distinct_tolerance) && o.distinct_tolerance >= 0.0, kWhere,
            "distinct_tolerance must be finite and >= 0, got ", o.distinct_tolerance);
}

}  // namespace

NumericalIkResult solve_numerical_ik(const KinematicChain& chain, const Eigen::Isometry3d& base_T_tip,
                                     const Eigen::Ref<const Eigen::VectorXd>& seed, const NumericalIkOptions& options) {
  check_arg(static_cast<std::size_t>(seed.size()) == chain.dof(), "garrt::robot::solve_numerical_ik", "seed has ",
            seed.size(), " entries, the model has ", chain.dof(), " active joints");
  check_arg(base_T_tip.matrix().allFinite(), "garrt::robot::solve_numerical_ik", "target pose is not finite");
  NumericalIkResult r;
  r.q = seed;
  clamp_to_limits(chain, r.q);
  Eigen::Isometry3d pose;
  ChainJacobian jac;
  chain.tip_pose_and_jacobian(r.q, pose, jac);
  Vector6 e = pose_error(base_T_tip, pose);
  double err = e.squaredNorm();
  double lambda = options.initial_damping;
  Eigen::VectorXd candidate(r.q.size());
  for (; r.iterations < options.max_iterations; ++r.iterations) {
    if (within_tolerance(e, options)) {
      r.converged = true;
      break;
    }
    Eigen::Matrix<double, 6, 6> a = jac * jac.transpose();
    a.diagonal().array() += lambda * lambda;
    const Vector6 y = a.ldlt().solve(e);
    Eigen::VectorXd dq = jac.transpose() * y;  // (a fixed-capacity vector here trips GCC 12's -Wmaybe-uninitialized)
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > options.max_step) dq *= options.max_step / step;
    candidate = r.q + dq;
    clamp_to_limits(chain, candidate);
    const Vector6 e_new = pose_error(base_T_tip, chain.tip_pose(candidate));
    const double err_new = e_new.squaredNorm();
    if (err_new < err) {
      r.q = candidate;
      e = e_new;
      err = err_new;
      lambda = std::max(lambda / 4.0, 1e-12);
      chain.tip_pose_and_jacobian(r.q, pose, jac);
    } else {
      lambda = std::min(lambda * 8.0, 1e3);
      if (lambda >= 1e3 && step < 1e-15) break;  // stuck at a limit or a singularity
    }
  }
  if (!r.converged) r.converged = within_tolerance(e, options);
  r.position_error = e.head<3>().norm();
  r.orientation_error = e.tail<3>().norm();
  return r;
}

NumericalIkResult solve_numerical_ik(const RobotModel& model, const Eigen::Isometry3d& base_T_tip,
                                     const Eigen::Ref<const Eigen::VectorXd>& seed, const NumericalIkOptions& options) {
  return solve_numerical_ik(KinematicChain(model), base_T_tip, seed, options);
}

std::size_t solve_multi_start_ik(const KinematicChain& chain, const Eigen::Isometry3d& base_T_tip,
                                 const Eigen::VectorXd* seed, const MultiStartIkOptions& options,
                                 std::vector<Eigen::VectorXd>& out) {
  check_options(options);
  check_arg(seed == nullptr || static_cast<std::size_t>(seed->size()) == chain.dof(),
            "garrt::robot::solve_multi_start_ik", "seed has ", seed ? seed->size() : 0, " entries, the chain has ",
            chain.dof(), " joints");
  out.clear();
  if (!base_T_tip.matrix().allFinite()) return 0;
  if ((base_T_tip.translation() - chain.first_joint_origin()).norm() > chain.reach() * (1.0 + 1e-9)) return 0;
  Eigen::VectorXd start;
  int failures_in_a_row = 0;
  for (int k = 0; k < options.max_starts; ++k) {
    if (k == 0 && seed != nullptr) {
      start = *seed;
    } else {
      start_configuration(chain, options.seed, static_cast<std::uint64_t>(k + 1), start);
    }
    const NumericalIkResult r = solve_numerical_ik(chain, base_T_tip, start, options.descent);
    failures_in_a_row = r ? 0 : failures_in_a_row + 1;
    if (r && is_new(out, r.q, options.distinct_tolerance)) out.push_back(r.q);
    if (static_cast<int>(out.size()) >= options.max_solutions) break;
    if (out.empty() && failures_in_a_row >= options.give_up_after) break;
  }
  return out.size();
}

}  // namespace garrt::robot
