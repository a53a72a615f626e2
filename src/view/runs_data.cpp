// garrt::view: the runs of a garrt-plan results file as link poses along each path.

#include <cmath>
#include <filesystem>
#include <fstream>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/json.hpp"
#include "garrt/scene/scene_file.hpp"
#include "garrt/view/view_data.hpp"
#include "json_util.hpp"

namespace garrt::view {

namespace {


void check_results(const nlohmann::json& doc, const std::string& source, const scene::Scene& scene) {
  if (!doc.is_object() || doc.value("format", "") != "garrt-plan-results") {
    throw ParseError(source + ": format: not a garrt-plan results file");
  }
  if (!doc.contains("runs") || !doc["runs"].is_array()) throw ParseError(source + ": runs: missing or not an array");
  scene::check_results_scene(doc, scene, source);
}

/// The run's waypoints in radians (metres for prismatic joints), checked as garrt-scene checks them.
std::vector<Eigen::VectorXd> waypoints(const nlohmann::json& path, const std::string& where, const robot::RobotModel& model) {
  if (!path.is_array()) throw ParseError(where + ": not an array");
  std::vector<Eigen::VectorXd> out;
  for (std::size_t i = 0; i < path.size(); ++i)
    out.push_back(scene::plan_waypoint(path[i], where + "[" + std::to_string(i) + "]", model));
  return out;
}

/// The frames of one segment of `span` radians (its largest joint motion): 30 deg / 2 deg: 15.
double segment_frames(double span, double step) { return std::max(1.0, std::ceil(span / step - 1e-9)); }

/// Configurations every `step` radians of the largest joint motion, with their joint-space
/// distance from the start.
void sample_path(const std::vector<Eigen::VectorXd>& path, double step, std::vector<Eigen::VectorXd>& qs,
                 std::vector<double>& dist) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const double span = d.cwiseAbs().maxCoeff();
    const int steps = static_cast<int>(segment_frames(span, step));  // frame_count() bounded the total
    for (int k = 0; k < steps; ++k) {
      qs.push_back(path[i] + d * (static_cast<double>(k) / steps));
      dist.push_back(total + span * k / steps);
    }
    total += span;
  }
  qs.push_back(path.back());
  dist.push_back(total);
}

/// The frames sample_path() makes of `path`.
std::size_t frame_count(const std::vector<Eigen::VectorXd>& path, double step) {
  double n = 1.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    n += segment_frames((path[i + 1] - path[i]).cwiseAbs().maxCoeff(), step);
  return n < 1e15 ? static_cast<std::size_t>(n) : std::size_t{1} << 50;
}

/// Frames of every run of a page together: ~0.3 kB each in the page (a 20,000-waypoint path of
/// ±170° swings at the default step made a 2.6 GB page).
constexpr std::size_t kMaxFrames = 200000;

nlohmann::json frames_json(const scene::Scene& scene, const std::vector<Eigen::VectorXd>& path, double step) {
  std::vector<Eigen::VectorXd> qs;
  std::vector<double> dist;
  sample_path(path, step, qs, dist);
  nlohmann::json poses = nlohmann::json::array();
  std::vector<double> t, tcp;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    poses.push_back(link_poses(scene, qs[i]));
    t.push_back(dist.back() > 0 ? detail::rounded(dist[i] / dist.back(), 1e-6) : 0.0);
    const Eigen::Vector3d p = scene.world_T_base * scene.robot.tip_pose(qs[i]).translation();
    for (int k = 0; k < 3; ++k) tcp.push_back(detail::rounded(p[k], detail::kLengthStep));
  }
  std::vector<double> goal;
  detail::append_pose7(goal, scene.world_T_base * scene.robot.tip_pose(path.back()));
  return {{"t", t}, {"poses", poses}, {"tcp", tcp}, {"goal", goal}};
}

nlohmann::json run_json(const nlohmann::json& run, std::size_t index, const std::string& source,
                        const scene::Scene& scene, double step, std::size_t& frames) {
  const std::string where = source + ": runs[" + std::to_string(index) + "]";
  if (!run.is_object()) throw ParseError(where + ": not an object");
  nlohmann::json j = {{"run", run.value("run", static_cast<int>(index))},
                      {"status", run.value("status", std::string("unknown"))},
                      {"success", run.value("success", false)}};
  for (const char* key : {"time_s", "grade_map", "grade_measure", "grasp_type"}) j[key] = run.value(key, nlohmann::json());
  const auto path = waypoints(run.value("path", nlohmann::json::array()), where + ".path", scene.robot);
  frames += frame_count(path, step);
  if (frames > kMaxFrames) {
    throw InvalidArgument(garrt::detail::concat(where, ": the runs up to this one need ", frames, " frames at a step of ",
                                                step * 180.0 / kPi, " deg (at most ", kMaxFrames,
                                                " in a page): a larger --step, or fewer runs"));
  }
  if (path.empty()) {
    j.update({{"t", nlohmann::json::array()}, {"poses", nlohmann::json::array()}, {"tcp", nlohmann::json::array()},
              {"goal", nullptr}});
  } else {
    j.update(frames_json(scene, path, step));
  }
  return j;
}

}  // namespace

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot be read");
  return io::parse_json(path, "not JSON", in);
}

nlohmann::json runs_json(const nlohmann::json& results, const std::string& source, const scene::Scene& scene,
                         double step_deg) {
  check_arg(std::isfinite(step_deg) && step_deg > 0.0, "garrt::view::runs_json", "step_deg must be > 0");
  check_results(results, source, scene);
  nlohmann::json items = nlohmann::json::array();
  const auto& runs = results["runs"];
  std::size_t frames = 0;
  for (std::size_t i = 0; i < runs.size(); ++i)
    items.push_back(run_json(runs[i], i, source, scene, step_deg * kPi / 180.0, frames));
  return {{"source", source}, {"planner", results.value("planner", std::string())}, {"items", items}};
}

}  // namespace garrt::view
