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

/// The angle about unit axis w that turns u's component across w onto v's (Paden–Kahan subproblem 1).
double turn_about(const Eigen::Vector3d& w, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const Eigen::Vector3d a = u - w * w.dot(u), b = v - w * w.dot(v);
  return std::atan2(w.dot(a.cross(b)), a.dot(b));
}

/// The wrist joints that give the tip the target's orientation for the arm joints of q, on the exact
/// chain, both branches (Paden–Kahan subproblem 2, then 1, on the axes' product of exponentials:
/// R(q) = e^[ω4]q4 e^[ω5]q5 e^[ω6]q6 R(q1, q2, q3, 0, 0, 0)). Exact for any three wrist axes, and
/// well conditioned where Newton steps are not: at a nearly singular wrist the tilt's direction,
/// which sets q4, is read off the orientation directly. Each branch's q4 and q6 are taken nearest q's.
std::vector<Eigen::VectorXd> wrist_branches(const KinematicChain& chain, const Eigen::Matrix3d& target,
                                            const Eigen::VectorXd& q) {
  Eigen::VectorXd zero = q;
  zero.tail<3>().setZero();
  Eigen::Isometry3d pose;
  ChainJacobian jac;
  chain.tip_pose_and_jacobian(zero, pose, jac);
  const Eigen::Vector3d w4 = jac.block<3, 1>(3, 3), w5 = jac.block<3, 1>(3, 4), w6 = jac.block<3, 1>(3, 5);
  const Eigen::Matrix3d m = target * pose.linear().transpose();
  const Eigen::Vector3d v = m * w6;  // e^[ω4]q4 e^[ω5]q5 ω6 = v: the point c = e^[ω5]q5 ω6 = e^-[ω4]q4 v
  const double c45 = w4.dot(w5), d = c45 * c45 - 1.0;
  const Eigen::Vector3d n = w4.cross(w5);
  if (std::abs(d) < 1e-12) return {};  // axes 4 and 5 parallel: not a wrist
  const double a = w4.dot(v), b = w5.dot(w6), alpha = (c45 * b - a) / d, beta = (c45 * a - b) / d;
  // γ² |n|⁴ = (1 − a²)(1 − c45²) − (b − a c45)², with 1 − a² as |ω4 × v|²: no cancellation where
  // v is nearly ω4 (a nearly singular wrist), which leaves γ, and so q5 and q4, to the last digits.
  const double g2 = (w4.cross(v).squaredNorm() * n.squaredNorm() - (b - a * c45) * (b - a * c45)) /
                    (n.squaredNorm() * n.squaredNorm());
  std::vector<Eigen::VectorXd> out;
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector3d c = alpha * w4 + beta * w5 + sign * std::sqrt(std::max(g2, 0.0)) * n;
    Eigen::VectorXd b = q;
    b[4] = turn_about(w5, w6, c);
    b[3] = -turn_about(w4, v, c);
    const Eigen::Matrix3d rest = Eigen::AngleAxisd(b[4], w5).toRotationMatrix().transpose() *
                                 Eigen::AngleAxisd(b[3], w4).toRotationMatrix().transpose() * m;
    const Eigen::Vector3d u = w6.unitOrthogonal();
    b[5] = turn_about(w6, u, rest * u);
    for (const int i : {3, 5}) b[i] = q[i] + std::remainder(b[i] - q[i], 2.0 * kPi);
    out.push_back(std::move(b));
    if (g2 <= 0.0) break;
  }
  return out;
}

/// The wrist branch of q's arm joints nearest q's own wrist (its q5 nearest), or nullopt.
std::optional<Eigen::VectorXd> same_branch(const KinematicChain& chain, const Eigen::Matrix3d& target,
                                           const Eigen::VectorXd& q) {
  std::vector<Eigen::VectorXd> b = wrist_branches(chain, target, q);
  if (b.empty()) return std::nullopt;
  return std::abs(b.front()[4] - q[4]) <= std::abs(b.back()[4] - q[4]) ? b.front() : b.back();
}

/// Newton steps on the arm joints q1–q3 toward the target's tip position, the wrist re-solved
/// exactly for the orientation at every evaluation (Jacobian by forward differences), from s in
/// place; a step that does not bring the tip nearer ends them.
void arm_rounds(const KinematicChain& chain, const Eigen::Isometry3d& target, Eigen::VectorXd& s) {
  const Eigen::Matrix3d& r = target.linear();
  constexpr double kStep = 1e-7;  // rad: the differences' step
  double error = (target.translation() - chain.tip_pose(s).translation()).norm();
  for (int round = 0; round < 6 && error >= 1e-13; ++round) {
    const Eigen::Vector3d at = chain.tip_pose(s).translation(), e = target.translation() - at;
    Eigen::Matrix3d j;
    for (int i = 0; i < 3; ++i) {
      Eigen::VectorXd t = s;
      t[i] += kStep;
      const std::optional<Eigen::VectorXd> w = same_branch(chain, r, t);
      if (!w) return;
      j.col(i) = (chain.tip_pose(*w).translation() - at) / kStep;
    }
    Eigen::VectorXd next = s;
    next.head<3>() += j.fullPivLu().solve(e);
    const std::optional<Eigen::VectorXd> w = same_branch(chain, r, next);
    if (!w || !w->allFinite()) return;
    const double next_error = (target.translation() - chain.tip_pose(*w).translation()).norm();
    if (!(next_error < error)) return;
    s = *w;
    error = next_error;
  }
}

/// The seeds of a nearly singular wrist's solutions, one per wrist branch, their q4 no longer left
/// to the ideal arm's: arm_rounds from each branch of q's arm joints. Where q's arm joints admit
/// one branch only (the tilt the pose needs is below their error), the branches are taken again
/// at the arm joints that one reached.
std::vector<Eigen::VectorXd> wrist_seeds(const KinematicChain& chain, const Eigen::Isometry3d& target,
                                         const Eigen::VectorXd& q) {
  std::vector<Eigen::VectorXd> seeds = wrist_branches(chain, target.linear(), q);
  if (seeds.size() == 1) {
    arm_rounds(chain, target, seeds.front());
    std::vector<Eigen::VectorXd> again = wrist_branches(chain, target.linear(), seeds.front());
    if (!again.empty()) seeds = std::move(again);
  }
  for (auto& s : seeds) {
    arm_rounds(chain, target, s);
    for (const int i : {3, 5}) {  // a branch's turn beyond a limit, brought back by 2π if that fits
      if (s[i] > chain.upper()[i]) s[i] -= 2.0 * kPi;
      if (s[i] < chain.lower()[i]) s[i] += 2.0 * kPi;
    }
  }
  return seeds;
}

/// The ideal arm's solution q refined on the chain: the solutions (at most two: a nearly singular
/// wrist's two branches) not listed yet (none if the wrist seeds converge only to listed ones). Near
/// a singular wrist the ideal q4 and q6 are set by the model's deviation more than by the pose, and
/// the capped steps along the flat direction of q4 ∓ q6 do not reach the model's: there
/// (seeded_wrist) each wrist branch is refined from its exact wrist seed (wrist_seeds), and, failing
/// that, from the ideal solution and then (nearly_singular_wrist) from seeds with q4 turned by kπ/4
/// and q6 turned back (keeping q4 + q6, or q4 − q6).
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

/// True near a singular wrist, where refine() retries from seeds turned along q4 ∓ q6.
bool nearly_singular_wrist(double q5) { return std::abs(std::sin(q5)) < 1e-2; }

/// True nearer still, where refine() seeds the wrist on the exact chain first: from 1e-3 down the
/// ideal arm's wrist alone missed solutions (7 of 784 at q5 = 1e-4, none at 1e-3 and 1e-2, where it
/// is half the cost: 22 against 45 µs a pose at q5 = 1e-2).
bool seeded_wrist(double q5) { return std::abs(std::sin(q5)) < 1e-3; }

/// The solutions of one pose found so far, and when another is one of them.
struct Listing {
  const KinematicChain& chain;
  const Eigen::Isometry3d& target;
  IkSolutions& out;

  /// Within kSameSolution; or, near a singular wrist, within 1e-2 and the midpoint reaching the pose
  /// to 1e-10: two ends of the flat direction (a pose to 1e-12 leaves the joints free by 1e-12 / |q5|
  /// along q4 ∓ q6) — where two distinct solutions would have a midpoint off the pose.
  bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const double d = (a - b).cwiseAbs().maxCoeff();
    if (d <= kSameSolution) return true;
    if (d > 1e-2 || !nearly_singular_wrist(a[4])) return false;
    const Eigen::Isometry3d mid = chain.tip_pose(0.5 * (a + b));
    const Eigen::AngleAxisd turn(mid.linear().transpose() * target.linear());
    return (mid.translation() - target.translation()).norm() <= 1e-10 && std::abs(turn.angle()) <= 1e-10;
  }
  bool listed(const Eigen::VectorXd& q) const {
    return std::any_of(out.begin(), out.end(), [&](const Joints6& s) { return same(s, q); });
  }
  /// True if q is one of `found` or of `out`.
  bool known(const std::vector<Eigen::VectorXd>& found, const Eigen::VectorXd& q) const {
    return listed(q) || std::any_of(found.begin(), found.end(), [&](const Eigen::VectorXd& f) { return same(f, q); });
  }
  void add(const Eigen::VectorXd& q) {
    if (!listed(q)) out.push_back(Joints6(q));
  }
};

/// The ideal arm's solution q refined on the chain: the solutions (at most two: a nearly singular
/// wrist's two branches) not listed yet (none if the wrist seeds converge only to listed ones). Near
/// a singular wrist the ideal q4 and q6 are set by the model's deviation more than by the pose, and
/// the capped steps along the flat direction of q4 ∓ q6 do not reach the model's: there
/// (seeded_wrist) each wrist branch is refined from its exact wrist seed (wrist_seeds), and, failing
/// that, from the ideal solution and then (nearly_singular_wrist) from seeds with q4 turned by kπ/4
/// and q6 turned back (keeping q4 + q6, or q4 − q6).
std::vector<Eigen::VectorXd> refine(const Listing& listing, const Joints6& q) {
  const KinematicChain& chain = listing.chain;
  const Eigen::Isometry3d& target = listing.target;
  const NumericalIkOptions o = refinement();
  std::vector<Eigen::VectorXd> found;
  NumericalIkResult r;
  int converged = 0;  // known solutions included
  if (seeded_wrist(q[4])) {
    for (const Eigen::VectorXd& seed : wrist_seeds(chain, target, q)) {
      r = solve_numerical_ik(chain, target, seed, o);
      if (r && !listing.known(found, r.q)) found.push_back(std::move(r.q));
      converged += r.converged;
    }
    if (converged >= 2) return found;  // both branches; else the ideal solution too (one may be lost)
  }
  r = solve_numerical_ik(chain, target, q, o);
  if (r && !(seeded_wrist(q[4]) && listing.known(found, r.q))) found.push_back(std::move(r.q));
  converged += r.converged;
  if (!nearly_singular_wrist(q[4]) || converged > 0) return found;
  for (int k = 1; k < 8 && found.empty(); ++k) {
    for (const double sense : {1.0, -1.0}) {
      Eigen::VectorXd seed = q;
      seed[3] += k * kPi / 4.0;
      seed[5] -= sense * k * kPi / 4.0;
      r = solve_numerical_ik(chain, target, seed, o);
      if (r) {
        found.push_back(std::move(r.q));
        break;
      }
    }
  }
  return found;
}

/// q and each of its copies turned by multiples of 2π within the limits (all of them, as the ideal
/// arm lists them; no more than a full list's worth), added to the listing if new.
void add_with_copies(Listing& listing, const Eigen::VectorXd& q, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper) {
  std::vector<Eigen::VectorXd> copies{q};
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const std::size_t n = copies.size();
    const double first = std::ceil((lower[i] - q[i]) / kTwoPi), last = std::floor((upper[i] - q[i]) / kTwoPi);
    for (std::size_t c = 0; c < n; ++c) {
      for (double turns = first; turns <= last && copies.size() <= IkSolutions::kCapacity; ++turns) {
        if (turns == 0.0) continue;
        Eigen::VectorXd t = copies[c];
        t[i] += turns * kTwoPi;
        if (t[i] >= lower[i] && t[i] <= upper[i]) copies.push_back(std::move(t));
      }
    }
  }
  for (const auto& c : copies) listing.add(c);
}

// A target for solve(): finite, its rotation a rotation (RᵀR = I and det R = +1 to
// kRotationTolerance); the OPW solver took a sheared "rotation" for 16 solutions.
void check_target(const Eigen::Isometry3d& base_T_tip, const char* where) {
  check_arg(base_T_tip.matrix().allFinite(), where, "base_T_tip is not finite");
  const Eigen::Matrix3d r = base_T_tip.linear();
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  check_arg(off <= InverseKinematics::kRotationTolerance && std::abs(r.determinant() - 1.0) <= InverseKinematics::kRotationTolerance,
            where, "base_T_tip's rotation is not orthonormal (|RᵀR − I| = ", off, ", det R = ", r.determinant(),
            "; tolerance ", InverseKinematics::kRotationTolerance, ")");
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
  std::vector<Joints6> seeded;  // nearly singular wrists: the arms whose two wrist branches are listed
  std::vector<Eigen::VectorXd> copies;  // their solutions, whose 2π copies are listed last
  Listing listing{chain_, base_T_tip, out};
  for (const auto& q : ideal) {
    const Joints6 base = wrapped(q), shift = q - base;
    // Near a singular wrist each arm (q1–q3) is seeded once, for both branches and all their copies.
    const auto arm_seeded = [&](const Joints6& a) { return (a.head<3>() - base.head<3>()).cwiseAbs().maxCoeff() <= 1e-9; };
    if (seeded_wrist(q[4]) && std::any_of(seeded.begin(), seeded.end(), arm_seeded)) continue;
    // A 2π copy of a solution refined already is that solution's copy: exact, no refinement —
    // unless it falls a rounding beyond a limit (a solution at the limit): then it is refined.
    const auto same = std::find_if(done.begin(), done.end(),
                                   [&](const Refined& d) { return (d.base - base).cwiseAbs().maxCoeff() <= 1e-9; });
    if (same != done.end()) {
      const Eigen::VectorXd copy = same->q + (shift - same->shift);
      if ((copy.array() >= lower.array()).all() && (copy.array() <= upper.array()).all()) {
        listing.add(copy);
        continue;
      }
    }
    // solve_numerical_ik keeps q within the limits (clamped), so a kept solution is within them.
    std::vector<Eigen::VectorXd> r = refine(listing, q);
    for (const auto& s : r) {
      listing.add(s);
      // each branch's copies (the ideal's need not match), after every arm's own solutions: a full
      // list drops copies, never a branch
      if (seeded_wrist(q[4])) copies.push_back(s);
    }
    if (seeded_wrist(q[4])) {
      if (r.size() == 2) seeded.push_back(base);
    } else if (!r.empty()) {
      done.push_back({base, shift, std::move(r.front())});
    }
  }
  for (const auto& c : copies) add_with_copies(listing, c, lower, upper);
  if (ideal.truncated()) out.mark_truncated();  // the ideal arm's dropped copies are the model's too
  return out.size();
}

std::vector<Eigen::VectorXd> InverseKinematics::solve(const Eigen::Isometry3d& base_T_tip,
                                                      const Eigen::VectorXd* seed) const {
  constexpr const char* kWhere = "garrt::robot::InverseKinematics::solve";
  check_target(base_T_tip, kWhere);
  check_arg(seed == nullptr || static_cast<std::size_t>(seed->size()) == model_.dof(), kWhere, "seed has ",
            seed ? seed->size() : 0, " entries, the model has ", model_.dof(), " active joints");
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
  check_target(base_T_tip, "garrt::robot::InverseKinematics::solve");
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
