#pragma once
/// @file
/// The planners of the planning experiment (run_experiment(), garrt-plan), by name.
///
/// Every planner and baseline is one file under src/planning/planners/ defining a
/// planners::Definition (src/planning/planners/planner.hpp): its name, its OMPL benchmark-log name,
/// the inputs it needs (a grasp density, a graspability map), how it prepares its goal model once
/// per experiment (shared read-only by the worker threads: the best grasp, the GR-RRT mixture, …)
/// and how it plans one run. src/planning/planners/registry.cpp lists them, one line each; that
/// order is the registry order, the order of `garrt-plan --planner all` and of the results.
///
/// To add a planner: write src/planning/planners/<name>.cpp defining `Definition <name>()` (copy
/// rrtconnect_density.cpp for an OMPL planner with the density goal), and add `X(<name>)` to the
/// list in registry.cpp. The CMake target picks the file up by itself; the planner harness
/// (tests/planning/test_planner_harness.cpp) tests every registered planner.

#include <string>
#include <string_view>
#include <vector>

namespace garrt::planning {

/// What the registry says about a planner.
struct PlannerInfo {
  std::string name;         ///< e.g. "ga-rrt": ExperimentOptions::planners, garrt-plan --planner, the results
  std::string log_name;     ///< e.g. "geometric_GA-RRT": the planner's name in the OMPL benchmark log
  std::string description;  ///< one line: the planner and its goal model
  bool needs_density = false;  ///< needs ExperimentInputs::density
  bool needs_map = false;      ///< needs ExperimentInputs::map (a graspability map with a quality column)
};

/// Every registered planner, in registry order.
const std::vector<PlannerInfo>& registered_planners();
/// Their names, in registry order.
std::vector<std::string> registered_planner_names();
/// The names as a list for messages: "a, b, c or d".
std::string registered_planner_list();
/// The planner called `name`.
/// @throws InvalidArgument "unknown planner '<name>' (expected <registered_planner_list()>)".
const PlannerInfo& planner_info(std::string_view name);

}  // namespace garrt::planning
