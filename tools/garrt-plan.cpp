// garrt-plan — GA-RRT reach-to-grasp planning runs and baselines on a scene (thesis ch. 4).

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/planning/benchmark_log.hpp"
#include "garrt/planning/experiment.hpp"
#include "garrt/planning/planner_registry.hpp"
#include "garrt/scene/scene.hpp"
#include "tool_common.hpp"

namespace {

// The comma-separated fields of `item`, empty ones included ("a," is "a" and "").
std::vector<std::string> fields(const std::string& item) {
  std::vector<std::string> out{std::string()};
  for (const char c : item) {
    if (c == ',')
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

// `name` as registered. @throws InvalidArgument "--planner: unknown planner ..." for another.
std::string registered_name(const std::string& name) {
  try {
    return garrt::planning::planner_info(name).name;
  } catch (const garrt::InvalidArgument& e) {
    throw garrt::InvalidArgument(std::string("--planner: ") + e.what());
  }
}

// Registered planner names from repeated or comma-separated --planner values; "all" = every
// registered planner in registry order; none given: ga-rrt. @throws InvalidArgument naming
// --planner for an unknown name, an empty one ("", "a,", ",,") or a planner given twice.
std::vector<std::string> parse_planners(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  const auto add = [&](const std::string& name) {
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw garrt::InvalidArgument("--planner: " + name + " is given twice (each planner runs once)");
    out.push_back(name);
  };
  for (const auto& item : items) {
    for (const std::string& name : fields(item)) {
      if (name.empty()) throw garrt::InvalidArgument("--planner: an empty planner name in '" + item + "'");
      if (name != "all") {
        add(registered_name(name));
        continue;
      }
      for (const auto& p : garrt::planning::registered_planners()) add(p.name);
    }
  }
  if (out.empty()) out.push_back("ga-rrt");
  return out;
}

std::string planner_help() {
  std::string text = "planner: ";
  for (const auto& p : garrt::planning::registered_planners()) text += p.name + ", ";
  return text + "or all (every one, in this order); repeat or comma-separate";
}

}  // namespace

int main(int argc, char** argv) {
  garrt::planning::ExperimentOptions o;
  std::string scene_path, density_path, map_path, output, log_path;
  std::vector<std::string> planners;
  bool no_roll = false, no_measure = false, quiet = false, verbose = false;
  o.threads = 1;
  CLI::App app{"Plan reach-to-grasp motions with GA-RRT (and baselines) on a scene; write per-run results.",
               "garrt-plan"};
  app.add_option("scene", scene_path, "scene YAML (docs/scenes.md)")->required();
  app.add_option("--density", density_path, "grasp density JSON (default: the scene's object.density)");
  app.add_option("--graspmap", map_path, "graspability map CSV, cm (default: the scene's object.graspmap)");
  app.add_option("--planner", planners, planner_help())
      ->default_str("ga-rrt");
  app.add_option("--runs", o.runs, "runs per planner")->check(garrt::tools::range(1, 100000))->default_val(20);
  app.add_option("--seed", o.seed, "seed of every random stream (run r uses a seed derived from it)")->check(garrt::tools::kSeed)->default_val(1);
  app.add_option("--max-iterations", o.max_iterations, "iteration cap per run")->check(garrt::tools::kPositive)->default_val(20000);
  app.add_option("--time-limit", o.time_limit_s, "time limit per run, s")->check(garrt::tools::kPositive)->default_val(10.0);
  app.add_option("--p-sample", o.p_sample, "probability of adding goal configurations per iteration")
      ->check(garrt::tools::range(0.0, 1.0))->default_val(0.15);
  app.add_option("--range", o.range, "extension step, rad; 0: 0.2 x the joint space's maximum extent (OMPL's default)")
      ->check(garrt::tools::zero_or_range(garrt::planning::kMinRangeRad, garrt::planning::kMaxRangeRad))
      ->default_val(0.3);
  app.add_option("--motion-step", o.motion_step_m,
                 "motion check: largest displacement of any robot point between checked states, m; 0: a uniform "
                 "joint step of --resolution")
      ->check(garrt::tools::zero_or_range(garrt::planning::kMinMotionStepM, garrt::planning::kMaxMotionStepM))
      ->default_val(0.01);
  app.add_option("--padding", o.padding_m, "safety margin of the planner's collision checks, m (not in the re-check)")
      ->check(garrt::tools::range(0.0, garrt::planning::kMaxPaddingM))
      ->default_val(0.0);
  app.add_option("--resolution", o.resolution_deg, "joint step of the motion check with --motion-step 0, degrees")
      ->check(garrt::tools::range(garrt::planning::kMinResolutionDeg, garrt::planning::kMaxResolutionDeg))
      ->default_val(1.0);
  app.add_option("--truncation", o.truncation_sigma, "density draws: position region in sigma")
      ->check(garrt::tools::kPositive)->default_val(3.0);
  app.add_option("--orientation-mass", o.orientation_mass, "density draws: orientation mass kept")
      ->check(garrt::tools::range(0.01, 0.9999))->default_val(0.997);
  app.add_option("--goal-min-measure", o.goal_min_measure_grade,
                 "redraw density goals the grasp-quality measure grades below this (0: off, the thesis's method)")
      ->check(garrt::tools::range(0.0, 1.0))->default_val(0.0);
  app.add_option("--goal-min-grade", o.goal_min_map_grade,
                 "redraw density goals graded below this by map projection (default 0.7 when there is a map;\n"
                 "0: off, the thesis's method)")
      ->check(garrt::tools::range(0.0, 1.0))->default_val(garrt::planning::kDefaultGoalMinMapGrade);
  app.add_option("--goal-max-distance", o.goal_max_map_distance,
                 "with --goal-min-grade: the map grades only draws within this distance of an entry (cm + 5.73 cm/rad,\n"
                 "the look-up's distance; farther draws are redrawn; a huge value: the nearest entry's grade, the thesis's)")
      ->check(garrt::tools::kPositive)->default_val(garrt::planning::kDefaultGoalMaxMapDistance);
  bool exact_check = false;
  app.add_flag("--exact-check", exact_check,
               "check every state with FCL while planning (no sphere broad phase; the same answers, slower)");
  app.add_flag("--shortcut", o.shortcut, "shortcut the path besides removing vertices");
  app.add_flag("--no-roll", no_roll, "do not also try each grasp rolled 180 deg about the approach axis");
  app.add_flag("--no-measure", no_measure, "do not grade final grasps with the grasp-quality measure");
  app.add_option("--threads", o.threads, "worker threads (results do not depend on it)")->check(garrt::tools::range(1, 256))->default_val(1);
  app.add_option("-o,--output", output, "results JSON (garrt-plan-results v1)")->required();
  app.add_option("--benchmark-log", log_path, "also write the runs as an OMPL benchmark log (Planner Arena)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.add_flag("-v,--verbose", verbose, "show OMPL's messages");
  app.footer(
      "Examples:\n"
      "  garrt-plan data/scenes/env1.yaml -o env1.json\n"
      "  garrt-plan data/scenes/env4.yaml --planner all --runs 20 --seed 7 -o env4.json --benchmark-log env4.log\n"
      "Exit status: 0 when at least one run found a path, 1 when none did (the results are still written),\n"
      "2 bad usage or bad input (a missing density or map, a density whose frame, units or object do not\n"
      "fit the scene, an object out of the robot's reach).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-plan", [&] {
    ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>((o.seed ^ (o.seed >> 32)) & 0xffffffffULL) | 1U);
    garrt::tools::check_outputs(app, {{"-o", output}, {"--benchmark-log", log_path}},
                                {{"input scene file", scene_path}, {"--density file", density_path}, {"--graspmap file", map_path}});
    o.planners = parse_planners(planners);
    o.try_roll_180 = !no_roll;
    const auto scene = garrt::tools::read_input([&] { return garrt::scene::load_scene(scene_path); });
    if (o.padding_m > 0.0 && !scene.robot.mesh_files().empty()) {
      throw garrt::InvalidArgument("--padding: " + scene.urdf_path.string() + " has mesh collision geometry (" +
                                   scene.robot.mesh_files().front().string() + "), which cannot be grown: leave --padding out");
    }
    garrt::planning::InputPaths paths{density_path, map_path, !no_measure};
    const auto in = garrt::planning::resolve_inputs(scene, paths, o.planners);
    auto inputs = garrt::scene::scene_files(scene);
    inputs.insert(inputs.end(), {{"density file", in.density_source}, {"graspability map file", in.map_source}});
    garrt::tools::check_not_inputs({{"-o", output}, {"--benchmark-log", log_path}}, inputs);
    o.broad_phase = !exact_check;
    if (!in.map && app.count("--goal-min-grade") == 0) o.goal_min_map_grade = 0.0;  // the default needs a map
    const bool tty = !quiet && ::isatty(STDERR_FILENO);
    auto result = garrt::planning::run_experiment(scene, in, o, [&](std::size_t done, std::size_t total) {
      if (tty) std::fprintf(stderr, "\rgarrt-plan: run %zu/%zu ", done, total);
    });
    if (tty) std::fprintf(stderr, "\n");
    // File names are recorded as text: bytes that are not UTF-8 become U+FFFD (any file can be planned).
    for (std::string* name : {&result.scene_source, &result.density_source, &result.map_source, &result.scene_name})
      *name = garrt::tools::recorded_name(*name);
    garrt::planning::write_results(output, result);
    if (!log_path.empty()) garrt::planning::write_benchmark_log(log_path, result);
    bool any = false;
    for (const auto& pr : result.planners) {
      const auto s = garrt::planning::summarise_runs(pr.runs);
      any = any || s.solved > 0;
      if (quiet) continue;
      std::fprintf(stderr, "garrt-plan: %s %-18s solved %zu/%d  grasp success %.0f %%  median time %.4f s  ",
                   scene.name.c_str(), pr.planner.c_str(), s.solved, o.runs, 100.0 * s.grasp_success_rate.value_or(0.0),
                   s.time_s ? s.time_s->median : 0.0);
      std::ostringstream st;
      for (const auto& [k, v] : s.status) st << k << ' ' << v << ' ';
      std::fprintf(stderr, "(%s)\n", st.str().c_str());
    }
    if (!quiet) std::cerr << "garrt-plan: results -> " << output << '\n';
    return any ? garrt::tools::kExitOk : garrt::tools::kExitFailure;
  });
}
