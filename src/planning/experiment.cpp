#include "garrt/planning/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <thread>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/grasp/grade_lookup.hpp"
#include "garrt/grasp/grasp_quality.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/planning/build_info.hpp"
#include "garrt/planning/density_goal_region.hpp"
#include "garrt/planning/gr_rrt_goals.hpp"
#include "garrt/planning/smoothing.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::string_view to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kGaRrt: return "ga-rrt";
    case PlannerKind::kRrtConnectBest: return "rrtconnect-best";
    case PlannerKind::kGrRrt: return "gr-rrt";
    case PlannerKind::kRrtConnectDensity: return "rrtconnect-density";
  }
  return "unknown";
}

PlannerKind planner_kind_from_string(std::string_view text) {
  for (PlannerKind k : {PlannerKind::kGaRrt, PlannerKind::kRrtConnectBest, PlannerKind::kGrRrt,
                        PlannerKind::kRrtConnectDensity}) {
    if (text == to_string(k)) return k;
  }
  throw InvalidArgument("unknown planner '" + std::string(text) +
                        "' (expected ga-rrt, rrtconnect-best, gr-rrt or rrtconnect-density)");
}

namespace {


std::uint64_t run_seed(std::uint64_t seed, int run) {
  auto e = stats::make_engine(seed, static_cast<std::uint64_t>(run));
  return e();
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  auto e = stats::make_engine(seed, stream);
  return e();
}

std::uint_fast32_t seed32(std::uint64_t s) {
  const auto v = static_cast<std::uint_fast32_t>((s ^ (s >> 32)) & 0xffffffffULL);
  return v == 0 ? 1 : v;
}

// OMPL's RRTConnect with its RNG seeded by the run.
class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed32(seed));
  }
};

// A uniform joint-space sampler seeded by the run, counting its draws (= RRTConnect iterations).
class CountingSampler : public ob::RealVectorStateSampler {
 public:
  CountingSampler(const ob::StateSpace* space, std::uint64_t seed, std::size_t* count)
      : ob::RealVectorStateSampler(space), count_(count) {
    rng_.setLocalSeed(seed32(seed));
  }
  void sampleUniform(ob::State* state) override {
    ++*count_;
    ob::RealVectorStateSampler::sampleUniform(state);
  }

 private:
  std::size_t* count_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool needs_density(PlannerKind k) { return k == PlannerKind::kGaRrt || k == PlannerKind::kRrtConnectDensity; }
bool needs_map(PlannerKind k) { return k == PlannerKind::kRrtConnectBest || k == PlannerKind::kGrRrt; }

// Read-only preparations shared by the workers.
struct Prepared {
  std::optional<density::Mixture> mixture;
  std::optional<Eigen::Isometry3d> best_grasp;
  GoalDrawCounts best_counts;
  nlohmann::json best_json;
  std::optional<GrRrtGoals> gr;
  std::optional<grasp::GradeLookup> lookup;
  std::optional<grasp::GraspQuality> quality;
  GoalSamplerOptions sampler_options;
  double map_scale = 0.01;
};

// Goal screening: a draw that `grade` scores below min_grade for both jaw orders is drawn again, at
// most 1000 times (then the last draw is kept).
PoseSource screened(PoseSource source, double min_grade, std::function<double(const Eigen::Isometry3d&)> grade) {
  return [source = std::move(source), min_grade, grade = std::move(grade)](stats::Engine& g) {
    Eigen::Isometry3d pose = source(g);
    for (int k = 0; k < 1000; ++k) {
      if (grade(pose) >= min_grade || grade(rolled_180(pose)) >= min_grade) break;
      pose = source(g);
    }
    return pose;
  };
}

// One thread's planning state.
struct Worker {
  Worker(const scene::Scene& scene, const Prepared& p, const ExperimentOptions& o)
      : context(scene, ContextOptions{o.resolution_deg, o.motion_step_m, o.padding_m}) {
    if (p.mixture) {
      const double sigma = o.truncation_sigma, mass = o.orientation_mass;
      PoseSource source = density_pose_source(*p.mixture, sigma, mass);
      if (o.goal_min_map_grade > 0.0 && p.lookup) {
        const grasp::GradeLookup* lookup = &*p.lookup;
        const double scale = p.map_scale;
        source = screened(std::move(source), o.goal_min_map_grade, [lookup, scale](const Eigen::Isometry3d& pose) {
          return lookup->nearest(from_metres(pose, scale)).quality;
        });
      }
      if (o.goal_min_measure_grade > 0.0 && p.quality) {
        const grasp::GraspQuality* quality = &*p.quality;
        source = screened(std::move(source), o.goal_min_measure_grade,
                          [quality](const Eigen::Isometry3d& pose) { return quality->quality(pose); });
      }
      density_goal = std::make_shared<DensityGoalRegion>(context, source, density_pose_test(*p.mixture, sigma, mass),
                                                         p.sampler_options);
    }
    if (p.gr) {
      gr_goal = std::make_shared<DensityGoalRegion>(
          context, p.gr->source, [](const Eigen::Isometry3d&, double* d) {
            if (d) *d = std::numeric_limits<double>::infinity();
            return false;
          },
          p.sampler_options);
    }
    if (p.best_grasp) {
      GoalSampler sampler(context, fixed_pose_source(*p.best_grasp), p.sampler_options);
      sampler.configurations_of(*p.best_grasp, best_configs);
    }
  }
  PlanningContext context;
  std::shared_ptr<DensityGoalRegion> density_goal, gr_goal;
  std::vector<robot::Joints6> best_configs;
};

void grade_run(RunResult& res, const Prepared& p, double map_scale, double success_grade) {
  const Eigen::Isometry3d& pose = *res.object_T_tcp;
  if (p.lookup) {
    const double a = p.lookup->nearest(from_metres(pose, map_scale)).quality;
    const double b = p.lookup->nearest(from_metres(rolled_180(pose), map_scale)).quality;
    res.grade_map = std::max(a, b);
  }
  if (p.quality) {
    const grasp::GraspGrade g = p.quality->grade(pose);
    res.grade_measure = g.quality;
    res.grasp_type = std::string(grasp::to_string(g.type));
  }
  const std::optional<double>& by = p.lookup ? res.grade_map : res.grade_measure;
  res.grasp_success = by.has_value() && *by >= success_grade;
}

RunResult run_one(Worker& w, const Prepared& p, PlannerKind kind, int r, const scene::Scene& scene,
                  const ExperimentOptions& o, double map_scale) {
  RunResult res;
  res.run = r;
  res.seed = run_seed(o.seed, r);
  const std::uint64_t planner_seed = stream_seed(res.seed, 1);
  const std::uint64_t goal_seed = stream_seed(res.seed, 2);
  const std::uint64_t smoothing_seed = stream_seed(res.seed, 3);
  const ob::SpaceInformationPtr& si = w.context.space_information();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<> start(si->getStateSpace());
    PlanningContext::to_state(scene.start, start.get());
    pdef->addStartState(start);
  }
  const std::size_t checks0 = w.context.collision_checks();
  std::vector<robot::Joints6> raw;
  const auto t0 = std::chrono::steady_clock::now();

  if (kind == PlannerKind::kGaRrt || kind == PlannerKind::kGrRrt) {
    const auto& region = kind == PlannerKind::kGaRrt ? w.density_goal : w.gr_goal;
    region->set_seed(goal_seed);
    region->sampler().reset_counts();
    pdef->setGoal(region);
    GaRrtOptions go;
    go.p_sample = o.p_sample;
    go.max_iterations = o.max_iterations;
    go.range = o.range;
    GaRrt planner(si, go, planner_seed);
    planner.setProblemDefinition(pdef);
    planner.setup();
    planner.solve(ob::timedPlannerTerminationCondition(o.time_limit_s));
    res.time_s = seconds_since(t0);
    res.status = planner.status();
    res.iterations = planner.iterations();
    res.goal_draws = planner.goal_draws();
    raw = planner.solution();
  } else {
    std::size_t samples = 0;
    const ob::StateSpacePtr& space = si->getStateSpace();
    space->setStateSamplerAllocator([&samples, planner_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
      return std::make_shared<CountingSampler>(s, planner_seed, &samples);
    });
    DensityGoalRegion* region = nullptr;
    bool any_goal = true;
    if (kind == PlannerKind::kRrtConnectDensity) {
      region = w.density_goal.get();
      region->set_seed(goal_seed);
      region->sampler().reset_counts();
      pdef->setGoal(w.density_goal);
    } else {
      auto goal = std::make_shared<ob::GoalStates>(si);
      ob::ScopedState<> g(space);
      for (const auto& q : w.best_configs) {
        PlanningContext::to_state(q, g.get());
        goal->addState(g);
      }
      any_goal = !w.best_configs.empty();
      pdef->setGoal(goal);
    }
    bool solved = false;
    if (any_goal) {
      SeededRrtConnect planner(si, planner_seed);
      if (o.range > 0.0) planner.setRange(o.range);
      planner.setProblemDefinition(pdef);
      planner.setup();
      const std::size_t cap = o.max_iterations;
      const ob::PlannerTerminationCondition limit([&samples, region, cap] {
        return samples >= cap || (region != nullptr && region->sampler().counts().drawn >= cap);
      });
      const ob::PlannerStatus st =
          planner.solve(ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(o.time_limit_s), limit));
      solved = st == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
    }
    res.time_s = seconds_since(t0);
    space->clearStateSamplerAllocator();
    res.iterations = samples;
    res.goal_draws = region ? region->sampler().counts() : p.best_counts;
    if (solved) {
      res.status = PlanStatus::kExactSolution;
      const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      for (std::size_t i = 0; i < path->getStateCount(); ++i) raw.push_back(PlanningContext::from_state(path->getState(i)));
    } else if (!any_goal || res.goal_draws.valid == 0) {
      res.status = PlanStatus::kNoGoal;
    } else if (samples >= o.max_iterations) {
      res.status = PlanStatus::kIterationLimit;
    } else {
      res.status = PlanStatus::kTimeout;
    }
  }
  res.collision_checks = w.context.collision_checks() - checks0;
  if (!res.success()) return res;

  res.raw_vertices = raw.size();
  for (std::size_t i = 1; i < raw.size(); ++i) res.raw_length_rad += (raw[i] - raw[i - 1]).norm();
  const auto ts = std::chrono::steady_clock::now();
  SmoothingOptions so;
  so.shortcut = o.shortcut;
  const std::vector<robot::Joints6> unsmoothed = raw;
  smooth_path(si, raw, so, smoothing_seed);
  res.smoothing_time_s = seconds_since(ts);
  res.path = std::move(raw);
  res.path_valid_fine = path_valid_at_resolution(w.context, res.path, o.recheck_resolution_deg);
  if (!res.path_valid_fine) {
    // The motion check bounds the robot's displacement between checked states, so a long smoothed
    // segment can graze a corner between them. Fall back to the planner's own path if that passes;
    // a path that fails the fine re-check is never reported as a solution.
    res.path_valid_fine = path_valid_at_resolution(w.context, unsmoothed, o.recheck_resolution_deg);
    if (res.path_valid_fine) {
      res.path = unsmoothed;
      res.smoothing_reverted = true;
    } else {
      res.status = PlanStatus::kInvalidPath;
    }
  }
  res.metrics = path_metrics(res.path);
  res.object_T_tcp = w.context.object_T_tcp(res.path.back());
  grade_run(res, p, map_scale, o.success_grade);
  if (!res.success()) res.grasp_success = false;  // an invalid path grasps nothing
  return res;
}

void check_options(const ExperimentOptions& o) {
  constexpr const char* kWhere = "garrt::planning::run_experiment";
  check_arg(!o.planners.empty(), kWhere, "no planner given");
  check_arg(o.runs >= 1, kWhere, "runs must be >= 1, got ", o.runs);
  check_arg(o.max_iterations >= 1, kWhere, "max_iterations must be >= 1");
  check_arg(std::isfinite(o.time_limit_s) && o.time_limit_s > 0.0, kWhere, "time_limit_s must be > 0, got ",
            o.time_limit_s);
  check_arg(o.p_sample >= 0.0 && o.p_sample <= 1.0, kWhere, "p_sample must be in [0, 1], got ", o.p_sample);
  check_arg(std::isfinite(o.range), kWhere, "range must be finite");
  check_arg(std::isfinite(o.recheck_resolution_deg) && o.recheck_resolution_deg > 0.0, kWhere,
            "recheck_resolution_deg must be > 0");
  check_arg(o.threads >= 1, kWhere, "threads must be >= 1, got ", o.threads);
  check_arg(std::isfinite(o.success_grade), kWhere, "success_grade must be finite");
}

// Whether any pose from `draw` (n tries) has an IK solution; fills the TCP distance range seen.
template <class Draw>
bool any_reachable(PlanningContext& ctx, std::size_t n, Draw&& draw, double& dmin, double& dmax) {
  robot::IkSolutions ik;
  dmin = std::numeric_limits<double>::infinity();
  dmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d pose = draw(i);
    const double d = (ctx.base_T_object() * pose).translation().norm();
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
    if (ctx.solve_ik(pose, ik) > 0 || ctx.solve_ik(rolled_180(pose), ik) > 0) return true;
  }
  return false;
}

}  // namespace

void check_density_for_scene(const density::DensityDocument& density, const scene::Scene& scene,
                             const std::string& source) {
  const auto& m = density.mixture;
  if (m.frame() != "object") {
    throw ParseError(source + ": frame: the density must be in the object frame (\"object\"), got \"" + m.frame() +
                     "\"");
  }
  try {
    metres_per_unit(m.units());
  } catch (const InvalidArgument& e) {
    throw ParseError(source + ": units: " + e.what());
  }
  if (density.fit.is_object() && density.fit.contains("object") && density.fit["object"].is_string() &&
      scene.object) {
    const std::string name = density.fit["object"].get<std::string>();
    if (name != scene.object->name) {
      throw ParseError(source + ": fit.object: the density is for object '" + name + "', the scene " +
                       scene.source.string() + " has object '" + scene.object->name + "'");
    }
  }
}

ExperimentResult run_experiment(const scene::Scene& scene, const ExperimentInputs& inputs,
                                const ExperimentOptions& options, const ExperimentProgress& progress) {
  constexpr const char* kWhere = "garrt::planning::run_experiment";
  check_options(options);
  check_arg(scene.object.has_value(), kWhere, scene.source.string(), ": the scene has no object");
  const auto t_start = std::chrono::steady_clock::now();
  bool want_density = false, want_map = false;
  for (PlannerKind k : options.planners) {
    want_density = want_density || needs_density(k);
    want_map = want_map || needs_map(k);
  }
  check_arg(!want_density || inputs.density.has_value(), kWhere, "planner needs a density, none given");
  check_arg(!want_map || inputs.map.has_value(), kWhere, "planner needs a graspability map, none given");
  check_arg(!(options.goal_min_map_grade > 0.0) || inputs.map.has_value(), kWhere,
            "goal_min_map_grade needs a graspability map, none given");
  check_arg(!(options.goal_min_measure_grade > 0.0) || (inputs.grade_with_measure && scene.gripper), kWhere,
            "goal_min_measure_grade needs the grasp-quality measure (a scene with a gripper, measure on)");
  if (inputs.map) {
    check_arg(inputs.map->has_quality(), kWhere, inputs.map_source, ": the graspability map has no quality column");
  }

  Prepared p;
  p.sampler_options.try_roll_180 = options.try_roll_180;
  PlanningContext main_context(scene, ContextOptions{options.resolution_deg, options.motion_step_m, options.padding_m});
  const double map_scale = inputs.map_metres_per_unit;
  p.map_scale = map_scale;

  if (inputs.density) {
    check_density_for_scene(*inputs.density, scene, inputs.density_source);
    p.mixture = inputs.density->mixture;
  }
  if (want_density) {
    const PoseSource source = density_pose_source(*p.mixture, options.truncation_sigma, options.orientation_mass);
    stats::Engine g = stats::make_engine(options.seed, 0x7265616368ULL);  // "reach"
    double dmin = 0.0, dmax = 0.0;
    if (!any_reachable(main_context, std::max<std::size_t>(1, options.reachability_draws),
                       [&](std::size_t) { return source(g); }, dmin, dmax)) {
      throw InvalidArgument(detail::concat(
          scene.source.string(), ": object unreachable: none of ", options.reachability_draws, " grasp poses drawn from ",
          inputs.density_source, " has an inverse-kinematics solution (TCP ", dmin, " to ", dmax,
          " m from the robot base)"));
    }
  }
  if (inputs.map) {
    p.lookup.emplace(grasp::GradeLookup::from_table(*inputs.map));
  }
  if (inputs.grade_with_measure && scene.gripper) {
    grasp::QualityOptions qo;
    qo.pre_grasp_opening = scene.gripper_opening > 0.0 ? scene.gripper_opening : -1.0;
    p.quality.emplace(scene.object->model, *scene.gripper, qo);
  }
  for (PlannerKind k : options.planners) {
    if (k == PlannerKind::kRrtConnectBest && !p.best_grasp) {
      const auto& map = *inputs.map;
      std::vector<std::size_t> order(map.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return map.quality[a] > map.quality[b]; });
      GoalSampler sampler(main_context, fixed_pose_source(Eigen::Isometry3d::Identity()), p.sampler_options);
      std::vector<robot::Joints6> configs;
      bool any_ik = false;
      for (std::size_t row : order) {
        const Eigen::Isometry3d pose = to_metres(map.poses[row], map_scale);
        bool had_ik = false;
        configs.clear();
        ++p.best_counts.drawn;
        const std::size_t n = sampler.configurations_of(pose, configs, &had_ik);
        p.best_counts.ik_solved += had_ik ? 1 : 0;
        any_ik = any_ik || had_ik;
        if (n > 0) {
          p.best_counts.valid = 1;
          p.best_counts.configurations = n;
          p.best_grasp = pose;
          const geometry::Pose cm = map.poses[row];
          p.best_json = {{"map_row", row},
                         {"line", map.lines.empty() ? 0 : map.lines[row]},
                         {"quality", map.quality[row]},
                         {"position", {cm.position[0], cm.position[1], cm.position[2]}},
                         {"orientation", {cm.orientation[0], cm.orientation[1], cm.orientation[2], cm.orientation[3]}},
                         {"units", "map units"},
                         {"configurations", n},
                         {"grasps_tried", p.best_counts.drawn}};
          break;
        }
      }
      if (!any_ik) {
        throw InvalidArgument(scene.source.string() + ": object unreachable: no grasp of the map " + inputs.map_source +
                              " has an inverse-kinematics solution");
      }
      if (!p.best_grasp) p.best_json = {{"grasps_tried", p.best_counts.drawn}, {"reachable", 0}};
    }
    if (k == PlannerKind::kGrRrt && !p.gr) {
      p.gr = fit_gr_rrt_goals(*inputs.map, options.success_grade, map_scale, options.gr_rrt_max_components,
                              stream_seed(options.seed, 0x6772ULL));
    }
  }

  ExperimentResult result;
  result.scene_name = scene.name;
  result.scene_source = scene.source.string();
  result.options = options;
  result.density_source = inputs.density_source;
  result.map_source = inputs.map_source;
  result.grasp_success_by = p.lookup ? "map" : (p.quality ? "measure" : "none");
  for (PlannerKind k : options.planners) {
    PlannerResults pr;
    pr.planner = k;
    pr.runs.resize(static_cast<std::size_t>(options.runs));
    if (k == PlannerKind::kRrtConnectBest) pr.goal_model = {{"best_grasp", p.best_json}};
    if (k == PlannerKind::kGrRrt) pr.goal_model = {{"fitted_rows", p.gr->fitted}, {"gmm", p.gr->model}};
    result.planners.push_back(std::move(pr));
  }

  const std::size_t runs = static_cast<std::size_t>(options.runs);
  const std::size_t total = runs * options.planners.size();
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  auto work = [&] {
    try {
      Worker w(scene, p, options);
      for (std::size_t t = next++; t < total; t = next++) {
        const std::size_t pi = t / runs, r = t % runs;
        RunResult res = run_one(w, p, options.planners[pi], static_cast<int>(r), scene, options, map_scale);
        std::lock_guard<std::mutex> lock(mutex);
        result.planners[pi].runs[r] = std::move(res);
        ++done;
        if (progress) progress(done, total);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = total;
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(options.threads), total));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(work);
    for (auto& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
  result.total_seconds = seconds_since(t_start);
  return result;
}

namespace {

nlohmann::json stats_of(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  return {{"median", median}, {"min", v.front()}, {"max", v.back()}, {"mean", mean}, {"n", n}};
}

nlohmann::json optional_number(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

nlohmann::json run_to_json(const RunResult& r) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& q : r.path) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) row.push_back(q[i] * kDegPerRad);
    path.push_back(row);
  }
  nlohmann::json final_pose = nullptr;
  if (r.object_T_tcp) {
    const geometry::Pose pose = geometry::Pose::from_isometry(*r.object_T_tcp);
    const geometry::Quaternion q = geometry::canonical(pose.orientation);
    final_pose = {{"position", {pose.position[0], pose.position[1], pose.position[2]}},
                  {"orientation", {q[0], q[1], q[2], q[3]}}};
  }
  const bool ok = r.success();
  return {{"run", r.run},
          {"seed", r.seed},
          {"status", std::string(to_string(r.status))},
          {"success", ok},
          {"time_s", r.time_s},
          {"smoothing_time_s", r.smoothing_time_s},
          {"iterations", r.iterations},
          {"collision_checks", r.collision_checks},
          {"goal_draws",
           {{"drawn", r.goal_draws.drawn},
            {"ik_solved", r.goal_draws.ik_solved},
            {"valid", r.goal_draws.valid},
            {"configurations", r.goal_draws.configurations}}},
          {"raw_vertices", r.raw_vertices},
          {"raw_length_deg", ok ? nlohmann::json(r.raw_length_rad * kDegPerRad) : nlohmann::json(nullptr)},
          {"path", path},
          {"length_deg", ok ? nlohmann::json(r.metrics.length_deg) : nlohmann::json(nullptr)},
          {"nd_e", ok ? nlohmann::json(r.metrics.nd_e) : nlohmann::json(nullptr)},
          {"nd_cb", ok ? nlohmann::json(r.metrics.nd_cb) : nlohmann::json(nullptr)},
          {"line_of_sight", ok && r.metrics.line_of_sight},
          {"path_valid_fine", ok ? nlohmann::json(r.path_valid_fine) : nlohmann::json(nullptr)},
          {"smoothing_reverted", r.smoothing_reverted},
          {"final_pose", final_pose},
          {"grade_map", optional_number(r.grade_map)},
          {"grade_measure", optional_number(r.grade_measure)},
          {"grasp_type", r.grasp_type.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.grasp_type)},
          {"grasp_success", r.grasp_success}};
}

}  // namespace

nlohmann::json summarise_runs(const std::vector<RunResult>& runs) {
  std::vector<double> time, iterations, checks, length, nd_e, nd_cb, nd_e_nl, nd_cb_nl, gmap, gmeasure, draws;
  std::size_t solved = 0, grasped = 0, los = 0, fine = 0;
  nlohmann::json status = nlohmann::json::object();
  for (const auto& r : runs) {
    const std::string s(to_string(r.status));
    status[s] = status.value(s, 0) + 1;
    time.push_back(r.time_s);
    iterations.push_back(static_cast<double>(r.iterations));
    checks.push_back(static_cast<double>(r.collision_checks));
    draws.push_back(static_cast<double>(r.goal_draws.drawn));
    grasped += r.grasp_success ? 1 : 0;
    if (!r.success()) continue;
    ++solved;
    los += r.metrics.line_of_sight ? 1 : 0;
    fine += r.path_valid_fine ? 1 : 0;
    length.push_back(r.metrics.length_deg);
    nd_e.push_back(r.metrics.nd_e);
    nd_cb.push_back(r.metrics.nd_cb);
    if (!r.metrics.line_of_sight) {
      nd_e_nl.push_back(r.metrics.nd_e);
      nd_cb_nl.push_back(r.metrics.nd_cb);
    }
    if (r.grade_map) gmap.push_back(*r.grade_map);
    if (r.grade_measure) gmeasure.push_back(*r.grade_measure);
  }
  const double n = static_cast<double>(runs.size());
  auto rate = [](std::size_t k, double of) { return of > 0 ? nlohmann::json(static_cast<double>(k) / of) : nlohmann::json(nullptr); };
  return {{"runs", runs.size()},
          {"solved", solved},
          {"success_rate", rate(solved, n)},
          {"grasp_success_rate", rate(grasped, n)},
          {"grasp_success_rate_of_solved", rate(grasped, static_cast<double>(solved))},
          {"line_of_sight_rate", rate(los, static_cast<double>(solved))},
          {"path_valid_fine_rate", rate(fine, static_cast<double>(solved))},
          {"status", status},
          {"time_s", stats_of(time)},
          {"iterations", stats_of(iterations)},
          {"collision_checks", stats_of(checks)},
          {"goal_draws", stats_of(draws)},
          {"length_deg", stats_of(length)},
          {"nd_e", stats_of(nd_e)},
          {"nd_cb", stats_of(nd_cb)},
          {"nd_e_not_line_of_sight", stats_of(nd_e_nl)},
          {"nd_cb_not_line_of_sight", stats_of(nd_cb_nl)},
          {"grade_map", stats_of(gmap)},
          {"grade_measure", stats_of(gmeasure)}};
}

nlohmann::json results_to_json(const ExperimentResult& result) {
  const ExperimentOptions& o = result.options;
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& pr : result.planners) planners.push_back(std::string(to_string(pr.planner)));
  nlohmann::json settings = {
      {"planners", planners},
      {"runs", o.runs},
      {"seed", o.seed},
      {"max_iterations", o.max_iterations},
      {"time_limit_s", o.time_limit_s},
      {"p_sample", o.p_sample},
      {"range_rad", o.range > 0.0 ? nlohmann::json(o.range) : nlohmann::json("0.2 x maximum extent")},
      {"motion_check", o.motion_step_m > 0.0
                           ? nlohmann::json{{"max_robot_displacement_m", o.motion_step_m}}
                           : nlohmann::json{{"joint_step_deg", o.resolution_deg}}},
      {"planning_padding_m", o.padding_m},
      {"recheck_resolution_deg", o.recheck_resolution_deg},
      {"smoothing", o.shortcut ? "reduce_vertices+shortcut" : "reduce_vertices"},
      {"try_roll_180", o.try_roll_180},
      {"truncation", {{"sigma", o.truncation_sigma}, {"orientation_mass", o.orientation_mass}}},
      {"goal_min_map_grade", o.goal_min_map_grade},
      {"goal_min_measure_grade", o.goal_min_measure_grade},
      {"threads", o.threads},
      {"success_grade", o.success_grade},
      {"grasp_success_by", result.grasp_success_by},
      {"density", result.density_source},
      {"graspmap", result.map_source},
      {"units", {{"path", "deg"}, {"final_pose", "m, object frame, TCP"}, {"time", "s"}}},
      {"total_seconds", result.total_seconds},
      {"build", dependency_versions()}};
  nlohmann::json j = {{"format", "garrt-plan-results"}, {"version", 1}, {"scene", result.scene_source},
                      {"scene_name", result.scene_name}};
  if (result.planners.empty()) return j;
  auto runs_json = [](const PlannerResults& pr) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : pr.runs) a.push_back(run_to_json(r));
    return a;
  };
  const auto& first = result.planners.front();
  j["planner"] = std::string(to_string(first.planner));
  j["settings"] = settings;
  if (!first.goal_model.is_null()) j["goal_model"] = first.goal_model;
  j["runs"] = runs_json(first);
  j["summary"] = summarise_runs(first.runs);
  nlohmann::json baselines = nlohmann::json::array();
  for (std::size_t i = 1; i < result.planners.size(); ++i) {
    const auto& pr = result.planners[i];
    nlohmann::json b = {{"planner", std::string(to_string(pr.planner))}, {"runs", runs_json(pr)},
                        {"summary", summarise_runs(pr.runs)}};
    if (!pr.goal_model.is_null()) b["goal_model"] = pr.goal_model;
    baselines.push_back(b);
  }
  j["baselines"] = baselines;
  return j;
}

void write_results(const std::filesystem::path& path, const ExperimentResult& result) {
  io::write_file_atomically(path, results_to_json(result).dump(2) + "\n");
}

}  // namespace garrt::planning
