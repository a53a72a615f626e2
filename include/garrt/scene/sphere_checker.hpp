#pragma once
/// @file
/// A conservative broad-phase collision test of a CollisionWorld: every robot collision shape is
/// covered by balls whose union contains it, and the balls are tested against the environment's
/// primitives (boxes, cylinders, spheres; a mesh by the boxes of its triangle clusters) and against
/// the balls of the other links, several states at a time (structure-of-arrays loops over the
/// states of a batch).
///
/// The verdict of a state is
/// - kFree: no ball of a non-allowed pair overlaps (a tolerance of 1e-6 m added to every ball):
///   then no robot shape touches the environment or another link, so FCL reports no collision;
/// - kCollision: the centre of a ball, which lies inside its robot primitive (box, cylinder,
///   sphere; not a mesh, whose FCL model is its surface), lies deeper than 1e-6 m inside an
///   environment primitive of a non-allowed pair: the two solids overlap, so FCL reports one;
/// - kUnknown: anything else; ask FCL (CollisionWorld::in_collision()).
/// So whatever FCL says of a state, the verdict never is kFree when FCL says "in collision"
/// (tests/scene/test_sphere_checker.cpp checks it on random configurations of every scene).
///
/// Covering (covering_balls()): a box is split into a grid of cells, each inside the ball through
/// its corners, refining the longest cell edge until ball radius − smallest cell half-edge ≤
/// max_excess or the ball cap is reached; a cylinder longer than its radius by a chain of balls
/// along its axis (each slice inside the ball through its rims, radial excess ≤ max_excess), a
/// wider one by the cells of its bounding prism's grid that meet it; a sphere by itself; a mesh by
/// the grid of its vertices' bounding box. Robot shapes are first grown by the world's padding
/// exactly as CollisionWorld grows them.
///
/// Test order, coarse to fine, each level skipped when the level above clears every state of the
/// batch: axis-aligned bounds of a shape's bounding ball over the batch against the part's bounds;
/// the shape's bounding ball; clusters of up to 8 consecutive balls (bounds, then bounding ball);
/// the balls. Every kernel runs all kBatch lanes (a smaller batch repeats its last state) as Eigen
/// arrays, so its loops have a fixed trip count and run on SIMD packets. For each state the test
/// notes the shape pairs it could not clear (undecided_pairs(), at most kMaxUndecided), so that FCL
/// needs to look at those pairs only (CollisionWorld::pairs_in_collision()); a batch stops early
/// when every state is in collision or has more undecided pairs than that.
/// Not thread-safe (scratch buffers); one checker per thread, like CollisionWorld.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "garrt/scene/collision_world.hpp"
#include "garrt/shape/shape.hpp"

namespace garrt::scene {

/// A ball: centre (in some frame) and radius (m); `centre_inside`: the centre lies in the solid it
/// covers (false for some cells of a wide cylinder and for every ball of a mesh).
struct Ball {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  bool centre_inside = true;
};

/// Balls whose union contains `geometry` (in its own frame), as described in the file comment.
/// @throws InvalidArgument for an invalid geometry, max_excess ≤ 0 or max_balls < 1.
std::vector<Ball> covering_balls(const shape::Geometry& geometry, double max_excess, int max_balls);

/// Outcome of the broad test of one state.
enum class BroadVerdict : std::uint8_t { kFree, kCollision, kUnknown };

/// Settings of a SphereChecker.
struct SphereCheckerOptions {
  double max_excess = 0.01;      ///< m, see covering_balls()
  int max_balls_per_shape = 48;  ///< cap of covering_balls() per robot shape
  int mesh_leaf_triangles = 16;  ///< triangles per box of an environment mesh
};

/// The broad test of one CollisionWorld (its robot, padding, environment and allowed pairs as they
/// are when the checker is built; later add_environment()/allow() calls are not seen).
class SphereChecker {
 public:
  /// Largest number of states classified together.
  static constexpr std::size_t kBatch = 8;
  /// Most undecided shape pairs noted per state (undecided_pairs()).
  static constexpr std::size_t kMaxUndecided = 4;

  explicit SphereChecker(const CollisionWorld& world, const SphereCheckerOptions& options = {});
  ~SphereChecker();
  SphereChecker(const SphereChecker&) = delete;
  SphereChecker& operator=(const SphereChecker&) = delete;
  SphereChecker(SphereChecker&&) noexcept;
  SphereChecker& operator=(SphereChecker&&) noexcept;

  /// Verdict of one state. @throws InvalidArgument if q.size() != dof or q is not finite.
  BroadVerdict classify(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// Verdicts of the columns of `states` (dof × n, n ≤ kBatch) into out[0..n).
  /// @throws InvalidArgument for a wrong row count, n > kBatch or a non-finite state.
  void classify(const Eigen::Ref<const Eigen::MatrixXd>& states, BroadVerdict* out);
  /// Verdicts of joint-space boxes: lane k is the box states.col(k) ± half_widths.col(k) (rad,
  /// every entry ≥ 0). Each ball is grown by how far its centre can move within the box (travel();
  /// for a pair of robot shapes, by the joints that move one against the other only). kFree: every
  /// configuration of the box is free (FCL reports no collision anywhere in it); kCollision: the
  /// centre configuration states.col(k) collides; kUnknown otherwise (undecided_pairs() as for a
  /// state: FCL on them gives the centre configuration's answer). Zero widths: classify(states, out).
  /// @throws InvalidArgument as classify(), or for half-widths of another shape, below 0 or not finite.
  void classify(const Eigen::Ref<const Eigen::MatrixXd>& states, const Eigen::Ref<const Eigen::MatrixXd>& half_widths,
                BroadVerdict* out);
  /// The verdict of the robot shapes that ride rigidly with link `link` (those placed by the same
  /// active joint: below the last joint, the tool and its gripper) against the environment at q;
  /// self pairs are not looked at. kCollision: one of them certainly touches the environment, so q
  /// collides; kFree: none of them does; kUnknown: undecided_pairs(0, …) names the pairs for FCL. These
  /// shapes sit at the same world poses at every q that puts `link` at one pose (every IK solution
  /// of a tip pose), so one answer serves all of them (PlanningContext::tool_in_collision()).
  /// @throws InvalidArgument if q.size() != dof, q is not finite or for a link index out of range.
  BroadVerdict classify_rigid_with(const Eigen::Ref<const Eigen::VectorXd>& q, int link);
  /// A bound (m) on how far any ball centre moves between q and q + d for every d with
  /// |d_i| ≤ |dq_i|, whatever q: Σ_i arm_i · |dq_i|, arm_i bounding a centre's distance to joint i's
  /// axis through the chain of joint origins (each link-to-link offset rigid; no sampling).
  /// @throws InvalidArgument if dq.size() != dof.
  double travel(const Eigen::Ref<const Eigen::VectorXd>& dq) const;

  /// After classify(): the shape pairs (numbered as in ShapePair) that the broad test could not
  /// clear in batch lane `lane`, a state whose verdict was kUnknown; n = their number, at most
  /// kMaxUndecided. `complete` (if given) tells whether these are all of them: then every other
  /// non-allowed pair is apart at that state, and CollisionWorld::pairs_in_collision() on these
  /// gives in_collision(); otherwise a collision among them is one, and their absence decides
  /// nothing. Meaningless for lanes whose verdict was not kUnknown.
  /// @throws InvalidArgument for lane ≥ kBatch.
  const ShapePair* undecided_pairs(std::size_t lane, std::size_t& n, bool* complete = nullptr) const;

  /// Number of robot balls (all shapes).
  std::size_t ball_count() const;
  /// The robot's balls at q in the world frame, with the index of their link.
  /// @throws InvalidArgument if q.size() != dof or q is not finite.
  void world_balls(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Ball>& balls, std::vector<int>& links) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A state checked by a SphereChecker first and by the CollisionWorld's FCL only when the broad
/// test cannot decide (only on the pairs it left undecided): the same answer as
/// world.in_collision(q). Counts the FCL fallbacks.
bool in_collision_broad_first(SphereChecker& checker, CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& q,
                              std::size_t* fcl_calls = nullptr);

/// FCL's answer for lane `lane` of the checker's last classify(), whose verdict was kUnknown, at its
/// state q: pairs_in_collision() on the lane's noted undecided pairs, then, when those are free but
/// were not all (more than kMaxUndecided), in_collision(). The world must be the one the checker
/// was built from.
bool fcl_undecided(const SphereChecker& checker, CollisionWorld& world, std::size_t lane,
                   const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace garrt::scene
