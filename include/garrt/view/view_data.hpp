#pragma once
/// @file
/// The data of a garrt-view page (docs/viewer.md): the scene, a density, a graspability map, poses
/// and planned runs, exported as one JSON document ("format": "garrt-view", "version": 1) in the
/// world frame and in metres, which the JavaScript viewer (web/viewer/) draws.
///
/// Poses in the exported JSON are flat arrays — `positions` (x, y, z per pose) and `orientations`
/// (w, x, y, z per pose) — and robot link poses are 7 numbers each (x, y, z, qw, qx, qy, qz).
/// Lengths are rounded to 0.1 mm and quaternion components to 1e-5 to keep pages small.

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::view {

/// Where data given in a frame and a length unit goes in the picture: world_T_frame, in metres,
/// and the metres per unit of the file.
struct Placement {
  Eigen::Isometry3d world_T_frame = Eigen::Isometry3d::Identity();
  double metres_per_unit = 1.0;
};

/// Placement of object-frame data (densities, maps, poses) in `scene`: at the object's pose, or
/// the identity without an object.
Placement object_placement(const scene::Scene* scene, double metres_per_unit);

/// The scene at q: `bodies` (name, part robot/gripper/base/obstacle/object, colour, highlight,
/// mesh `positions`/`indices`; robot links in their own frames with a `link` index, the rest in the
/// world frame) and `robot_pose` (the links' world poses at q).
/// @param highlight names of links, obstacles or the object to draw red (e.g. in collision).
/// @throws InvalidArgument if q does not fit the robot.
nlohmann::json scene_json(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const std::vector<std::string>& highlight = {}, int segments = 20);

/// An object model alone, in its own frame (for maps and densities without a scene): a scene_json
/// document with one body and no robot.
nlohmann::json object_json(const grasp::ObjectModel& object, const std::string& source, int segments = 20);

/// World poses of the scene's robot links that have geometry (the order of scene_json's `link`
/// indices), 7 numbers each.
std::vector<double> link_poses(const scene::Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Checks that a density belongs to the scene's object: frame "object", a known length unit, the
/// object named by `fit.object` (when present), and every component mean within `reach` metres of
/// the object's origin.
/// @throws ParseError "<source>: <field>: <what>" naming the first field that does not fit.
void check_density_for_object(const density::DensityDocument& density, const scene::Scene& scene,
                              const std::string& source, double reach = 0.5);

/// The density: `components` (weight, κ, mean `position` and `orientation`, and `axes`, the 3×3
/// matrix, column-major, whose columns are √λᵢ vᵢ of the position covariance, world frame) and
/// `samples` (n poses drawn with `seed`, with their `component`).
nlohmann::json density_json(const density::DensityDocument& density, const std::string& source,
                            const Placement& placement, std::size_t samples, std::uint64_t seed);

/// A graspability map: its poses and `grade` (the quality column).
/// @throws ParseError "<source>: column quality: missing" for a map without grades.
nlohmann::json graspmap_json(const io::PoseTable& map, const std::string& source, const Placement& placement);

/// Poses coloured by `column`: a numeric column gives `kind` "number" and its `values`, except an
/// integer column with at most 10 distinct values (cluster, component), which gives "category" with
/// the integers ascending as `labels`; any other column gives "category", `labels` (distinct texts,
/// first-seen order) and `values` (label indices). `quality` counts as a column.
/// @throws ParseError "<source>: column <name>: not in the file (columns: ...)".
nlohmann::json poses_json(const io::PoseTable& poses, const std::string& source, const std::string& column,
                          const Placement& placement);

/// The runs of a garrt-plan results file, each with its status, planning time, grade and grasp type,
/// the robot's link poses along its path (`t` in [0, 1] by joint-space distance, `poses`), the TCP
/// trace `tcp` and the final TCP pose `goal` (null without a path).
/// @param step_deg largest joint motion between exported frames.
/// @throws ParseError "<source>: <field>: <what>": not a results file, a file for another scene
///         (`scene`), waypoints that do not fit the robot (another count of joints, values that are
///         not finite or outside the joint limits: scene::plan_waypoint()).
nlohmann::json runs_json(const nlohmann::json& results, const std::string& source, const scene::Scene& scene,
                         double step_deg = 2.0);

/// Reads and parses a JSON file. @throws ParseError "<path>: not JSON: ..."; IoError if unreadable.
nlohmann::json read_json(const std::string& path);

}  // namespace garrt::view
