#include "garrt/planning/ga_rrt.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include "garrt/error.hpp"
#include "garrt/planning/density_goal_region.hpp"

namespace garrt::planning {

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kExactSolution: return "exact_solution";
    case PlanStatus::kNoGoal: return "no_goal";
    case PlanStatus::kIterationLimit: return "iteration_limit";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kInvalidPath: return "invalid_path";
  }
  return "unknown";
}

namespace {

// The text of a count parameter: decimal digits only. OMPL reads a std::size_t parameter with
// std::stoul, which takes "-5" for 2^64 − 5; an InvalidArgument makes setParam() answer false.
std::size_t parse_count(const std::string& text, const char* name) {
  std::size_t n = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, n);
  check_arg(!text.empty() && r.ec == std::errc() && r.ptr == end, "garrt::planning::GaRrt", name,
            ": not a count: '", text, "'");
  return n;
}

}  // namespace

ompl::base::PlannerStatus to_ompl_status(PlanStatus status) {
  using S = ompl::base::PlannerStatus;
  switch (status) {
    case PlanStatus::kExactSolution: return S::EXACT_SOLUTION;
    case PlanStatus::kNoGoal: return S::INVALID_GOAL;
    case PlanStatus::kIterationLimit: return S::TIMEOUT;
    case PlanStatus::kTimeout: return S::TIMEOUT;
    case PlanStatus::kInvalidStart: return S::INVALID_START;
    case PlanStatus::kInvalidPath: return S::APPROXIMATE_SOLUTION;
  }
  return S::UNKNOWN;
}

// A tree (a forest for the goal side): configurations, parent indices (−1 at a root), and a linear
// nearest-neighbour search over contiguous storage — exact, deterministic (ties: lowest index),
// and faster than a metric tree for the few thousand nodes a run grows.
struct GaRrt::Tree {
  std::vector<robot::Joints6> q;
  std::vector<int> parent;
  std::size_t roots = 0;

  void clear() {
    q.clear();
    parent.clear();
    roots = 0;
  }
  std::size_t add(const robot::Joints6& x, int p) {
    q.push_back(x);
    parent.push_back(p);
    if (p < 0) ++roots;
    return q.size() - 1;
  }
  std::size_t nearest(const robot::Joints6& x) const {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double d = (q[i] - x).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    return best;
  }
  // Vertices from node i up to its root.
  void chain(std::size_t i, std::vector<robot::Joints6>& out) const {
    for (int k = static_cast<int>(i); k >= 0; k = parent[static_cast<std::size_t>(k)]) {
      out.push_back(q[static_cast<std::size_t>(k)]);
    }
  }
};

GaRrt::GaRrt(const ompl::base::SpaceInformationPtr& si, const GaRrtOptions& options, std::uint64_t seed)
    : ompl::base::Planner(si, "GA-RRT"),
      seed_(seed),
      engine_(stats::make_engine(seed, 0)),
      start_(std::make_unique<Tree>()),
      goal_(std::make_unique<Tree>()) {
  set_options(options);
  specs_.approximateSolutions = false;
  specs_.directed = true;
  specs_.recognizedGoal = ompl::base::GOAL_SAMPLEABLE_REGION;
  check_arg(si->getStateDimension() == 6, "garrt::planning::GaRrt", "the state space must have 6 dimensions");
  const auto* space = si->getStateSpace()->as<ompl::base::RealVectorStateSpace>();
  const auto& b = space->getBounds();
  for (int i = 0; i < 6; ++i) {
    lower_[i] = b.low[static_cast<std::size_t>(i)];
    upper_[i] = b.high[static_cast<std::size_t>(i)];
  }
  scratch_a_ = si_->allocState();
  scratch_b_ = si_->allocState();
  declareParam<double>("range", this, &GaRrt::setRange, &GaRrt::getRange, "0.:1.:10000.");
  declareParam<double>("p_sample", this, &GaRrt::setPSample, &GaRrt::getPSample, "0.:.05:1.");
  params_.declareParam<std::string>(
      "max_iterations", [this](const std::string& text) { setMaxIterations(parse_count(text, "max_iterations")); },
      [this] { return std::to_string(getMaxIterations()); });
  params_["max_iterations"].setRangeSuggestion("1:1000:1000000");
  declareParam<bool>("connect_new_goals", this, &GaRrt::setConnectNewGoals, &GaRrt::getConnectNewGoals, "0,1");
}

GaRrt::~GaRrt() {
  si_->freeState(scratch_a_);
  si_->freeState(scratch_b_);
}

void GaRrt::set_options(const GaRrtOptions& options) {
  check_arg(options.p_sample >= 0.0 && options.p_sample <= 1.0, "garrt::planning::GaRrt",
            "p_sample must be in [0, 1], got ", options.p_sample);
  check_arg(options.max_iterations > 0, "garrt::planning::GaRrt", "max_iterations must be > 0");
  check_arg(std::isfinite(options.range), "garrt::planning::GaRrt", "range must be finite");
  options_ = options;
  if (setup_) range_ = options_.range > 0.0 ? options_.range : 0.2 * si_->getMaximumExtent();
}

template <class T>
void GaRrt::set_option(T GaRrtOptions::*field, T value) {
  GaRrtOptions o = options_;
  o.*field = value;
  set_options(o);
}

void GaRrt::setRange(double range) { set_option(&GaRrtOptions::range, range); }
void GaRrt::setPSample(double p_sample) { set_option(&GaRrtOptions::p_sample, p_sample); }
void GaRrt::setMaxIterations(std::size_t max_iterations) { set_option(&GaRrtOptions::max_iterations, max_iterations); }
void GaRrt::setConnectNewGoals(bool connect) { set_option(&GaRrtOptions::connect_new_goals, connect); }

void GaRrt::set_seed(std::uint64_t seed) {
  seed_ = seed;
  engine_ = stats::make_engine(seed, 0);
}

void GaRrt::setup() {
  ompl::base::Planner::setup();
  range_ = options_.range > 0.0 ? options_.range : 0.2 * si_->getMaximumExtent();
}

void GaRrt::clear() {
  ompl::base::Planner::clear();
  start_->clear();
  goal_->clear();
  solution_.clear();
  iterations_ = 0;
  draws_ = {};
}

std::size_t GaRrt::goal_roots() const { return goal_->roots; }
std::size_t GaRrt::start_tree_size() const { return start_->q.size(); }
std::size_t GaRrt::goal_tree_size() const { return goal_->q.size(); }

GaRrt::Grow GaRrt::extend(Tree& tree, const robot::Joints6& target, std::size_t& added) {
  const std::size_t near = tree.nearest(target);
  const robot::Joints6& q_near = tree.q[near];
  const double d = (target - q_near).norm();
  if (d == 0.0) {
    added = near;
    return Grow::kReached;
  }
  const bool reach = d <= range_;
  const robot::Joints6 q_new = reach ? target : robot::Joints6(q_near + (target - q_near) * (range_ / d));
  PlanningContext::to_state(q_near, scratch_a_);
  PlanningContext::to_state(q_new, scratch_b_);
  if (!si_->checkMotion(scratch_a_, scratch_b_)) return Grow::kTrapped;
  added = tree.add(q_new, static_cast<int>(near));
  return reach ? Grow::kReached : Grow::kAdvanced;
}

GaRrt::Grow GaRrt::connect(Tree& tree, const robot::Joints6& target, std::size_t& added) {
  Grow g = Grow::kAdvanced;
  while (g == Grow::kAdvanced) g = extend(tree, target, added);
  return g;
}

std::size_t GaRrt::draw_goals(std::vector<robot::Joints6>& out) {
  const auto* goal = pdef_->getGoal().get();
  if (const auto* region = dynamic_cast<const DensityGoalRegion*>(goal)) {
    GoalSampler& sampler = region->sampler();
    const GoalDrawCounts before = sampler.counts();
    const std::size_t n = sampler.draw(engine_, out);
    const GoalDrawCounts& after = sampler.counts();
    draws_.drawn += after.drawn - before.drawn;
    draws_.ik_solved += after.ik_solved - before.ik_solved;
    draws_.valid += after.valid - before.valid;
    draws_.configurations += n;
    return n;
  }
  const auto* sampleable = static_cast<const ompl::base::GoalSampleableRegion*>(goal);
  sampleable->sampleGoal(scratch_a_);
  ++draws_.drawn;
  if (!si_->satisfiesBounds(scratch_a_)) return 0;
  ++draws_.ik_solved;
  if (!si_->isValid(scratch_a_)) return 0;
  ++draws_.valid;
  ++draws_.configurations;
  out.push_back(PlanningContext::from_state(scratch_a_));
  return 1;
}

std::optional<GaRrt::Junction> GaRrt::goal_step(std::vector<robot::Joints6>& new_goals) {
  new_goals.clear();
  draw_goals(new_goals);
  const std::size_t first = goal_->q.size();
  for (const auto& q : new_goals) goal_->add(q, -1);
  if (!options_.connect_new_goals) return std::nullopt;
  for (std::size_t r = first; r < goal_->q.size(); ++r) {
    std::size_t added = 0;
    if (connect(*start_, goal_->q[r], added) == Grow::kReached) return Junction{added, static_cast<int>(r)};
  }
  return std::nullopt;
}

std::optional<GaRrt::Junction> GaRrt::tree_step(bool a_is_start) {
  Tree& a = a_is_start ? *start_ : *goal_;
  Tree& b = a_is_start ? *goal_ : *start_;
  robot::Joints6 q_rand;
  for (int i = 0; i < 6; ++i) q_rand[i] = stats::uniform(engine_, lower_[i], upper_[i]);
  std::size_t ia = 0;
  if (extend(a, q_rand, ia) == Grow::kTrapped) return std::nullopt;
  const robot::Joints6 q_new = a.q[ia];
  std::size_t ib = 0;
  if (connect(b, q_new, ib) != Grow::kReached) return std::nullopt;
  return Junction{a_is_start ? ia : ib, static_cast<int>(a_is_start ? ib : ia)};
}

void GaRrt::publish_solution(const Junction& j) {
  // start root → start_node, then the goal node's parent → its goal root.
  std::vector<robot::Joints6> head;
  start_->chain(j.start_node, head);
  solution_.assign(head.rbegin(), head.rend());
  const int after = j.goal_node >= 0 ? goal_->parent[static_cast<std::size_t>(j.goal_node)] : -1;
  if (after >= 0) goal_->chain(static_cast<std::size_t>(after), solution_);
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  for (const auto& q : solution_) {
    PlanningContext::to_state(q, scratch_a_);
    path->append(scratch_a_);
  }
  pdef_->addSolutionPath(path, false, 0.0, getName());
}

ompl::base::PlannerStatus GaRrt::solve(const ompl::base::PlannerTerminationCondition& ptc) {
  checkValidity();
  start_->clear();
  goal_->clear();
  solution_.clear();
  iterations_ = 0;
  draws_ = {};
  const auto* goal = pdef_->getGoal().get();
  if (dynamic_cast<const ompl::base::GoalSampleableRegion*>(goal) == nullptr) {
    OMPL_ERROR("%s: the goal must be a GoalSampleableRegion", getName().c_str());
    return ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  // The problem's start states from the first: a solve() before this one consumed them.
  pis_.restart();
  while (const ompl::base::State* st = pis_.nextStart()) start_->add(PlanningContext::from_state(st), -1);
  if (start_->q.empty()) {
    // Past the time limit every validity check answers "invalid" (PlanningContext's deadline).
    status_ = ptc ? PlanStatus::kTimeout : PlanStatus::kInvalidStart;
    return to_ompl_status(status_);
  }
  std::vector<robot::Joints6> new_goals;
  bool a_is_start = true;
  std::optional<Junction> junction;
  while (!junction) {
    if (ptc) {
      status_ = PlanStatus::kTimeout;
      return to_ompl_status(status_);
    }
    if (iterations_ >= options_.max_iterations) {
      status_ = goal_->roots == 0 ? PlanStatus::kNoGoal : PlanStatus::kIterationLimit;
      return to_ompl_status(status_);
    }
    ++iterations_;
    if (goal_->roots == 0 || stats::uniform01(engine_) < options_.p_sample) {
      junction = goal_step(new_goals);
    } else {
      junction = tree_step(a_is_start);
      a_is_start = !a_is_start;
    }
  }
  status_ = PlanStatus::kExactSolution;
  publish_solution(*junction);
  return ompl::base::PlannerStatus::EXACT_SOLUTION;
}

void GaRrt::getPlannerData(ompl::base::PlannerData& data) const {
  ompl::base::Planner::getPlannerData(data);
  // The vertices point at temporary states; decoupleFromPlanner() makes the data own copies.
  std::vector<ompl::base::State*> states;
  auto add_tree = [&](const Tree& t, bool is_start) {
    std::vector<unsigned int> ids(t.q.size());
    for (std::size_t i = 0; i < t.q.size(); ++i) {
      ompl::base::State* s = si_->allocState();
      states.push_back(s);
      PlanningContext::to_state(t.q[i], s);
      const ompl::base::PlannerDataVertex v(s, is_start ? 1 : 2);
      if (t.parent[i] >= 0) {
        ids[i] = data.addVertex(v);
      } else {
        ids[i] = is_start ? data.addStartVertex(v) : data.addGoalVertex(v);
      }
    }
    for (std::size_t i = 0; i < t.q.size(); ++i) {
      if (t.parent[i] < 0) continue;
      const unsigned int p = ids[static_cast<std::size_t>(t.parent[i])];
      if (is_start) {
        data.addEdge(p, ids[i]);
      } else {
        data.addEdge(ids[i], p);
      }
    }
  };
  add_tree(*start_, true);
  add_tree(*goal_, false);
  data.decoupleFromPlanner();
  for (auto* s : states) si_->freeState(s);
}

}  // namespace garrt::planning
