#pragma once
/// @file
/// An experiment in the text log format of OMPL's ompl::tools::Benchmark::saveResultsToFile
/// (OMPL 1.5), so that ompl_benchmark_statistics.py turns it into a database for Planner Arena.
///
/// Layout: "OMPL version", "Experiment <name>", experiment properties, host, start date, the setup
/// block "<<<| … |>>>", a CPU block, seed, time limit, memory limit, runs per planner, total time,
/// the "status" enum (OMPL's PlannerStatus names), then per planner its name, common properties,
/// the run property names (last word = type: REAL, INTEGER, BOOLEAN, ENUM), one line per run with
/// values separated by "; " (empty when undefined, e.g. no path length for a failed run), and ".".
/// Planner names carry OMPL's "geometric_" prefix; lengths are in radians (state-space distance).

#include <filesystem>
#include <ostream>
#include <string>

#include "garrt/planning/experiment.hpp"

namespace garrt::planning {

/// Writes the log. `experiment_name` defaults to "garrt-plan <scene name>".
void write_benchmark_log(std::ostream& out, const ExperimentResult& result, const std::string& experiment_name = {});
/// Writes the log to a file atomically. @throws IoError.
void write_benchmark_log(const std::filesystem::path& path, const ExperimentResult& result,
                         const std::string& experiment_name = {});

}  // namespace garrt::planning
