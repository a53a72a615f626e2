#pragma once
/// @file
/// A robot loaded from URDF: links with their collision primitives, joints with axes, origins and
/// limits, and forward kinematics of every link.
///
/// The configuration vector q holds the *active* joints: the non-fixed joints on the path from the
/// root link to the tip link, root first (for the UP6: S, L, U, R, B, T). Revolute joints are in
/// radians, prismatic joints in metres — degrees appear only in files. Non-fixed joints off that
/// path (the gripper's finger slides) are *passive*: they keep a position set with
/// set_passive_position() (URDF `<mimic>` is honoured), so that the model stays a serial chain for
/// kinematics while the fingers still move for collision checking.
///
/// Frames: every pose is expressed in the root link's frame ("base frame"); `base_T_link` maps link
/// coordinates to base coordinates. A URDF joint moves its child by
/// parent_T_child = origin · motion(axis, value), where origin is the joint's `<origin>` and motion a
/// rotation about (revolute) or a translation along (prismatic) the unit `<axis>` in the joint frame
/// (URDF specification, wiki.ros.org/urdf/XML/joint).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::robot {

/// URDF joint types that a RobotModel supports (planar and floating joints are rejected on load).
enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// A joint of the URDF tree.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  ///< index into RobotModel::links()
  int child_link = -1;   ///< index into RobotModel::links()
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent_T_joint at zero motion
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           ///< unit axis in the joint frame
  /// Position limits (rad or m). Continuous joints are planned within ±π (stored here, checked by
  /// within_limits(); IK reports them in (−π, π]); a revolute limit beyond ±100 turns (±200π rad)
  /// is refused on load.
  double lower = 0.0;
  double upper = 0.0;
  double max_velocity = 0.0;  ///< URDF `<limit velocity>` (rad/s or m/s); 0 when not given
  int active_index = -1;      ///< position in q for active joints, −1 otherwise
  int passive_index = -1;     ///< index of the passive position for passive joints, −1 otherwise
  std::string mimic;          ///< URDF `<mimic joint>`: value = multiplier·value(mimic) + offset
  int mimic_index = -1;       ///< index of the mimicked joint in RobotModel::joints(), −1 if none
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
  int line = 0;  ///< line of the `<joint>` element in the URDF (1-based; 0 if unknown)

  bool is_moving() const { return type != JointType::kFixed; }
  bool is_revolute() const { return type == JointType::kRevolute || type == JointType::kContinuous; }
};

/// A link of the URDF tree and its collision geometry (URDF `<collision>`: box, cylinder, sphere,
/// or a mesh file read as a shape::TriangleMesh, checked as a surface).
struct Link {
  std::string name;
  int parent_joint = -1;                 ///< the joint whose child this link is; −1 for the root
  std::vector<shape::Shape> collision;   ///< link_T_shape poses
  int line = 0;                          ///< line of the `<link>` element (1-based; 0 if unknown)
};

/// Options of RobotModel::load() / parse().
struct RobotModelOptions {
  /// Link that ends the kinematic chain. Empty: a link named "tcp", else "tool0", else the only
  /// leaf of the tree; a ParseError asks for a name when none of these exists.
  std::string tip;
  /// Folders searched first for `package://NAME/...` mesh files: each is the package NAME itself or
  /// holds a folder NAME. Then the URDF's folder and its ancestors, then ROS_PACKAGE_PATH's folders.
  std::vector<std::filesystem::path> package_dirs;
  /// Folder that relative mesh file names (and the ancestors searched for packages) start from.
  /// Empty: load() uses the URDF file's folder; parse() refuses a relative mesh file name.
  std::filesystem::path base_directory;
};

/// A serial-chain robot from URDF, with forward kinematics. A value type: copies are independent.
class RobotModel {
 public:
  /// Loads a URDF file with urdfdom.
  /// @throws ParseError "<file>:<line>: <element or field>: <what>" for malformed XML, URDF errors
  ///         reported by urdfdom, unsupported joints, a mesh file that cannot be found or read
  ///         (docs/robot.md, "Mesh collision geometry"), invalid limits (a
  ///         revolute limit beyond ±200π rad among them), an
  ///         unknown tip link, or a URDF that is not a tree (a link that is the child of two
  ///         joints, or a cycle of links cut off from the root: a kinematic loop); IoError if the
  ///         file cannot be read.
  static RobotModel load(const std::filesystem::path& urdf, const RobotModelOptions& options = {});

  /// Parses URDF text; `source` names it in error messages and resolves nothing else.
  /// @throws ParseError as load().
  static RobotModel parse(std::string_view urdf_xml, const std::string& source, const RobotModelOptions& options = {});

  /// The URDF `<robot name>`.
  const std::string& name() const { return name_; }
  /// The file (or source string) the model was read from.
  const std::string& source() const { return source_; }
  /// The mesh files of the links' collision geometry, as found, each once, in the order of the file.
  const std::vector<std::filesystem::path>& mesh_files() const { return mesh_files_; }

  /// Number of active joints, the size of q.
  std::size_t dof() const { return active_.size(); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// The active joints in configuration order.
  const Joint& active_joint(std::size_t i) const { return joints_[static_cast<std::size_t>(active_[i])]; }
  /// Names of the active joints in configuration order.
  std::vector<std::string> active_joint_names() const;

  /// Index of a link, or −1.
  int find_link(std::string_view name) const;
  /// Index of a joint, or −1.
  int find_joint(std::string_view name) const;
  /// Index of a link. @throws InvalidArgument "unknown link 'x' (links: a, b, …)".
  int link_index(std::string_view name) const;

  /// Index of the root link (the base frame).
  int root_link() const { return root_; }
  /// Index of the tip link.
  int tip_link() const { return tip_; }
  const std::string& tip_name() const { return links_[static_cast<std::size_t>(tip_)].name; }
  /// True when link `ancestor` is on the path from the root to `link` (a link is its own ancestor).
  bool is_ancestor(int ancestor, int link) const;

  /// Lower and upper limits of the active joints (±π for continuous joints).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  /// True when q has dof() finite entries within the limits (± tolerance); for continuous joints
  /// the planning limits [−π, π].
  bool within_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance = 0.0) const;
  /// Index of the first active joint outside its limits, or −1 (see within_limits()).
  int first_violated_limit(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance = 0.0) const;

  /// Sets a passive joint (not on the chain) to `value`; joints that mimic it follow.
  /// @throws InvalidArgument for an unknown or active joint, or a value outside the joint's limits.
  void set_passive_position(std::string_view joint, double value);
  /// Current value of a passive joint (mimic applied). @throws InvalidArgument as above.
  double passive_position(std::string_view joint) const;
  /// Sets every passive joint (mimic joints follow their source) to its lower limit.
  void set_passive_to_lower_limits();

  /// Poses of every link in the base frame, indexed like links(). `base_T_link` is resized to
  /// links().size() only if its size differs, so a reused vector makes this allocation-free.
  /// @pre q.size() == dof() (checked by GARRT_ASSERT).
  void forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& base_T_link) const;
  /// Pose of one link in the base frame (walks only the links on its path).
  /// @throws InvalidArgument if q.size() != dof() or the index is out of range.
  Eigen::Isometry3d link_pose(const Eigen::Ref<const Eigen::VectorXd>& q, int link) const;
  /// Pose of the tip link in the base frame.
  Eigen::Isometry3d tip_pose(const Eigen::Ref<const Eigen::VectorXd>& q) const { return link_pose(q, tip_); }

  /// Geometric Jacobian of link `link` at q, 6 × dof, in the base frame: rows 0–2 the linear
  /// velocity of the link origin, rows 3–5 the angular velocity. Columns of joints that are not
  /// ancestors of the link are zero.
  Eigen::MatrixXd jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int link) const;

  /// Base-frame pose of each active joint's frame (origin on the axis) and its axis direction,
  /// for kinematic analysis (OPW parameter extraction).
  void joint_frames(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& base_T_joint,
                    std::vector<Eigen::Vector3d>& base_axis) const;

 /// An empty model (no links, no joints); assign a loaded model to it.
  RobotModel() = default;

 private:
  void finalize(const RobotModelOptions& options);
  [[noreturn]] void fail_unreachable() const;
  double joint_value(const Joint& j, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  Eigen::Isometry3d joint_motion(const Joint& j, double value) const;

  std::string name_;
  std::string source_;
  std::vector<std::filesystem::path> mesh_files_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> order_;   // link indices, parents before children
  std::vector<int> active_;  // joint indices in configuration order
  std::vector<double> passive_values_;
  std::vector<int> passive_joints_;  // joint index per passive index
  int root_ = -1;
  int tip_ = -1;
};

/// t ← t · (the motion of joint j at `value`): a rotation about its axis (revolute, continuous), a
/// translation along it (prismatic), nothing (fixed). Rotations about ±x, ±y, ±z (the usual URDF
/// axes) skip the products with zero entries of the rotation matrix.
void apply_joint_motion(const Joint& j, double value, Eigen::Isometry3d& t);

/// "" when the root → tip chain has exactly six revolute (or continuous) joints, the arms the
/// planner handles; otherwise why not ("the chain base_link -> tcp has 5 moving joints (…); …").
std::string why_not_six_revolute(const RobotModel& model);

/// Degrees to radians for revolute active joints, metres unchanged for prismatic ones: how joint
/// values written in files ("angles in degrees") become a configuration.
Eigen::VectorXd from_file_units(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& values);
/// Radians to degrees for revolute active joints (the inverse of from_file_units()).
Eigen::VectorXd to_file_units(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace garrt::robot
