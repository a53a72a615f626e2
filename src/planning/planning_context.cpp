#include "garrt/planning/planning_context.hpp"

#include <algorithm>
#include <cmath>
#include <variant>
#include <ompl/base/DiscreteMotionValidator.h>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/scene/sphere_checker.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::planning {

namespace {


robot::InverseKinematics make_kinematics(const scene::Scene& scene) {
  const std::string why = robot::why_not_six_revolute(scene.robot);
  if (!why.empty()) {
    throw InvalidArgument("garrt::planning::PlanningContext: " + scene.urdf_path.string() + ": " + why);
  }
  return robot::InverseKinematics(scene.robot);
}

// Validity = within the bounds and not in collision, through the context (which counts the checks).
class ContextValidityChecker : public ompl::base::StateValidityChecker {
 public:
  ContextValidityChecker(const ompl::base::SpaceInformationPtr& si, PlanningContext* context)
      : ompl::base::StateValidityChecker(si), context_(context) {}
  bool isValid(const ompl::base::State* state) const override {
    return context_->is_valid(PlanningContext::from_state(state));
  }

 private:
  PlanningContext* context_;
};

// Lever arm of each active joint: the largest distance from its axis to any collision shape moved
// by it (shape centre distance + bounding radius), over spread configurations, plus 5 %.
std::array<double, 6> compute_lever_arms(const robot::RobotModel& model, const robot::Joints6& lo,
                                         const robot::Joints6& hi) {
  std::array<double, 6> arms{};
  stats::Engine g = stats::make_engine(0x1e7e7a53ULL, 0);
  std::vector<Eigen::Isometry3d> base_T_link, base_T_joint;
  std::vector<Eigen::Vector3d> axes;
  const auto& links = model.links();
  for (int sample = 0; sample < 256; ++sample) {
    robot::Joints6 q;
    for (int i = 0; i < 6; ++i) q[i] = sample == 0 ? 0.0 : stats::uniform(g, lo[i], hi[i]);
    model.forward_kinematics(q, base_T_link);
    model.joint_frames(q, base_T_joint, axes);
    for (std::size_t i = 0; i < 6; ++i) {
      const Eigen::Vector3d p0 = base_T_joint[i].translation();
      const Eigen::Vector3d a = axes[i].normalized();
      const int child = model.active_joint(i).child_link;
      for (std::size_t j = 0; j < links.size(); ++j) {
        const int lj = static_cast<int>(j);
        if (lj != child && !model.is_ancestor(child, lj)) continue;
        for (const auto& shape : links[j].collision) {
          const Eigen::Vector3d c = base_T_link[j] * shape.pose.translation() - p0;
          const double d = (c - a * a.dot(c)).norm() + shape::bounding_radius(shape.geometry);
          arms[i] = std::max(arms[i], d);
        }
      }
    }
  }
  for (double& r : arms) r *= 1.05;
  return arms;
}

// Checks a motion at states no more than `step` metres of robot displacement apart (file comment
// of planning_context.hpp), through PlanningContext::motion_valid() and motion_valid_prefix().
class WorkspaceMotionValidator : public ompl::base::MotionValidator {
 public:
  WorkspaceMotionValidator(const ompl::base::SpaceInformationPtr& si, PlanningContext* context)
      : ompl::base::MotionValidator(si), context_(context) {}

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override {
    const bool ok = context_->motion_valid(PlanningContext::from_state(s1), PlanningContext::from_state(s2));
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override {
    const robot::Joints6 a = PlanningContext::from_state(s1), b = PlanningContext::from_state(s2);
    const std::size_t n = context_->motion_segments(a, b);
    const std::size_t k = context_->motion_valid_prefix(a, b);
    if (k == n) {
      ++valid_;
      return true;
    }
    const double t_ok = static_cast<double>(k) / static_cast<double>(n);
    if (last_valid.first != nullptr) PlanningContext::to_state(a + (b - a) * t_ok, last_valid.first);
    last_valid.second = t_ok;
    ++invalid_;
    return false;
  }

 private:
  PlanningContext* context_;
};

// States per span of motion_valid_spans(): the joint box of a span of 8 states (± 4 steps) is
// cleared in 74–80 % of the planner's spans in env1, env4 and env5; spans of 5–12 states plan those
// scenes about equally fast, spans of 3 5–15 % slower (docs/benchmarks.md).
constexpr std::size_t kSpan = 8;

// Most segments motion_segments() returns (2^53, exactly a double): only a motion to or from a state
// far outside the limits (or a motion_step far below a nanometre) asks for more.
constexpr double kMaxSegments = 9007199254740992.0;

// The interior steps 1..n−1 of a motion of n segments, midpoints first (breadth-first halving).
void bisection_order(std::size_t n, std::vector<std::size_t>& out) {
  out.clear();
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, n}};
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const auto [lo, hi] = spans[i];
    if (hi - lo < 2) continue;
    const std::size_t mid = lo + (hi - lo) / 2;
    out.push_back(mid);
    spans.emplace_back(lo, mid);
    spans.emplace_back(mid, hi);
  }
}

bool within(const robot::Joints6& q, const robot::Joints6& lo, const robot::Joints6& hi) {
  for (int i = 0; i < 6; ++i) {
    if (!(q[i] >= lo[i] && q[i] <= hi[i])) return false;
  }
  return true;
}

}  // namespace

std::size_t PlanningContext::motion_segments(const robot::Joints6& a, const robot::Joints6& b) const {
  double d = 0.0;
  for (int i = 0; i < 6; ++i) d += lever_arms_[static_cast<std::size_t>(i)] * std::fabs(b[i] - a[i]);
  if (!(options_.motion_step > 0.0)) return 1;
  const double n = std::ceil(d / options_.motion_step);
  if (!(n >= 1.0)) return 1;  // no motion, or NaN
  // A count beyond size_t (an end far outside the limits) was an undefined cast (it gave 0).
  return n < kMaxSegments ? static_cast<std::size_t>(n) : static_cast<std::size_t>(kMaxSegments);
}

PlanningContext::PlanningContext(const scene::Scene& scene, const ContextOptions& options)
    : scene_(&scene), options_(options), kinematics_(make_kinematics(scene)) {
  check_arg(scene.object.has_value(), "garrt::planning::PlanningContext", scene.source.string(),
            ": the scene has no object to grasp");
  check_arg(std::isfinite(options.motion_step), "garrt::planning::PlanningContext", "motion_step must be finite");
  check_arg(std::isfinite(options.resolution_deg) && options.resolution_deg > 0.0,
            "garrt::planning::PlanningContext", "resolution_deg must be > 0, got ", options.resolution_deg);
  check_arg(std::isfinite(options.padding) && options.padding >= 0.0, "garrt::planning::PlanningContext",
            "padding must be >= 0, got ", options.padding);
  exact_world_ = std::make_unique<scene::CollisionWorld>(scene);
  if (options.padding > 0.0) {
    scene::Scene padded = scene;
    padded.collision.padding += options.padding;
    world_ = std::make_unique<scene::CollisionWorld>(padded);
  } else {
    world_ = std::make_unique<scene::CollisionWorld>(scene);
  }
  if (options.broad_phase) broad_ = std::make_unique<scene::SphereChecker>(*world_);
  for (std::size_t e = 0; e < world_->environment_names().size(); ++e) {
    for (const auto& s : world_->environment_shapes(e)) env_mesh_.push_back(std::holds_alternative<shape::TriangleMesh>(s.geometry));
  }
  base_T_object_ = scene.world_T_base.inverse() * scene.object->world_T_object;
  object_T_base_ = base_T_object_.inverse();
  const Eigen::VectorXd lo = scene.robot.lower_limits(), hi = scene.robot.upper_limits();
  lower_ = lo;
  upper_ = hi;

  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(6);
  ompl::base::RealVectorBounds bounds(6);
  for (int i = 0; i < 6; ++i) {
    bounds.setLow(static_cast<unsigned>(i), lower_[i]);
    bounds.setHigh(static_cast<unsigned>(i), upper_[i]);
  }
  space->setBounds(bounds);
  si_ = std::make_shared<ompl::base::SpaceInformation>(space);
  si_->setStateValidityChecker(std::make_shared<ContextValidityChecker>(si_, this));
  lever_arms_ = compute_lever_arms(scene.robot, lower_, upper_);
  if (options.motion_step > 0.0) {
    si_->setMotionValidator(std::make_shared<WorkspaceMotionValidator>(si_, this));
  } else {
    si_->setMotionValidator(std::make_shared<ompl::base::DiscreteMotionValidator>(si_));
  }
  // OMPL takes the step as a fraction of the joint space's extent, in (0, 1).
  const double fraction = options.resolution_deg * kPi / 180.0 / space->getMaximumExtent();
  check_arg(fraction > 1e-15 && fraction < 1.0 - 1e-15, "garrt::planning::PlanningContext", "resolution_deg ",
            options.resolution_deg, " is not below the joint space's extent, ", space->getMaximumExtent() * 180.0 / kPi,
            " deg");
  si_->setStateValidityCheckingResolution(fraction);
  si_->setup();
}

PlanningContext::~PlanningContext() = default;

bool PlanningContext::past_deadline() {
  if (!has_deadline_) return false;
  if (deadline_hit_) return true;
  if ((deadline_tick_++ & 15u) != 0) return false;
  deadline_hit_ = std::chrono::steady_clock::now() >= deadline_ || cancelled();
  return deadline_hit_;
}

bool PlanningContext::is_valid(const robot::Joints6& q) {
  if (!within(q, lower_, upper_) || past_deadline()) return false;
  ++states_checked_;
  // One state: FCL directly. The broad phase runs its kernels over a whole batch of lanes, so alone
  // it costs more than FCL (docs/benchmarks.md); it pays in motion_valid()'s batches.
  return !world_->in_collision(q);
}

bool PlanningContext::lane_valid(scene::BroadVerdict v, std::size_t lane, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (v == scene::BroadVerdict::kCollision || !within(q, lower_, upper_)) return false;
  return v == scene::BroadVerdict::kFree || !scene::fcl_undecided(*broad_, *world_, lane, q);
}

bool PlanningContext::tool_in_collision(const robot::Joints6& q) {
  check_arg(q.allFinite(), "garrt::planning::PlanningContext::tool_in_collision", "q must be finite, got [",
            q.transpose(), "]");
  if (!broad_) return false;
  ++states_checked_;
  const scene::BroadVerdict v = broad_->classify_rigid_with(q, scene_->robot.tip_link());
  if (v != scene::BroadVerdict::kUnknown) return v == scene::BroadVerdict::kCollision;
  // FCL on the undecided pairs with primitives only: a tool near the object's mesh is usually
  // free of it, and FCL on a mesh costs more than checking the solutions in a batch does.
  std::size_t n = 0;
  const scene::ShapePair* pairs = broad_->undecided_pairs(0, n);
  std::array<scene::ShapePair, scene::SphereChecker::kMaxUndecided> cheap{};
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!env_mesh_[pairs[i].other]) cheap[m++] = pairs[i];
  }
  return m > 0 && world_->pairs_in_collision(q, cheap.data(), m);
}

std::size_t PlanningContext::valid_states(const robot::Joints6* qs, std::size_t n, bool* ok) {
  constexpr std::size_t kB = scene::SphereChecker::kBatch;
  std::size_t valid = 0;
  if (!broad_ || n < 2) {
    for (std::size_t i = 0; i < n; ++i) valid += (ok[i] = is_valid(qs[i])) ? 1 : 0;
    return valid;
  }
  Eigen::Matrix<double, 6, static_cast<int>(kB)> batch;
  std::array<scene::BroadVerdict, kB> verdict{};
  for (std::size_t first = 0; first < n; first += kB) {
    const std::size_t m = std::min(kB, n - first);
    if (past_deadline()) {
      std::fill(ok + first, ok + n, false);
      return valid;
    }
    for (std::size_t j = 0; j < m; ++j) batch.col(static_cast<Eigen::Index>(j)) = qs[first + j];
    if (!batch.leftCols(static_cast<Eigen::Index>(m)).allFinite()) {  // is_valid() answers for those
      for (std::size_t j = 0; j < m; ++j) valid += (ok[first + j] = is_valid(qs[first + j])) ? 1 : 0;
      continue;
    }
    states_checked_ += m;
    broad_->classify(batch.leftCols(static_cast<Eigen::Index>(m)), verdict.data());
    for (std::size_t j = 0; j < m; ++j) {
      ok[first + j] = lane_valid(verdict[j], j, qs[first + j]);
      valid += ok[first + j] ? 1 : 0;
    }
  }
  return valid;
}

std::size_t PlanningContext::first_invalid(const Eigen::Ref<const Eigen::MatrixXd>& batch, bool in_order) {
  const std::size_t m = static_cast<std::size_t>(batch.cols());
  std::array<scene::BroadVerdict, scene::SphereChecker::kBatch> verdict{};
  states_checked_ += m;
  broad_->classify(batch, verdict.data());
  for (std::size_t j = 0; j < m && !in_order; ++j) {
    if (verdict[j] == scene::BroadVerdict::kCollision) return j;
  }
  for (std::size_t j = 0; j < m; ++j) {
    if (!lane_valid(verdict[j], j, batch.col(static_cast<Eigen::Index>(j)))) return j;
  }
  return m;
}

bool PlanningContext::motion_valid(const robot::Joints6& a, const robot::Joints6& b) {
  if (!a.allFinite() || !b.allFinite()) return false;  // no state of it is finite
  const std::size_t n = motion_segments(a, b);
  if (!broad_) {
    for (std::size_t k = 0; k < n; ++k) {  // the end first, then in order from a
      if (!is_valid(k == 0 ? b : robot::Joints6(a + (b - a) * (static_cast<double>(k) / static_cast<double>(n))))) return false;
    }
    return true;
  }
  if (!within(b, lower_, upper_)) return false;
  // Spans or bisection order up to 2^14 of them; beyond (a motion step far below the robot's size),
  // the states in order after the end one, so that the scratch stays small.
  constexpr std::size_t kMaxOrdered = std::size_t{1} << 14;
  if (n <= kMaxOrdered * kSpan && within(a, lower_, upper_)) return motion_valid_spans(a, b, n);
  const bool ordered = n <= kMaxOrdered;
  if (ordered) {
    bisection_order(n, order_);
    order_.insert(order_.begin(), n);  // the end state in the first batch
  }
  const std::size_t total = ordered ? order_.size() : n;
  auto step = [&](std::size_t i) { return ordered ? order_[i] : (i == 0 ? n : i); };
  constexpr std::size_t kB = scene::SphereChecker::kBatch;
  Eigen::Matrix<double, 6, Eigen::Dynamic> batch(6, static_cast<Eigen::Index>(kB));
  for (std::size_t first = 0; first < total; first += kB) {
    if (past_deadline()) return false;
    const std::size_t m = std::min(kB, total - first);
    for (std::size_t j = 0; j < m; ++j) {
      batch.col(static_cast<Eigen::Index>(j)) = a + (b - a) * (static_cast<double>(step(first + j)) / static_cast<double>(n));
    }
    if (first_invalid(batch.leftCols(static_cast<Eigen::Index>(m)), false) < m) return false;
  }
  return true;
}

// The states 1..n of a motion (state k at a + (b − a)·k/n), the end state first, then the others in
// spans of up to kSpan consecutive states in bisection order: one broad test of the joint box
// around a span's middle state that holds the whole span, and only where that box is not cleared
// the span's states one by one (FCL on their undecided pairs). A free box holds only free states,
// so the answer is that of checking every state.
bool PlanningContext::motion_valid_spans(const robot::Joints6& a, const robot::Joints6& b, std::size_t n) {
  constexpr std::size_t kB = scene::SphereChecker::kBatch;
  const robot::Joints6 d = b - a, step = d.cwiseAbs() / static_cast<double>(n);
  spans_.clear();
  spans_.push_back({n, n});
  const std::size_t count = (n - 1 + kSpan - 1) / kSpan;  // spans over the states 1..n−1
  bisection_order(count + 1, order_);
  for (const std::size_t i : order_) {
    const std::size_t lo = 1 + (i - 1) * kSpan;
    spans_.push_back({lo, std::min(lo + kSpan - 1, n - 1)});
  }
  Eigen::Matrix<double, 6, static_cast<int>(kB)> batch, half;
  std::array<scene::BroadVerdict, kB> verdict{};
  for (std::size_t head = 0; head < spans_.size();) {
    if (past_deadline()) return false;
    const std::size_t m = std::min(kB, spans_.size() - head);
    for (std::size_t j = 0; j < m; ++j) {
      const auto [lo, hi] = spans_[head + j];
      const std::size_t mid = lo + (hi - lo) / 2;
      batch.col(static_cast<Eigen::Index>(j)) = a + d * (static_cast<double>(mid) / static_cast<double>(n));
      half.col(static_cast<Eigen::Index>(j)) = step * static_cast<double>(std::max(mid - lo, hi - mid));
    }
    const auto cols = static_cast<Eigen::Index>(m);
    states_checked_ += m;
    broad_->classify(batch.leftCols(cols), half.leftCols(cols), verdict.data());
    for (std::size_t j = 0; j < m; ++j) {
      if (verdict[j] == scene::BroadVerdict::kCollision) return false;  // the middle state collides
    }
    for (std::size_t j = 0; j < m; ++j) {
      const auto [lo, hi] = spans_[head + j];
      if (verdict[j] == scene::BroadVerdict::kFree) continue;
      if (lo == hi) {
        if (scene::fcl_undecided(*broad_, *world_, j, batch.col(static_cast<Eigen::Index>(j)))) return false;
        continue;
      }
      for (std::size_t k = lo; k <= hi; ++k) spans_.push_back({k, k});
    }
    head += m;
  }
  return true;
}

std::size_t PlanningContext::motion_valid_prefix(const robot::Joints6& a, const robot::Joints6& b) {
  if (!a.allFinite() || !b.allFinite()) return 0;  // no state of it is finite
  const std::size_t n = motion_segments(a, b);
  for (std::size_t k = 1; k <= n && !broad_; ++k) {
    if (!is_valid(a + (b - a) * (static_cast<double>(k) / static_cast<double>(n)))) return k - 1;
  }
  if (!broad_) return n;
  constexpr std::size_t kB = scene::SphereChecker::kBatch;
  Eigen::Matrix<double, 6, Eigen::Dynamic> batch(6, static_cast<Eigen::Index>(kB));
  for (std::size_t first = 1; first <= n; first += kB) {
    if (past_deadline()) return first - 1;
    const std::size_t m = std::min(kB, n + 1 - first);
    for (std::size_t j = 0; j < m; ++j) {
      batch.col(static_cast<Eigen::Index>(j)) = a + (b - a) * (static_cast<double>(first + j) / static_cast<double>(n));
    }
    const std::size_t bad = first_invalid(batch.leftCols(static_cast<Eigen::Index>(m)), true);
    if (bad < m) return first + bad - 1;
  }
  return n;
}

bool PlanningContext::is_valid_exact(const robot::Joints6& q) {
  if (!within(q, lower_, upper_)) return false;
  return !exact_world_->in_collision(q);
}

std::size_t PlanningContext::solve_ik(const Eigen::Isometry3d& object_T_tcp, robot::IkSolutions& out) const {
  robot::IkSolutions raw;
  kinematics_.solve(base_T_object_ * object_T_tcp, raw);
  out.clear();
  for (const auto& q : raw) {
    // OPW accepts solutions 1e-12 rad outside the limits; OMPL's bounds are exact. (Numerical
    // solutions are clamped already; continuous joints report (−π, π], inside ±π.)
    out.push_back(q.cwiseMax(lower_).cwiseMin(upper_));
  }
  return out.size();
}

Eigen::Isometry3d PlanningContext::object_T_tcp(const robot::Joints6& q) const {
  return object_T_base_ * kinematics_.forward(q);
}

void PlanningContext::to_state(const robot::Joints6& q, ompl::base::State* state) {
  auto* s = state->as<ompl::base::RealVectorStateSpace::StateType>();
  for (int i = 0; i < 6; ++i) s->values[i] = q[i];
}

robot::Joints6 PlanningContext::from_state(const ompl::base::State* state) {
  const auto* s = state->as<ompl::base::RealVectorStateSpace::StateType>();
  robot::Joints6 q;
  for (int i = 0; i < 6; ++i) q[i] = s->values[i];
  return q;
}

}  // namespace garrt::planning
