#include "garrt/planning/benchmark_log.hpp"

#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>
#include <ctime>
#include <iomanip>
#include <map>
#include <sstream>
#include <unistd.h>
#include <vector>

#include "garrt/io/atomic_file.hpp"
#include "garrt/planning/build_info.hpp"
#include "garrt/planning/planner_registry.hpp"

namespace garrt::planning {

namespace {

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof(buffer) - 1) != 0 || buffer[0] == '\0') return "UNKNOWN";
  return buffer;
}

std::string iso_time_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream os;
  os << std::put_time(&tm, "%Y-%m-%dT%H:%M:%S");
  return os.str();
}

std::string number(double x) {
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}

double path_length_rad(const std::vector<robot::Joints6>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

}  // namespace

void write_benchmark_log(std::ostream& out, const ExperimentResult& result, const std::string& experiment_name) {
  const ExperimentOptions& o = result.options;
  out << "OMPL version " << OMPL_MAJOR_VERSION << '.' << OMPL_MINOR_VERSION << '.' << OMPL_PATCH_VERSION << '\n';
  out << "Experiment " << (experiment_name.empty() ? "garrt-plan_" + result.scene_name : experiment_name) << '\n';
  const std::map<std::string, std::string> properties = {
      {"scene STRING", result.scene_source},
      {"max iterations INTEGER", std::to_string(o.max_iterations)},
      {"p sample REAL", number(o.p_sample)},
      {"success grade REAL", number(o.success_grade)}};
  out << properties.size() << " experiment properties\n";
  for (const auto& [k, v] : properties) out << k << " = " << v << '\n';
  out << "Running on " << host_name() << '\n';
  out << "Starting at " << iso_time_now() << '\n';
  out << "<<<|\n"
      << "garrt-plan: scene " << result.scene_source << ", density " << result.density_source << ", graspmap "
      << result.map_source << "\n" << dependency_versions() << "\n|>>>\n";
  out << "<<<|\n|>>>\n";
  out << o.seed << " is the random seed\n";
  out << number(o.time_limit_s) << " seconds per run\n";
  out << "8192 MB per run\n";
  out << o.runs << " runs per planner\n";
  out << number(result.total_seconds) << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i) {
    out << '|' << ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i)).asString();
  }
  out << '\n';
  out << result.planners.size() << " planners\n";
  static const std::vector<std::string> kProps = {
      "approximate solution BOOLEAN", "collision checks INTEGER",   "correct solution strict BOOLEAN",
      "goal draws INTEGER",           "goal draws ik INTEGER",      "goal draws valid INTEGER",
      "grade map REAL",               "grade measure REAL",         "grasp success BOOLEAN",
      "iterations INTEGER",           "line of sight BOOLEAN",      "nd cb REAL",
      "nd e REAL",                    "simplification time REAL",   "simplified solution length REAL",
      "simplified solution segments INTEGER", "solution length REAL", "solved BOOLEAN",
      "status ENUM",                  "time REAL"};
  for (const auto& pr : result.planners) {
    out << planner_info(pr.planner).log_name << '\n';
    out << "3 common properties\n";
    out << "max_iterations = " << o.max_iterations << '\n';
    out << "p_sample = " << number(o.p_sample) << '\n';
    out << "range = " << number(o.range) << '\n';
    out << kProps.size() << " properties for each run\n";
    for (const auto& p : kProps) out << p << '\n';
    out << pr.runs.size() << " runs\n";
    for (const auto& r : pr.runs) {
      const bool ok = r.success();
      const auto opt = [](const std::optional<double>& x) { return x ? number(*x) : std::string(); };
      const std::string cells[] = {
          "0",
          std::to_string(r.collision_checks),
          ok ? (r.path_valid_fine ? "1" : "0") : "",
          std::to_string(r.goal_draws.drawn),
          std::to_string(r.goal_draws.ik_solved),
          std::to_string(r.goal_draws.valid),
          ok ? opt(r.grade_map) : "",
          ok ? opt(r.grade_measure) : "",
          r.grasp_success ? "1" : "0",
          std::to_string(r.iterations),
          ok && r.metrics.line_of_sight ? "1" : "0",
          ok ? number(r.metrics.nd_cb) : "",
          ok ? number(r.metrics.nd_e) : "",
          ok ? number(r.smoothing_time_s) : "",
          ok ? number(path_length_rad(r.path)) : "",
          ok ? std::to_string(r.path.size() > 0 ? r.path.size() - 1 : 0) : "",
          ok ? number(r.raw_length_rad) : "",
          ok ? "1" : "0",
          std::to_string(static_cast<int>(to_ompl_status(r.status).operator ompl::base::PlannerStatus::StatusType())),
          number(r.time_s)};
      for (const auto& c : cells) out << c << "; ";
      out << '\n';
    }
    out << ".\n";
  }
}

void write_benchmark_log(const std::filesystem::path& path, const ExperimentResult& result,
                         const std::string& experiment_name) {
  io::AtomicFile file(path);
  write_benchmark_log(file.stream(), result, experiment_name);
  file.commit();
}

}  // namespace garrt::planning
