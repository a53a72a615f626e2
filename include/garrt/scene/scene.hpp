#pragma once
/// @file
/// The scene file (docs/scenes.md): a robot with its base pose and gripper, a start configuration, the
/// object to grasp with its density and graspability map, and box / cylinder / sphere / mesh obstacles.
///
/// Paths are relative to the scene file; lengths in metres, angles in degrees (joint values of
/// prismatic joints in metres). Every field is validated on read, and an error names the file, the
/// line and the field: "env3.yaml:14: obstacles[1].box[2]: must be > 0". The start configuration
/// must lie within the joint limits and, unless SceneLoadOptions::check_start is off, be free of
/// collision. docs/scenes.md describes the format and the five shipped scenes.
///
/// ```yaml
/// format: garrt-scene          # optional, with version: 1
/// robot: { urdf: ../robots/up6/up6.urdf, base: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, tip: tcp }
/// gripper: { model: ../robots/up6/gripper.yaml, opening: 0.06 }
/// start: [0, 0, 0, 0, -90, 0]
/// object: { name: mug, model: ../objects/mug/mug.yaml, pose: { xyz: [0.85, 0, 0.4], rpy: [0, 0, 90] },
///           density: ../objects/mug/density.json, graspmap: ../objects/mug/graspmap.csv }
/// obstacles:
///   - { name: table, box: [0.8, 1.2, 0.04], pose: { xyz: [0.95, 0, 0.38] } }
///   - { name: post, cylinder: { radius: 0.03, length: 0.3 }, pose: { xyz: [0.9, 0.2, 0.55] } }
///   - { name: ball, sphere: { radius: 0.05 }, pose: { xyz: [0.7, -0.3, 0.45] }, colour: "#8080ff" }
///   - { name: bracket, mesh: bracket.stl, units: mm, pose: { xyz: [0.9, -0.3, 0.42] } }
/// collision: { padding: 0.0 }
/// ```

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/grasp/gripper.hpp"
#include "garrt/grasp/mug.hpp"
#include "garrt/grasp/object.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/shape/shape.hpp"

namespace garrt::scene {

/// A static obstacle; shape.pose is world_T_shape.
struct Obstacle {
  std::string name;
  shape::Shape shape;
  std::string colour;  ///< "#rrggbb" for pictures, or empty (the default wood colour)
  int line = 0;        ///< line of its entry in the scene file
  std::filesystem::path mesh_path;  ///< the mesh file of a mesh obstacle (resolved), else empty
};

/// The object to grasp.
struct SceneObject {
  std::string name;
  std::filesystem::path model_path;     ///< object model file (resolved against the scene's directory)
  std::filesystem::path density_path;   ///< grasp-affordance density JSON, or empty (not checked here)
  std::filesystem::path graspmap_path;  ///< graspability map CSV, or empty (not checked here)
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  grasp::ObjectModel model;  ///< the parametric mug or a mesh (grasp/object.hpp)
};

/// A loaded, validated scene.
struct Scene {
  std::filesystem::path source;          ///< the scene file
  std::string sha256;                    ///< SHA-256 of the scene file's text (garrt-plan's results record it)
  std::string name;                      ///< `name:` or the file stem
  std::filesystem::path urdf_path;
  robot::RobotModel robot;               ///< gripper opening already applied
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd start;                 ///< radians (m for prismatic joints)
  int start_line = 0;
  std::optional<grasp::Gripper> gripper;
  std::filesystem::path gripper_path;
  double gripper_opening = 0.0;          ///< m
  std::optional<SceneObject> object;
  std::vector<Obstacle> obstacles;
  CollisionOptions collision;
  /// `collision.allow`: pairs of bodies (links, obstacles, the object) whose contact is allowed.
  std::vector<std::pair<std::string, std::string>> allowed_contacts;

  /// The object's collision shapes in the world frame (empty without an object).
  std::vector<shape::Shape> object_world_shapes() const;
};

/// Every file the scene names, as (what it is, path): the scene file, robot.urdf, gripper.model,
/// object.model and the mesh it names, object.density and object.graspmap when given (named, read
/// by the planner), each mesh obstacle's file — what a tool's outputs must not replace
/// (tools/tool_common.hpp, check_not_inputs).
std::vector<std::pair<std::string, std::string>> scene_files(const Scene& scene);

/// Options of load_scene().
struct SceneLoadOptions {
  /// Reject a start configuration in collision (the message names the colliding pair).
  bool check_start = true;
  /// Reject a robot that is not an arm of six revolute joints in series (what planning needs);
  /// off for test rigs such as a one-joint slider.
  bool require_arm = true;
};

/// Reads and validates a scene file.
/// @throws ParseError "<file>:<line>: <field>: <what>" for any invalid field, a referenced file that
///         cannot be read or parsed (the message names both files), a start outside the limits or in
///         collision; IoError if the scene file itself cannot be read.
Scene load_scene(const std::filesystem::path& path, const SceneLoadOptions& options = {});

/// As load_scene() for YAML text; relative paths resolve against source's directory.
Scene parse_scene(std::string_view yaml, const std::filesystem::path& source, const SceneLoadOptions& options = {});

/// "" when `q` (radians; metres for prismatic joints) is within the robot's joint limits (to 1e-12),
/// else "<joint> = <value> is outside its limits [<lower>, <upper>]" in file units, for messages.
/// @throws InvalidArgument if q.size() != model.dof() (the message names both sizes).
std::string limit_violation(const robot::RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Joint values for `model` from comma- or space-separated numbers in file units (degrees for
/// revolute joints, metres for prismatic ones), e.g. "0,0,0,0,-90,0".
/// @throws InvalidArgument "<what>: ..." for a wrong count ("<what>: expected 6 joint values, got
///         3"), an empty value between commas ("0,0,0,0,0,0,"), and, naming the joint, a non-number
///         ("<what>: joint_s: not a number: 'nan'"; a value beyond the joint count is left to the
///         count message) or a value outside the limits ("<what>: joint_t = 351 deg is outside ...").
Eigen::VectorXd parse_joint_values(std::string_view text, const robot::RobotModel& model, const std::string& what);

}  // namespace garrt::scene
