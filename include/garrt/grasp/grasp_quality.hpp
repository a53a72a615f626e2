#pragma once
/// @file
/// An analytic grasp-quality measure for the parallel-jaw gripper on the parametric mug
/// (docs/graspmap.md, "The measure"): a grade in [0, 1] for a TCP pose in the object frame.
///
/// The measure, in four steps (all geometry against the exact parametric solid of Mug, never its mesh):
///  1. **Open gripper.** The palm box and both finger boxes at the pre-grasp opening must not meet
///     the mug: each box is tested against the mug's signed distance function (SDF) by recursive
///     subdivision (a cell whose centre is farther from the mug than its half-diagonal is free);
///     a box closer than `collision_tolerance` counts as touching, i.e. as a collision.
///  2. **Closing.** Each pad sweeps from y = ±opening/2 towards the TCP's y = 0 plane. The pad
///     rectangle (inset by `pad_margin`) is sampled by a grid of rays through the TCP's line
///     (u = x = 0, v = z = 0), at most `ray_spacing` apart, cast along the closing direction and
///     sphere-traced against the exact SDF. The pad stops at the first material: its contact depth
///     t₀ is the smallest hit distance. A pad none of whose rays meets material before y = 0
///     "misses". The pad is compliant by δ = `patch_tolerance`: every ray whose hit lies at
///     t ≤ t₀ + δ presses with weight w = (δ − (t − t₀))/δ (an elastic-foundation pad); the contact
///     point is the weighted mean of those hits and the contact normal the normalised weighted mean
///     of their outward surface normals (SDF gradient). Every contact therefore lies on the pad.
///  3. **Antipodal score.** The jaws push along the closing line ±y_T. With α_L the angle between
///     the left contact's normal and +y_T, α_R that between the right one's and −y_T, and μ the
///     friction coefficient, each contact keeps the share m_i = max(0, 1 − tan α_i / μ) of its
///     friction unused when it holds a force along the closing line (0 at the edge of the friction
///     cone, half-angle atan μ), and
///        antipodal = √(m_L · m_R).
///     The tangent form is the physical margin (friction needed / friction available); the
///     geometric mean keeps a one-sided failure at 0 while staying on the scale of one contact.
///  4. **Centring.** With m the contact midpoint in the TCP frame,
///        centring = exp(−½[(m_x / σ_w)² + (m_z / σ_l)²]),
///     σ_w = `centring_width` (across the pad), σ_l = `centring_length` (along the approach axis,
///     measured from the TCP, the point the grasp is aimed at).
///  quality = antipodal × centring ∈ [0, 1].
///
/// Type (from where the contacts lie): kHandle when both contacts are on the handle; kRim when one
/// contact is on the cavity side of the wall (one jaw inside the cup); kBody otherwise.
///
/// Mesh objects (MeshObject, docs/graspmap.md "Any mesh"): the same four steps against the mesh's
/// closed surface instead of the mug's SDF — step 1 tests each box (grown by
/// `collision_tolerance`) against the triangles (separating axes on an AABB tree) and its centre
/// for being inside the solid; step 2 casts the same ray grid against the triangles (exact first
/// hits; the normal of a hit is its triangle's outward normal); steps 3 and 4 are unchanged. The
/// type is the surface region of the contacts (MeshObject::region_names): the region's name when
/// both contacts lie in one region, else the two names sorted and joined by "/".
///
/// Symmetry: the mug is symmetric under y → −y and the jaws are identical, so for S = diag(1, −1, 1)
/// the pose (S p, S R S) grades as (p, R); the computation is arranged so that this holds to
/// rounding (the sample grids are symmetric in the TCP's y).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/grasp/gripper.hpp"
#include "garrt/grasp/mug.hpp"
#include "garrt/grasp/object.hpp"

namespace garrt::grasp {

namespace internal {
class MeshSolid;  // src/grasp/mesh_solid.hpp
}

/// How a grasp holds the mug: by the handle; with both jaws on the outside of the body; or
/// pinching the wall at the rim (one jaw inside the cup). kNone for a failed grasp.
enum class GraspType { kNone, kHandle, kBody, kRim };

/// "none", "handle", "body", "rim".
std::string_view to_string(GraspType type);
/// Inverse of to_string(). @throws InvalidArgument for any other text.
GraspType grasp_type_from_string(std::string_view text);

/// Parameters of the measure (metres, radians). Defaults are those used for the shipped maps.
struct QualityOptions {
  double friction = 0.5;             ///< Coulomb friction coefficient μ at the pads (> 0)
  double pre_grasp_opening = -1.0;   ///< m; < 0 means the gripper's stroke (100 mm)
  double centring_width = 0.010;     ///< σ_w, m: Gaussian scale of the contact midpoint's offset across the pad
  double centring_length = 0.025;    ///< σ_l, m: Gaussian scale of its offset from the TCP along the approach axis
  double pad_margin = 0.001;         ///< m: the pad rectangle is inset by this before sampling it with rays
  double ray_spacing = 0.0025;       ///< m: largest spacing of the pad's ray grid (both directions)
  double patch_tolerance = 0.002;    ///< m: pad compliance δ: hits up to δ behind the first contact press on the pad
  double collision_tolerance = 0.0005;  ///< m: open-gripper boxes closer than this to the mug collide
  double trace_tolerance = 1e-6;     ///< m: sphere tracing stops when the SDF is below this
};

/// The grade of one grasp and how it came about.
struct GraspGrade {
  double quality = 0.0;  ///< in [0, 1]
  GraspType type = GraspType::kNone;
  /// Empty when quality > 0, else why it is 0: "open gripper collides with the mug (palm)" /
  /// "(finger)", "a jaw misses the mug", "both jaws miss the mug", "contact outside the friction
  /// cone", "contacts far from the pad centre".
  std::string reason;
  std::string region;  ///< mesh objects: the contacts' surface region (the map's type column); empty for the mug
  double antipodal = 0.0, centring = 0.0;  ///< the two factors (0 when not reached)
  double closed_opening = 0.0;             ///< m, pad distance at contact
  Eigen::Vector3d contact_left = Eigen::Vector3d::Zero(), contact_right = Eigen::Vector3d::Zero();  ///< object frame, m
  Eigen::Vector3d normal_left = Eigen::Vector3d::Zero(), normal_right = Eigen::Vector3d::Zero();    ///< outward surface normals
};

/// The grasp-quality measure of the file comment, for one mug and one gripper. Immutable after
/// construction, so grade() may be called from several threads at once.
class GraspQuality {
 public:
  /// @throws InvalidArgument "garrt::grasp::GraspQuality: <field>: ..." when an option is not
  ///         finite or out of range (friction ≤ 0, scales ≤ 0, an opening above the stroke, a margin
  ///         that leaves no pad, a ray spacing ≤ 0 or below 0.1 mm).
  GraspQuality(Mug mug, Gripper gripper, QualityOptions options = {});
  /// The measure on a closed mesh object (see "Mesh objects" in the file comment).
  GraspQuality(MeshObject mesh, Gripper gripper, QualityOptions options = {});
  /// The mug's or the mesh's measure, as the object is.
  GraspQuality(const ObjectModel& object, Gripper gripper, QualityOptions options = {});

  /// Grades the TCP pose object_T_tcp (metres, object frame; approach +z, closing ±y).
  /// @throws InvalidArgument if the pose is not finite.
  GraspGrade grade(const Eigen::Isometry3d& object_T_tcp) const;
  double quality(const Eigen::Isometry3d& object_T_tcp) const { return grade(object_T_tcp).quality; }

  /// Signed distance (m) from p (object frame) to the mug's material: negative inside, exact
  /// outside the body and the handle's arc; a lower bound near the handle's buried end caps.
  double signed_distance(const Eigen::Vector3d& p_object) const;
  /// Outward unit normal of the SDF at p (central differences, 1e-7 m).
  Eigen::Vector3d normal(const Eigen::Vector3d& p_object) const;

  /// @throws InvalidArgument for a mesh object.
  const Mug& mug() const;
  bool is_mesh() const { return mesh_ != nullptr; }
  /// @throws InvalidArgument for the mug.
  const MeshObject& mesh_object() const;
  /// The name in messages: "mug" or "object".
  const char* object_word() const { return mesh_ ? "object" : "mug"; }
  const Gripper& gripper() const { return gripper_; }
  const QualityOptions& options() const { return options_; }
  /// The pre-grasp opening actually used (m).
  double opening() const { return opening_; }

 private:
  struct BoxTcp {
    Eigen::Vector3d centre, half;
  };
  struct PadHit;
  bool box_collides(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, const BoxTcp& box) const;
  bool trace_pad(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, double side, PadHit& hit) const;
  double handle_distance(const Eigen::Vector3d& p) const;
  double body_distance(const Eigen::Vector3d& p) const;
  bool on_handle(const Eigen::Vector3d& p) const;
  bool mesh_box_collides(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, const BoxTcp& box) const;
  bool trace_pad_mesh(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, double side, PadHit& hit) const;
  void classify(GraspGrade& g, const PadHit& left, const PadHit& right) const;
  void setup();

  Mug mug_;
  Gripper gripper_;
  QualityOptions options_;
  double opening_ = 0.0;
  BoxTcp boxes_[3];
  std::vector<double> ray_u_, ray_v_;  // pad grid (TCP x and z)
  double cos_half_angle_ = 0.0, sin_half_angle_ = 0.0;
  std::shared_ptr<const MeshObject> mesh_;             // set for a mesh object
  std::shared_ptr<const internal::MeshSolid> solid_;     // its AABB tree
};

}  // namespace garrt::grasp
