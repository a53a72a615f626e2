#pragma once
/// @file
/// Collision checking of a robot against its environment and itself, on FCL (Pan, Chitta,
/// Manocha, "FCL: A general purpose library for collision and proximity queries", ICRA 2012).
///
/// Every collision primitive of every link becomes an FCL object in a dynamic AABB-tree broadphase
/// (fcl::DynamicAABBTreeCollisionManager); the environment (obstacles and the object) sits in a
/// second one. A query places the links by forward kinematics, refits the robot's tree, and runs
/// robot-vs-environment and robot-vs-robot broadphase, with exact narrowphase tests on the pairs
/// whose boxes overlap. FCL is hidden behind a pimpl: this header needs only Eigen.
///
/// Self-collision skips *allowed* pairs: links on the same rigid body (joined by fixed joints),
/// links joined by one joint (adjacent; links without geometry are looked through), and pairs that
/// already collide at q = 0 with the passive joints at their current values or at their lower
/// limits (the fingers touch when closed). More pairs can be allowed with allow().
///
/// Contact semantics: shapes that touch count as colliding for box–box, sphere–sphere and
/// sphere–box pairs (FCL's closed-form tests); pairs solved by GJK (cylinders, meshes) decide a
/// touching pair within ~1e-9 m either way. Use CollisionOptions::padding for a safety margin.

#include <Eigen/Core>
#include <cstdint>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "garrt/robot/robot_model.hpp"
#include "garrt/shape/shape.hpp"

namespace garrt::scene {

struct Scene;

/// Settings of a CollisionWorld.
struct CollisionOptions {
  /// Every robot primitive is grown by this margin (m) on every side: boxes by 2·padding per edge,
  /// cylinder radius and half-length and sphere radius by padding. A conservative margin: the grown
  /// shape contains the true one's `padding`-neighbourhood.
  double padding = 0.0;
};

/// A colliding pair: link names, or a link name and an obstacle/object name.
struct Contact {
  std::string first;
  std::string second;
};

/// Two collision shapes: robot shape `robot` (the links' collision shapes numbered in link order,
/// then in their order within the link) against environment shape `other` (environment_shapes()
/// numbered in object order, then within the object), or against robot shape `other` when
/// `other_is_robot`.
struct ShapePair {
  std::uint32_t robot = 0;
  std::uint32_t other = 0;
  bool other_is_robot = false;
};

/// The closest pair of a clearance query.
struct Proximity {
  double distance = 0.0;       ///< m; 0 when in collision
  std::string first, second;   ///< the pair's names ("" when nothing to compare)
  Eigen::Vector3d point_first = Eigen::Vector3d::Zero();   ///< world frame
  Eigen::Vector3d point_second = Eigen::Vector3d::Zero();  ///< world frame
};

/// A robot, its base pose, and static environment objects, checked with FCL. Queries mutate FCL's
/// internal state, so one world must not be queried from two threads at once; copies are
/// independent (a copy rebuilds its FCL objects). A moved-from world may only be assigned to or
/// destroyed: every other member function (and copying it) throws InvalidArgument ("... the world
/// was moved from").
///
/// Every query taking q (in_collision, pairs_in_collision, contacts, clearance, closest,
/// link_poses) throws InvalidArgument if q.size() != model().dof() or q has a non-finite entry.
class CollisionWorld {
 public:
  /// @param model the robot (copied); @param world_T_base where its base sits in the world.
  /// @throws InvalidArgument for a non-finite base pose, a negative padding, or a padding with a
  ///         robot link of mesh geometry (a mesh cannot be grown).
  CollisionWorld(robot::RobotModel model, const Eigen::Isometry3d& world_T_base, const CollisionOptions& options = {});
  /// The world of a scene: its robot (gripper opening applied), obstacles, and object.
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Adds a static environment object made of shapes placed in the world frame.
  /// @throws InvalidArgument for an empty or duplicate name (links included) or an invalid shape.
  void add_environment(const std::string& name, const std::vector<shape::Shape>& world_shapes);

  /// Allows (or forbids again) contact between two named bodies: two links, or a link and an
  /// environment object. @throws InvalidArgument for unknown names or two environment objects.
  void allow(std::string_view a, std::string_view b, bool allowed = true);
  /// Whether contact between the two named bodies is ignored.
  bool is_allowed(std::string_view a, std::string_view b) const;
  /// The allowed pairs of links with geometry, each once as (smaller name, larger name), sorted.
  std::vector<std::pair<std::string, std::string>> allowed_link_pairs() const;

  const robot::RobotModel& model() const;
  const Eigen::Isometry3d& world_T_base() const;
  /// Names of the environment objects, in the order added.
  std::vector<std::string> environment_names() const;
  /// The world-frame shapes of environment object e (index in environment_names()).
  /// @throws InvalidArgument for an index out of range.
  const std::vector<shape::Shape>& environment_shapes(std::size_t e) const;
  /// The settings the world was built with (its padding).
  const CollisionOptions& options() const;

  /// True when the robot at q touches the environment or itself (allowed pairs excepted). Each pair
  /// goes to FCL's narrow phase in one order, the robot shape first and the lower robot shape first
  /// (FCL's GJK can answer differently in the two orders at a grazing contact), so the answer
  /// depends on q only, not on the broadphase's traversal.
  /// @throws InvalidArgument if q.size() != model().dof() or q is not finite.
  bool in_collision(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// FCL on the given shape pairs only: true when one of them touches at q. Allowed pairs are not
  /// looked up (pass pairs that matter); the same answer as in_collision() when every other
  /// non-allowed pair is known to be apart (a broad phase's undecided pairs, SphereChecker).
  /// Counts as one query of collision_checks(). @throws InvalidArgument for a wrong q size, a
  /// non-finite q or a shape index out of range.
  bool pairs_in_collision(const Eigen::Ref<const Eigen::VectorXd>& q, const ShapePair* pairs, std::size_t n);
  /// Every colliding pair at q (first the robot–environment pairs, then self-collisions).
  std::vector<Contact> contacts(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// Smallest distance (m) between non-allowed pairs at q; 0 when in collision, +∞ when there is
  /// no pair to compare.
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// The closest non-allowed pair at q, with its witness points.
  Proximity closest(const Eigen::Ref<const Eigen::VectorXd>& q);

  /// Number of in_collision() and pairs_in_collision() queries so far.
  std::size_t collision_checks() const;

  /// World poses of every link at q (forward kinematics composed with world_T_base).
  void link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& world_T_link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace garrt::scene
