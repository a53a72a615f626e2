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
#include <sstream>
#include <map>
#include <thread>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/grasp/grade_lookup.hpp"
#include "garrt/grasp/grasp_quality.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/planning/build_info.hpp"
#include "garrt/density/density_json.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/planning/smoothing.hpp"
#include "garrt/stats/random.hpp"
#include "planners/planner.hpp"

namespace garrt::planning {

namespace ob = ompl::base;

namespace {


std::uint64_t run_seed(std::uint64_t seed, int run) {
  auto e = stats::make_engine(seed, static_cast<std::uint64_t>(run));
  return e();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One thread's planning state: its context and an instance of every planner of the experiment.
struct Worker {
  Worker(const scene::Scene& scene, const std::vector<std::shared_ptr<const planners::Prepared>>& prepared,
         const ExperimentOptions& o)
      : context(scene, ContextOptions{o.resolution_deg, o.motion_step_m, o.padding_m, o.broad_phase}) {
    context.set_cancel_flag(o.cancel);
    for (const auto& p : prepared) instances.push_back(p->instance(context));
  }
  PlanningContext context;
  std::vector<std::unique_ptr<planners::Instance>> instances;  // by index in options.planners
};

void grade_run(RunResult& res, const planners::SharedModels& p, double map_scale, double success_grade) {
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

// One planning attempt of run_one(): plan with the given streams, smooth, re-check finely. Its
// time, iterations, checks and goal draws are added to res; the rest of res is its own.
void attempt_run(Worker& w, planners::Instance& instance, const scene::Scene& scene, const ExperimentOptions& o,
                 const std::uint64_t (&seeds)[3], RunResult& res) {
  const ob::SpaceInformationPtr& si = w.context.space_information();
  const std::size_t checks0 = w.context.collision_checks(), fcl0 = w.context.fcl_checks();
  planners::PlanOutcome outcome = instance.plan(planners::RunRequest{scene, o, seeds[0], seeds[1]});
  res.time_s += outcome.time_s;
  res.status = outcome.status;
  res.iterations += outcome.iterations;
  res.goal_draws.drawn += outcome.goal_draws.drawn;
  res.goal_draws.ik_solved += outcome.goal_draws.ik_solved;
  res.goal_draws.valid += outcome.goal_draws.valid;
  res.goal_draws.configurations += outcome.goal_draws.configurations;
  std::vector<robot::Joints6> raw = std::move(outcome.path);
  res.collision_checks += w.context.collision_checks() - checks0;
  res.fcl_checks += w.context.fcl_checks() - fcl0;
  res.path.clear();
  if (!res.success()) return;
  res.raw_vertices = raw.size();
  res.raw_length_rad = 0.0;
  for (std::size_t i = 1; i < raw.size(); ++i) res.raw_length_rad += (raw[i] - raw[i - 1]).norm();
  const auto ts = std::chrono::steady_clock::now();
  SmoothingOptions so;
  so.shortcut = o.shortcut;
  const std::vector<robot::Joints6> unsmoothed = raw;
  // Smoothing gets the run's time limit again: motion checks past it answer "blocked", so a
  // shortcut not checked in time is not taken and the path stays valid.
  w.context.set_deadline(ts + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(std::min(o.time_limit_s, 1e9))));
  smooth_path(si, raw, so, seeds[2]);
  w.context.clear_deadline();
  res.smoothing_time_s += seconds_since(ts);
  if (w.context.cancelled()) {  // cut short: not re-checked (run_experiment drops the run)
    res.status = PlanStatus::kTimeout;
    return;
  }
  res.path = std::move(raw);
  res.smoothing_reverted = false;
  res.path_valid_fine = path_valid_at_resolution(w.context, res.path, o.recheck_resolution_deg);
  if (res.path_valid_fine) return;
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

RunResult run_one(Worker& w, const planners::SharedModels& p, std::size_t planner, int r, const scene::Scene& scene,
                  const ExperimentOptions& o, double map_scale) {
  RunResult res;
  res.run = r;
  res.seed = run_seed(o.seed, r);
  planners::Instance& instance = *w.instances[planner];
  // A path that fails the fine re-check (a grazing contact between the motion check's states) is
  // planned again with fresh streams in the time left, up to kAttempts times in all; the first
  // attempt's streams are those of every run (so runs that pass are as before).
  constexpr int kAttempts = 3;
  ExperimentOptions left = o;
  for (int a = 0; a < kAttempts; ++a) {
    left.time_limit_s = o.time_limit_s - res.time_s;
    if (a > 0 && !(left.time_limit_s > 0.0)) break;
    const std::uint64_t k = 3 * static_cast<std::uint64_t>(a);
    const std::uint64_t seeds[3] = {planners::stream_seed(res.seed, k + 1), planners::stream_seed(res.seed, k + 2),
                                    planners::stream_seed(res.seed, k + 3)};
    attempt_run(w, instance, scene, left, seeds, res);
    res.attempts = a + 1;
    if (res.status != PlanStatus::kInvalidPath) break;
  }
  if (res.path.empty()) return res;
  res.metrics = path_metrics(res.path);
  res.object_T_tcp = w.context.object_T_tcp(res.path.back());
  grade_run(res, p, map_scale, o.success_grade);
  if (!res.success()) res.grasp_success = false;  // an invalid path grasps nothing
  res.ends_in_goal = instance.is_goal(res.path.back());
  return res;
}

// The ranges of the settings that reach OMPL and the motion check (experiment.hpp), as garrt-plan
// checks its options: Python's Scene.plan accepted range -1, padding 5 m and motion steps of 5 m,
// and both passed steps that failed inside OMPL or the broad phase.
void check_motion_options(const ExperimentOptions& o) {
  constexpr const char* kWhere = "garrt::planning::run_experiment";
  check_arg(o.range == 0.0 || (o.range >= kMinRangeRad && o.range <= kMaxRangeRad), kWhere,
            "range must be 0 (OMPL's default) or in [", kMinRangeRad, ", ", kMaxRangeRad, "] rad, got ", o.range);
  check_arg(o.padding_m >= 0.0 && o.padding_m <= kMaxPaddingM, kWhere, "padding_m must be in [0, ", kMaxPaddingM,
            "] m, got ", o.padding_m);
  check_arg(o.motion_step_m == 0.0 || (o.motion_step_m >= kMinMotionStepM && o.motion_step_m <= kMaxMotionStepM), kWhere,
            "motion_step_m must be 0 (the joint step) or in [", kMinMotionStepM, ", ", kMaxMotionStepM, "] m, got ",
            o.motion_step_m);
  check_arg(o.resolution_deg >= kMinResolutionDeg && o.resolution_deg <= kMaxResolutionDeg, kWhere,
            "resolution_deg must be in [", kMinResolutionDeg, ", ", kMaxResolutionDeg, "] degrees, got ", o.resolution_deg);
}

void check_options(const ExperimentOptions& o) {
  constexpr const char* kWhere = "garrt::planning::run_experiment";
  check_arg(!o.planners.empty(), kWhere, "no planner given");
  for (auto it = o.planners.begin(); it != o.planners.end(); ++it)
    check_arg(std::find(o.planners.begin(), it, *it) == it, kWhere, "planners: ", *it, " is given twice (each planner runs once)");
  check_arg(o.runs >= 1, kWhere, "runs must be >= 1, got ", o.runs);
  check_arg(o.max_iterations >= 1, kWhere, "max_iterations must be >= 1");
  check_arg(std::isfinite(o.time_limit_s) && o.time_limit_s > 0.0, kWhere, "time_limit_s must be > 0, got ",
            o.time_limit_s);
  check_arg(o.p_sample >= 0.0 && o.p_sample <= 1.0, kWhere, "p_sample must be in [0, 1], got ", o.p_sample);
  check_arg(std::isfinite(o.range), kWhere, "range must be finite");
  check_arg(std::isfinite(o.recheck_resolution_deg) && o.recheck_resolution_deg > 0.0, kWhere,
            "recheck_resolution_deg must be > 0");
  check_arg(o.threads >= 1, kWhere, "threads must be >= 1, got ", o.threads);
  check_arg(o.success_grade >= 0.0 && o.success_grade <= 1.0, kWhere, "success_grade must be in [0, 1], got ",
            o.success_grade);
  check_motion_options(o);
  check_arg(std::isfinite(o.truncation_sigma) && o.truncation_sigma > 0.0, kWhere, "truncation_sigma must be > 0, got ",
            o.truncation_sigma);
  check_arg(o.orientation_mass >= 0.01 && o.orientation_mass <= 0.9999, kWhere,
            "orientation_mass must be in [0.01, 0.9999], got ", o.orientation_mass);
  check_arg(o.goal_min_map_grade >= 0.0 && o.goal_min_map_grade <= 1.0, kWhere,
            "goal_min_map_grade must be in [0, 1], got ", o.goal_min_map_grade);
  check_arg(o.goal_min_measure_grade >= 0.0 && o.goal_min_measure_grade <= 1.0, kWhere,
            "goal_min_measure_grade must be in [0, 1], got ", o.goal_min_measure_grade);
  check_arg(o.goal_max_map_distance > 0.0, kWhere, "goal_max_map_distance must be > 0, got ", o.goal_max_map_distance);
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

// A number for a message: 4 significant digits.
std::string short_text(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// Map-grade screening redraws a goal pose at most 1000 times and then keeps the last draw: with a map
// and a density that do not describe the same grasps (another object, unit or frame) every goal
// would be unscreened, and its grade the grade of an entry centimetres away. Refused up front when
// none of n draws from `draw` passes the screen (either jaw order).
template <class Draw>
void check_screening_possible(const grasp::GradeLookup& lookup, double map_scale, const ExperimentOptions& o,
                              const ExperimentInputs& inputs, std::size_t n, Draw&& draw) {
  double dmin = std::numeric_limits<double>::infinity();
  std::size_t near = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d pose = draw(i);
    for (const Eigen::Isometry3d& p : {pose, rolled_180(pose)}) {
      const grasp::GradeLookup::Match m = lookup.nearest(from_metres(p, map_scale));
      dmin = std::min(dmin, m.distance);
      if (m.distance > o.goal_max_map_distance) continue;
      ++near;
      if (m.quality >= o.goal_min_map_grade) return;
    }
  }
  throw InvalidArgument(detail::concat(
      inputs.map_source, ": goal screening impossible: none of ", n, " grasp poses drawn from ", inputs.density_source,
      " (either jaw order) has a map entry graded >= ", short_text(o.goal_min_map_grade), " within distance ",
      short_text(o.goal_max_map_distance), " (", near, " had an entry that near; the nearest entry of any lay ",
      short_text(dmin), " away) - do the map and the density describe the same object, in the same units and frame? "
      "(garrt-plan --goal-min-grade 0, Scene.plan(goal_min_map_grade=0), turns screening off)"));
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
    geometry::metres_per_unit(m.units());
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

ExperimentInputs resolve_inputs(const scene::Scene& scene, const InputPaths& paths,
                                const std::vector<std::string>& planners) {
  const std::string scene_path = scene.source.string();
  if (!scene.object) throw ParseError(scene_path + ": the scene has no object to grasp");
  bool want_density = false, want_map = false;
  for (const std::string& name : planners) {
    const PlannerInfo& info = planner_info(name);
    want_density = want_density || info.needs_density;
    want_map = want_map || info.needs_map;
  }
  ExperimentInputs in;
  in.grade_with_measure = paths.grade_with_measure;
  const std::string density_path = paths.density.empty() ? scene.object->density_path.string() : paths.density;
  if (want_density) {
    if (density_path.empty()) throw ParseError(scene_path + ": object.density: no density given (use --density)");
    in.density = read_input([&] { return density::read_density(density_path); });
    in.density_source = density_path;
  }
  const bool map_explicit = !paths.graspmap.empty();
  const std::string map_path = map_explicit ? paths.graspmap : scene.object->graspmap_path.string();
  // A map the scene names is read like the density it names: a wrong path is an input error, not a
  // silent switch to grading by the measure (which only a scene without a map gets).
  if (want_map || !map_path.empty()) {
    if (map_path.empty()) throw ParseError(scene_path + ": object.graspmap: no graspability map given (use --graspmap)");
    if (!map_explicit && !std::filesystem::exists(map_path)) {
      throw ParseError(scene_path + ": object.graspmap: " + map_path +
                       " does not exist (drop the line to grade by the quality measure)");
    }
    in.map = read_input([&] { return io::read_pose_csv(map_path); });
    in.map_source = map_path;
  }
  return in;
}

ExperimentResult run_experiment(const scene::Scene& scene, const ExperimentInputs& inputs,
                                const ExperimentOptions& options, const ExperimentProgress& progress) {
  constexpr const char* kWhere = "garrt::planning::run_experiment";
  check_options(options);
  check_arg(scene.object.has_value(), kWhere, scene.source.string(), ": the scene has no object");
  check_arg(options.padding_m == 0.0 || scene.robot.mesh_files().empty(), kWhere, "padding_m: ", scene.urdf_path.string(),
            " has mesh collision geometry (", scene.robot.mesh_files().empty() ? "" : scene.robot.mesh_files().front().string(),
            "), which cannot be grown: plan without a padding");
  const auto t_start = std::chrono::steady_clock::now();
  bool want_density = false, want_map = false;
  for (const std::string& name : options.planners) {
    const PlannerInfo& info = planner_info(name);
    want_density = want_density || info.needs_density;
    want_map = want_map || info.needs_map;
  }
  check_arg(!want_density || inputs.density.has_value(), kWhere, "planner needs a density, none given");
  check_arg(!want_map || inputs.map.has_value(), kWhere, "planner needs a graspability map, none given");
  check_arg(!(options.goal_min_map_grade > 0.0) || inputs.map.has_value(), kWhere,
            "goal_min_map_grade needs a graspability map, none given");
  check_arg(!(options.goal_min_measure_grade > 0.0) || (inputs.grade_with_measure && scene.gripper), kWhere,
            "goal_min_measure_grade needs the grasp-quality measure (a scene with a gripper, measure on)");
  if (inputs.map && inputs.map->size() == 0) {
    throw InvalidArgument(inputs.map_source + ": the graspability map has no rows (only a header)");
  }
  if (inputs.map && !inputs.map->has_quality()) {
    throw InvalidArgument(inputs.map_source + ": the graspability map has no quality column");
  }

  planners::SharedModels p;
  p.sampler_options.try_roll_180 = options.try_roll_180;
  PlanningContext main_context(scene, ContextOptions{options.resolution_deg, options.motion_step_m, options.padding_m, options.broad_phase});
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
          inputs.density_source, " has an inverse-kinematics solution (TCP ", short_text(dmin), " to ",
          short_text(dmax), " m from the robot base)"));
    }
  }
  if (inputs.map) {
    p.lookup.emplace(grasp::GradeLookup::from_table(*inputs.map));
  }
  if (want_density && p.lookup && options.goal_min_map_grade > 0.0) {
    const PoseSource source = density_pose_source(*p.mixture, options.truncation_sigma, options.orientation_mass);
    stats::Engine g = stats::make_engine(options.seed, 0x73637265656eULL);  // "screen"
    check_screening_possible(*p.lookup, map_scale, options, inputs, std::max<std::size_t>(1, options.reachability_draws),
                             [&](std::size_t) { return source(g); });
  }
  if (inputs.grade_with_measure && scene.gripper) {
    grasp::QualityOptions qo;
    qo.pre_grasp_opening = scene.gripper_opening > 0.0 ? scene.gripper_opening : -1.0;
    p.quality.emplace(scene.object->model, *scene.gripper, qo);
  }
  // Each planner's shared goal model, in the order of options.planners (a planner named twice is
  // prepared once).
  std::vector<std::shared_ptr<const planners::Prepared>> prepared;
  std::map<std::string, std::shared_ptr<const planners::Prepared>> by_name;
  for (const std::string& name : options.planners) {
    auto& slot = by_name[name];
    if (!slot) slot = planners::definition(name).prepare(planners::PrepareInputs{scene, inputs, options, p, main_context});
    prepared.push_back(slot);
  }

  ExperimentResult result;
  result.scene_name = scene.name;
  result.scene_source = scene.source.string();
  result.scene_sha256 = scene.sha256;
  result.options = options;
  result.options.cancel = nullptr;  // the caller's flag, which may not outlive the result
  result.density_source = inputs.density_source;
  result.map_source = inputs.map_source;
  result.grasp_success_by = p.lookup ? "map" : (p.quality ? "measure" : "none");
  for (std::size_t i = 0; i < options.planners.size(); ++i) {
    PlannerResults pr;
    pr.planner = options.planners[i];
    pr.runs.resize(static_cast<std::size_t>(options.runs));
    pr.goal_model = prepared[i]->goal_model();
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
      Worker w(scene, prepared, options);
      for (std::size_t t = next++; t < total && !w.context.cancelled(); t = next++) {
        const std::size_t pi = t / runs, r = t % runs;
        RunResult res = run_one(w, p, pi, static_cast<int>(r), scene, options, map_scale);
        if (w.context.cancelled()) break;  // cut short: neither a result nor progress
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
  result.cancelled = options.cancel != nullptr && options.cancel->load();
  result.total_seconds = seconds_since(t_start);
  return result;
}

namespace {

std::optional<MetricStats> stats_of(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  MetricStats st;
  st.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  st.min = v.front();
  st.max = v.back();
  st.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  st.n = n;
  return st;
}

nlohmann::json stats_json(const std::optional<MetricStats>& s) {
  if (!s) return nullptr;
  return {{"median", s->median}, {"min", s->min}, {"max", s->max}, {"mean", s->mean}, {"n", s->n}};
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
          {"fcl_checks", r.fcl_checks},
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
          {"attempts", r.attempts},
          {"final_pose", final_pose},
          {"grade_map", optional_number(r.grade_map)},
          {"grade_measure", optional_number(r.grade_measure)},
          {"grasp_type", r.grasp_type.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.grasp_type)},
          {"grasp_success", r.grasp_success}};
}

}  // namespace

RunSummary summarise_runs(const std::vector<RunResult>& runs) {
  std::vector<double> fcl;
  std::vector<double> time, iterations, checks, length, nd_e, nd_cb, nd_e_nl, nd_cb_nl, gmap, gmeasure, draws;
  std::size_t solved = 0, grasped = 0, los = 0, fine = 0;
  RunSummary s;
  for (const auto& r : runs) {
    ++s.status[std::string(to_string(r.status))];
    time.push_back(r.time_s);
    iterations.push_back(static_cast<double>(r.iterations));
    checks.push_back(static_cast<double>(r.collision_checks));
    fcl.push_back(static_cast<double>(r.fcl_checks));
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
  auto rate = [](std::size_t k, double of) {
    return of > 0 ? std::optional<double>(static_cast<double>(k) / of) : std::nullopt;
  };
  s.runs = runs.size();
  s.solved = solved;
  s.success_rate = rate(solved, n);
  s.grasp_success_rate = rate(grasped, n);
  s.grasp_success_rate_of_solved = rate(grasped, static_cast<double>(solved));
  s.line_of_sight_rate = rate(los, static_cast<double>(solved));
  s.path_valid_fine_rate = rate(fine, static_cast<double>(solved));
  s.time_s = stats_of(time);
  s.iterations = stats_of(iterations);
  s.collision_checks = stats_of(checks);
  s.fcl_checks = stats_of(fcl);
  s.goal_draws = stats_of(draws);
  s.length_deg = stats_of(length);
  s.nd_e = stats_of(nd_e);
  s.nd_cb = stats_of(nd_cb);
  s.nd_e_not_line_of_sight = stats_of(nd_e_nl);
  s.nd_cb_not_line_of_sight = stats_of(nd_cb_nl);
  s.grade_map = stats_of(gmap);
  s.grade_measure = stats_of(gmeasure);
  return s;
}

nlohmann::json RunSummary::to_json() const {
  nlohmann::json st = nlohmann::json::object();
  for (const auto& [k, v] : status) st[k] = v;
  return {{"runs", runs},
          {"solved", solved},
          {"success_rate", optional_number(success_rate)},
          {"grasp_success_rate", optional_number(grasp_success_rate)},
          {"grasp_success_rate_of_solved", optional_number(grasp_success_rate_of_solved)},
          {"line_of_sight_rate", optional_number(line_of_sight_rate)},
          {"path_valid_fine_rate", optional_number(path_valid_fine_rate)},
          {"status", st},
          {"time_s", stats_json(time_s)},
          {"iterations", stats_json(iterations)},
          {"collision_checks", stats_json(collision_checks)},
          {"fcl_checks", stats_json(fcl_checks)},
          {"goal_draws", stats_json(goal_draws)},
          {"length_deg", stats_json(length_deg)},
          {"nd_e", stats_json(nd_e)},
          {"nd_cb", stats_json(nd_cb)},
          {"nd_e_not_line_of_sight", stats_json(nd_e_not_line_of_sight)},
          {"nd_cb_not_line_of_sight", stats_json(nd_cb_not_line_of_sight)},
          {"grade_map", stats_json(grade_map)},
          {"grade_measure", stats_json(grade_measure)}};
}

nlohmann::json results_to_json(const ExperimentResult& result) {
  const ExperimentOptions& o = result.options;
  nlohmann::json planner_names = nlohmann::json::array();
  for (const auto& pr : result.planners) planner_names.push_back(pr.planner);
  nlohmann::json settings = {
      {"planners", planner_names},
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
      {"collision_check", o.broad_phase ? "spheres+fcl" : "fcl"},
      {"recheck_resolution_deg", o.recheck_resolution_deg},
      {"smoothing", o.shortcut ? "reduce_vertices+shortcut" : "reduce_vertices"},
      {"try_roll_180", o.try_roll_180},
      {"truncation", {{"sigma", o.truncation_sigma}, {"orientation_mass", o.orientation_mass}}},
      {"goal_min_map_grade", o.goal_min_map_grade},
      {"goal_max_map_distance", std::isfinite(o.goal_max_map_distance) ? nlohmann::json(o.goal_max_map_distance)
                                                                       : nlohmann::json(nullptr)},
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
                      {"scene_sha256", result.scene_sha256}, {"scene_name", result.scene_name}};
  if (result.planners.empty()) return j;
  auto runs_json = [](const PlannerResults& pr) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : pr.runs) a.push_back(run_to_json(r));
    return a;
  };
  const auto& first = result.planners.front();
  j["planner"] = first.planner;
  j["settings"] = settings;
  if (!first.goal_model.is_null()) j["goal_model"] = first.goal_model;
  j["runs"] = runs_json(first);
  j["summary"] = summarise_runs(first.runs).to_json();
  nlohmann::json baselines = nlohmann::json::array();
  for (std::size_t i = 1; i < result.planners.size(); ++i) {
    const auto& pr = result.planners[i];
    nlohmann::json b = {{"planner", pr.planner}, {"runs", runs_json(pr)}, {"summary", summarise_runs(pr.runs).to_json()}};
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
