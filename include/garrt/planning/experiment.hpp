#pragma once
/// @file
/// The planning experiment of the thesis (ch. 4, Table 10) as a library call: N runs of one or more
/// planners on a scene, with metrics, grades and the results JSON of docs/formats.md
/// ("garrt-plan-results", version 1). garrt-plan is a thin front end over run_experiment().
///
/// Planners (all in the same joint space, validity checker and motion resolution) are identified
/// by name and come from the registry (planner_registry.hpp: registered_planners(), in registry
/// order; one file each under src/planning/planners/):
/// - "ga-rrt": GaRrt with the density's goal (DensityGoalRegion), P_sample per iteration;
/// - "rrtconnect-best": OMPL's RRTConnect to the single best-graded reachable grasp of the
///   graspability map (its collision-free IK solutions as goal states);
/// - "gr-rrt": GaRrt with GR-RRT-style goals (Reshef et al. 2014): a 6-D Gaussian mixture over
///   position + Z-Y'-X'' Euler angles of the map's successful grasps (grade ≥ success_grade),
///   fitted by EM with BIC, sampled with 3σ rejection — the same planner, another goal model;
/// - "rrtconnect-density": OMPL's RRTConnect with the DensityGoalRegion.
///
/// Seeds: run r has the seed s_r = first output of stats::make_engine(seed, r); every planner's run r
/// uses s_r (common random numbers): the planner is seeded with stream 1 (GA-RRT draws its goals
/// with it too), the goal region with stream 2 (what OMPL's RRTConnect samples goals with), the
/// smoothing with stream 3 of make_engine(s_r, ·). OMPL planners get their own seeded RNGs (RNG::setLocalSeed), so
/// a run repeats bit for bit whatever ran before it and whatever the thread count.
///
/// Per run: planning time (solve() only), iterations, collision checks (planning), goal draws,
/// the smoothed path (vertex removal) and its ND_e, ND_cb (metrics.hpp), the fine re-check of that
/// path (default 0.1° steps), the final TCP pose in the object frame, its grade by projection onto
/// the map (GradeLookup: nearest entry under |Δp| + w·angle; the pose and its 180° roll, the larger
/// grade) and by the quality measure (GraspQuality), and grasp success = grade ≥ success_grade (by the
/// map when there is one, else by the measure; settings.grasp_success_by says which).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/planning/ga_rrt.hpp"
#include "garrt/planning/metrics.hpp"
#include "garrt/planning/planner_registry.hpp"
#include "garrt/robot/ik_solutions.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::planning {

/// The map grade below which garrt-plan (and the Python Scene.plan) redraw density goals by
/// default when there is a graspability map (ExperimentOptions::goal_min_map_grade; docs/planning.md).
inline constexpr double kDefaultGoalMinMapGrade = 0.7;
/// The distance from its nearest map entry beyond which garrt-plan (and Scene.plan) do not take a
/// density draw's map grade by default (ExperimentOptions::goal_max_map_distance): 1 cm, or 10° of
/// rotation, under the look-up's distance (docs/planning.md, "Goal screening").
inline constexpr double kDefaultGoalMaxMapDistance = 1.0;

/// The ranges of the settings that reach OMPL and the motion check, for every caller (garrt-plan's
/// options, Python's Scene.plan; docs/planning.md, "Option ranges"). Outside them OMPL or the
/// broad phase failed with messages of their own (a motion step of 1e-21 m made interpolated
/// states round onto each other, a joint step of 1000 deg is above the joint space's extent).
inline constexpr double kMinMotionStepM = 1e-6;    ///< motion_step_m: 0 (the joint step) or [1e-6, 1] m
inline constexpr double kMaxMotionStepM = 1.0;
inline constexpr double kMinResolutionDeg = 1e-6;  ///< resolution_deg in [1e-6, 10] deg
inline constexpr double kMaxResolutionDeg = 10.0;
inline constexpr double kMinRangeRad = 1e-3;       ///< range: 0 (OMPL's default) or [0.001, 1000] rad
inline constexpr double kMaxRangeRad = 1e3;
inline constexpr double kMaxPaddingM = 0.1;        ///< padding_m in [0, 0.1] m

/// Settings of run_experiment().
struct ExperimentOptions {
  /// Names of registered planners (planner_registry.hpp), run in this order; the first is the
  /// results' "planner", the others its "baselines".
  std::vector<std::string> planners{"ga-rrt"};
  int runs = 20;
  std::uint64_t seed = 1;
  std::size_t max_iterations = 20000;  ///< per run (thesis: 20,000)
  double time_limit_s = 10.0;          ///< per run
  double p_sample = 0.15;              ///< GA-RRT / GR-RRT goal probability (thesis: 0.15)
  /// Extension step (rad, Euclidean over the joints), 0 or in [kMinRangeRad, kMaxRangeRad]; 0: OMPL's default, 0.2 × the joint space's
  /// maximum extent (≈ 3 rad for the UP6, whose long failed extensions cost most of the collision
  /// checks). 0.3 rad (≈ 17°) cut the median planning time 4–6× in the cluttered scenes
  /// (docs/planning.md, "Extension step").
  double range = 0.3;
  double padding_m = 0.0;              ///< planning safety margin (PlanningContext), not in the re-check; 0 for a robot with mesh links
  double motion_step_m = 0.01;         ///< in [1e-6, 1] m: workspace-bounded motion check; 0: joint step
  double resolution_deg = 1.0;         ///< motion check: joint-space step (deg), in [1e-6, 10]
  double recheck_resolution_deg = 0.1; ///< fine re-check of the returned path
  bool shortcut = false;               ///< shortcutting besides vertex removal
  bool try_roll_180 = true;            ///< both jaw orders of every grasp pose
  int threads = 1;                     ///< worker threads; results do not depend on it (times aside)
  double success_grade = 0.7;          ///< grasp success threshold (thesis §4.3.3)
  /// Density draws tried before declaring the object unreachable (none with an IK solution).
  std::size_t reachability_draws = 2000;
  int gr_rrt_max_components = 10;      ///< GR-RRT: K_max of the BIC selection
  double truncation_sigma = 3.0;       ///< density draws: position region (σ), thesis §4.2
  double orientation_mass = 0.997;     ///< density draws: orientation mass kept
  /// > 0: density draws (ga-rrt, rrtconnect-density) whose grade by map projection is below this
  /// are redrawn (at most 1000 times) before IK — a variant that consults the map while planning;
  /// 0 (default, the thesis's method): off.
  double goal_min_map_grade = 0.0;
  /// With goal_min_map_grade: a draw passes only when its nearest map entry (either jaw order)
  /// also lies within this distance (grasp::GradeLookup's d, map length units: cm + 5.73 cm/rad for
  /// the maps garrt-graspmap writes); a draw farther from every entry is drawn again. Infinity
  /// (default): the nearest entry's grade whatever its distance, the thesis's projection.
  double goal_max_map_distance = std::numeric_limits<double>::infinity();
  /// > 0: density draws of ga-rrt and rrtconnect-density whose grasp the quality measure
  /// (grasp::GraspQuality, both jaw orders) grades below this are drawn again (at most 1000 times);
  /// 0: the thesis's method, every truncated draw is a goal.
  double goal_min_measure_grade = 0.0;
  /// Collision checking while planning: the sphere broad phase first, FCL when it cannot decide
  /// (ContextOptions::broad_phase; the same answers as FCL alone, so the same plans); false: FCL
  /// for every state. The fine re-check of the returned path is FCL either way.
  bool broad_phase = true;
  /// Cancellation (the Python binding's Ctrl-C): once *cancel is true, the runs in progress stop as
  /// at their time limit (planning and smoothing; the flag is read where the clock is), no further
  /// run starts, and run_experiment() returns with ExperimentResult::cancelled set, its runs
  /// incomplete. Null (the default, garrt-plan): never. Not kept in ExperimentResult::options.
  const std::atomic<bool>* cancel = nullptr;
};

/// The inputs besides the scene.
struct ExperimentInputs {
  std::optional<density::DensityDocument> density;  ///< needed by ga-rrt and rrtconnect-density
  std::string density_source;                        ///< its file, for messages and the results
  std::optional<io::PoseTable> map;                  ///< graspability map (needs a quality column)
  std::string map_source;
  double map_metres_per_unit = 0.01;                 ///< the maps are in cm
  bool grade_with_measure = true;                    ///< grade final poses with grasp::GraspQuality
};

/// One run of one planner.
struct RunResult {
  int run = 0;
  std::uint64_t seed = 0;
  PlanStatus status = PlanStatus::kNoGoal;
  double time_s = 0.0;            ///< solve() wall time
  double smoothing_time_s = 0.0;
  std::size_t iterations = 0;
  std::size_t collision_checks = 0;  ///< states checked during planning
  std::size_t fcl_checks = 0;        ///< of those, the ones FCL decided (all without the broad phase)
  GoalDrawCounts goal_draws;
  std::size_t raw_vertices = 0;
  double raw_length_rad = 0.0;       ///< the planner's path before smoothing (Euclidean, rad)
  std::vector<robot::Joints6> path;  ///< smoothed, radians
  PathMetrics metrics;
  bool path_valid_fine = false;
  bool smoothing_reverted = false;  ///< the smoothed path failed the fine re-check; the planner's path is kept
  /// Planning attempts: a path that fails the fine re-check (smoothed and not) is planned again
  /// with fresh streams in the time left, at most 3 attempts; times, iterations, checks and goal
  /// draws are the sums over the attempts.
  int attempts = 0;
  std::optional<Eigen::Isometry3d> object_T_tcp;  ///< final TCP pose, object frame, metres
  std::optional<double> grade_map, grade_measure;
  std::string grasp_type;  ///< the measure's type of the final grasp ("" without the measure)
  bool grasp_success = false;
  /// The path's last configuration satisfies the planner's goal (its goal region's test, or one of
  /// its goal states); false without a path. Not in the results JSON.
  bool ends_in_goal = false;
  bool success() const { return status == PlanStatus::kExactSolution; }
};

/// The runs of one planner.
struct PlannerResults {
  std::string planner;  ///< its registered name
  std::vector<RunResult> runs;
  nlohmann::json goal_model;  ///< e.g. the best grasp, the GR-RRT mixture
};

/// Everything an experiment produced.
struct ExperimentResult {
  std::string scene_name;
  std::string scene_source;
  std::string scene_sha256;  ///< of the scene file's text (Scene::sha256)
  ExperimentOptions options;
  std::string density_source, map_source;
  std::string grasp_success_by;  ///< "map", "measure" or "none"
  std::vector<PlannerResults> planners;
  double total_seconds = 0.0;
  /// options.cancel turned true: runs were cut short or not started; the result is not one to use.
  bool cancelled = false;
};

/// Where run_experiment()'s inputs come from (garrt-plan's --density, --graspmap, --no-measure).
struct InputPaths {
  std::string density;   ///< "": the scene's object.density
  std::string graspmap;  ///< "": the scene's object.graspmap
  bool grade_with_measure = true;
};

/// Resolves and reads the inputs of `planners` (registered names) on a scene: the density (the
/// given path, else the scene's object.density) is read when a planner needs one; the map (the
/// given path, else the scene's object.graspmap) when a planner needs one or when one is named (for
/// grades by map projection; a scene without a map grades by the quality measure).
/// @throws ParseError "<scene>: the scene has no object to grasp", "<scene>: object.density: no
///         density given (use --density)", "<scene>: object.graspmap: no graspability map given
///         (use --graspmap)", "<scene>: object.graspmap: <map> does not exist (...)", or a read error
///         of a file (an IoError becomes a ParseError); InvalidArgument for an unknown planner.
ExperimentInputs resolve_inputs(const scene::Scene& scene, const InputPaths& paths,
                                const std::vector<std::string>& planners);

/// Checks that a density fits the scene: frame "object", a known length unit, and (when its fit
/// record names one in fit.object) the scene's object name.
/// @throws ParseError "<source>: <field>: ..." otherwise.
void check_density_for_scene(const density::DensityDocument& density, const scene::Scene& scene,
                             const std::string& source);

/// Called after each finished run (from worker threads, serialised): runs done, runs in total.
using ExperimentProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs the experiment.
/// @throws InvalidArgument for bad options, an unknown planner, a planner whose inputs are missing (no density, no
///         map), a scene without object or gripper; ParseError for a density that does not fit the
///         scene; InvalidArgument "…: object unreachable: …" when none of the reachability draws (or
///         map grasps) has an inverse-kinematics solution.
ExperimentResult run_experiment(const scene::Scene& scene, const ExperimentInputs& inputs,
                                const ExperimentOptions& options, const ExperimentProgress& progress = {});

/// The results JSON (docs/formats.md, "garrt-plan-results" v1): scene, planner (the first), settings,
/// runs and summary of the first planner, and "baselines": [{planner, runs, summary, goal_model}]
/// for the others. Paths in degrees, final poses in metres and [w, x, y, z].
nlohmann::json results_to_json(const ExperimentResult& result);
/// Median, min, max, mean and count of a metric over runs.
struct MetricStats {
  double median = 0.0, min = 0.0, max = 0.0, mean = 0.0;
  std::size_t n = 0;
};

/// The summary of one planner's runs: counts, rates (of all runs or of the solved ones; none
/// when there are none) and the statistics of each metric (none without values; time, iterations,
/// collision checks and goal draws over all runs, the others over the solved runs).
struct RunSummary {
  std::size_t runs = 0, solved = 0;
  std::optional<double> success_rate, grasp_success_rate;                 ///< of all runs
  std::optional<double> grasp_success_rate_of_solved, line_of_sight_rate;  ///< of the solved runs
  std::optional<double> path_valid_fine_rate;                              ///< of the solved runs
  std::map<std::string, std::size_t> status;  ///< runs by PlanStatus name
  std::optional<MetricStats> time_s, iterations, collision_checks, goal_draws, length_deg, nd_e, nd_cb;
  std::optional<MetricStats> fcl_checks;  ///< over all runs
  std::optional<MetricStats> nd_e_not_line_of_sight, nd_cb_not_line_of_sight, grade_map, grade_measure;
  /// The results' "summary" block (none → null).
  nlohmann::json to_json() const;
};
RunSummary summarise_runs(const std::vector<RunResult>& runs);
/// Writes results_to_json() atomically, 2-space indented. @throws IoError.
void write_results(const std::filesystem::path& path, const ExperimentResult& result);

}  // namespace garrt::planning
