#include "garrt/scene/scene_file.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "garrt/error.hpp"
#include "garrt/io/json.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::scene {

bool is_scene_file(const std::string& named, const Scene& scene) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(named, ec) && fs::exists(scene.source, ec)) return fs::equivalent(named, scene.source, ec);
  return fs::path(named).filename() == scene.source.filename();
}

namespace {

/// check_results_scene() once the fields are read (`sha256` empty: the file-name rule).
void check_planned_in(const std::string& named, const std::string& sha256, const Scene& scene,
                      const std::string& source) {
  if (sha256.empty() ? !is_scene_file(named, scene) : sha256 != scene.sha256) {
    std::error_code ec;
    const bool same_file = !sha256.empty() && std::filesystem::exists(named, ec) && std::filesystem::equivalent(named, scene.source, ec);
    throw ParseError(source + ": scene: the runs were planned in " + named +
                     (same_file ? " as it was then (scene_sha256 differs: edited since?)" : "") + ", not in " +
                     scene.source.string());
  }
}

}  // namespace

void check_results_scene(const nlohmann::json& doc, const Scene& scene, const std::string& source) {
  if (!doc.contains("scene") || !doc["scene"].is_string()) throw ParseError(source + ": scene: missing or not a string");
  std::string sha;
  if (doc.contains("scene_sha256")) {
    if (!doc["scene_sha256"].is_string()) throw ParseError(source + ": scene_sha256: not a string");
    sha = doc["scene_sha256"].get<std::string>();
  }
  check_planned_in(doc["scene"].get<std::string>(), sha, scene, source);
}

namespace {

/// Refuses a run's `success` that is not true or false, in every run (`"yes"` was read as a failed run).
void check_success_fields(const nlohmann::json& runs, const std::string& source) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (r.is_object() && r.contains("success") && !r["success"].is_boolean())
      throw ParseError(source + ": runs[" + std::to_string(i) + "].success: expected true or false, got " + r["success"].dump());
  }
}

/// Index of the first successful run, or runs.size() when none succeeded.
std::size_t first_success(const nlohmann::json& runs) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (r.is_object() && r.contains("success") && r["success"].get<bool>()) return i;
  }
  return runs.size();
}

/// Index of the run to draw: `run`, or the first successful one when run < 0 (runs.size() when
/// none succeeded and `need_success` is false).
std::size_t pick_run(const nlohmann::json& runs, const std::string& source, int run, bool need_success) {
  if (run < 0) {
    const std::size_t i = first_success(runs);
    if (i == runs.size() && need_success) throw ParseError(source + ": runs: no successful run to draw");
    return i;
  }
  if (static_cast<std::size_t>(run) >= runs.size()) {
    throw ParseError(source + ": --run " + std::to_string(run) + ": the file has " + std::to_string(runs.size()) + " runs");
  }
  return static_cast<std::size_t>(run);
}

std::vector<Eigen::VectorXd> waypoints(const nlohmann::json& run, const std::string& where, const robot::RobotModel& model) {
  const nlohmann::json empty = nlohmann::json::array();
  const auto& path = run.is_object() && run.contains("path") ? run["path"] : empty;
  if (!path.is_array() || path.empty()) throw ParseError(where + ".path: empty (the run found no path)");
  std::vector<Eigen::VectorXd> out;
  for (std::size_t i = 0; i < path.size(); ++i)
    out.push_back(plan_waypoint(path[i], where + ".path[" + std::to_string(i) + "]", model));
  return out;
}

}  // namespace

Eigen::VectorXd plan_waypoint(const nlohmann::json& values, const std::string& at, const robot::RobotModel& model) {
  if (!values.is_array() || values.size() != model.dof()) {
    throw ParseError(at + ": expected " + std::to_string(model.dof()) + " joint values (a path for another robot?)");
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(model.dof()));
  for (std::size_t j = 0; j < model.dof(); ++j) {
    if (!values[j].is_number()) throw ParseError(at + ": not a number");
    v[static_cast<Eigen::Index>(j)] = values[j].get<double>();
    if (!std::isfinite(v[static_cast<Eigen::Index>(j)])) throw ParseError(at + ": not a finite number");
  }
  const Eigen::VectorXd q = robot::from_file_units(model, v);
  const std::string outside = limit_violation(model, q);
  if (!outside.empty()) throw ParseError(at + ": " + outside);
  return q;
}

std::vector<Eigen::VectorXd> parse_plan_path(std::string_view text, const std::string& source, int run,
                                             const Scene& scene, int& chosen, bool need_success) {
  nlohmann::json doc = io::parse_json(source, "not JSON", text.begin(), text.end());
  const bool ok = doc.is_object() && doc.contains("format") && doc["format"] == "garrt-plan-results";
  if (!ok || !doc.contains("runs") || !doc["runs"].is_array()) {
    throw ParseError(source + ": format: not a garrt-plan results file");
  }
  // As the density reader: version 2, 1.0 or "1" is not this format (they were drawn as version 1).
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<long long>() != 1)
    throw ParseError(source + ": version: unsupported version (expected 1), got " + (doc.contains("version") ? doc["version"].dump() : "none"));
  check_results_scene(doc, scene, source);
  check_success_fields(doc["runs"], source);
  const std::size_t i = pick_run(doc["runs"], source, run, need_success);
  chosen = i < doc["runs"].size() ? static_cast<int>(i) : -1;
  if (chosen < 0) return {};
  return waypoints(doc["runs"][i], source + ": runs[" + std::to_string(i) + "]", scene.robot);
}

}  // namespace garrt::scene
