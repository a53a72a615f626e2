#pragma once
/// @file
/// Whether a file named in another document (a garrt-plan results file's `scene`) is this scene's
/// file, so that paths planned in one scene are not drawn on another without a word.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/scene/scene.hpp"

namespace garrt::scene {

/// True when `named` is the file `scene` was loaded from: the same file on disk when both exist,
/// otherwise the same file name.
bool is_scene_file(const std::string& named, const Scene& scene);

/// Throws ParseError "<source>: scene: the runs were planned in <named>, not in <scene file>"
/// unless the results document's runs were planned in `scene`: with its `scene_sha256` (absent in
/// files written before it was recorded) the scene file's text must have that SHA-256 — wherever
/// either file is now —, without it is_scene_file(<named>, scene), <named> its `scene`; also when
/// `scene` is missing or either field is not a string.
void check_results_scene(const nlohmann::json& doc, const Scene& scene, const std::string& source);

/// One waypoint of a run's path in a results file, `values` in file units (degrees; metres for
/// prismatic joints), in radians. @throws ParseError "<at>: ..." for another count of values than
/// the robot's joints, a value that is not a finite number, or one outside its joint's limits
/// ("joint_s = 720 deg is outside its limits [-170 deg, 170 deg]", limit_violation()).
Eigen::VectorXd plan_waypoint(const nlohmann::json& values, const std::string& at, const robot::RobotModel& model);

/// The joint waypoints (radians; metres for prismatic joints) of one run of a garrt-plan results
/// file (docs/formats.md), given its text; run < 0 takes the first successful run, whose index is
/// returned in `chosen` (with `need_success` false and no successful run: no waypoints, chosen
/// -1). The file must have been planned in `scene` (check_results_scene).
/// @throws ParseError "<source>: <field>: <what>" for anything else: not JSON, another format, no
/// such run, a run without a path, waypoints of another robot, non-numbers or values outside the
/// joint limits (plan_waypoint()).
std::vector<Eigen::VectorXd> parse_plan_path(std::string_view text, const std::string& source, int run,
                                             const Scene& scene, int& chosen, bool need_success = true);

}  // namespace garrt::scene
