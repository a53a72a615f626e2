#pragma once
/// @file
/// The mug of the thesis's experiments (thesis §4.3.1, Figure 4.2) as a parametric solid: a
/// cylindrical body open at the top and a handle that is part of a torus.
///
/// Object frame: origin at the centre of the bottom face, z up the body axis, the handle on the +x
/// side in the x–z plane. Metres. The body is the set {r ≤ R, 0 ≤ z ≤ H} minus the cavity
/// {r < R − wall, z > bottom}, r = √(x² + y²). The handle is a tube of radius `tube_radius` around
/// the arc of radius `major_radius` centred at (centre_x, 0, centre_z), swept between the two
/// points where the arc crosses the middle of the wall (r = R − wall/2), so that its flat ends are
/// buried in the wall; the arc bulges towards +x.
///
/// The default dimensions are those of a standard 0.3 l mug (outer Ø 82 mm, 95 mm tall, 4 mm wall,
/// 6 mm bottom, brim-full volume 0.38 l), an estimate: the thesis's Figure 4.2 is not in the text
/// we have.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::grasp {

/// Dimensions of a Mug (metres; see the file comment for their meaning).
struct MugDimensions {
  double outer_radius = 0.041;
  double height = 0.095;
  double wall = 0.004;
  double bottom = 0.006;
  double handle_centre_x = 0.039;
  double handle_centre_z = 0.050;
  double handle_major_radius = 0.030;
  double handle_tube_radius = 0.005;
  /// Tessellation of mesh(): segments around the body, along the handle arc, around the tube.
  int body_segments = 64;
  int handle_segments = 24;
  int tube_segments = 12;
};

/// A mug: validated dimensions, exact point membership, and closed triangle meshes for collision
/// checking and rendering. A small value type.
class Mug {
 public:
  /// @throws InvalidArgument "garrt::grasp::Mug: <field>: <what>" when a dimension is not finite
  ///         and positive, wall ≥ outer_radius, bottom ≥ height, the handle does not meet the
  ///         wall's mid-surface, touches the body between its ends (no finger gap), or leaves the
  ///         body's height range; or a segment count is below 3.
  explicit Mug(const MugDimensions& dimensions = {}, std::string name = "mug");

  const MugDimensions& dimensions() const { return d_; }
  const std::string& name() const { return name_; }
  double inner_radius() const { return d_.outer_radius - d_.wall; }
  /// Half-angle φ_e of the handle arc: the arc runs over φ ∈ [−φ_e, φ_e], measured in the x–z plane
  /// from +x towards +z about the arc centre.
  double handle_half_angle() const { return handle_half_angle_; }
  /// Point of the handle's centre line at arc angle φ (object frame).
  Eigen::Vector3d handle_point(double phi) const;
  /// Largest x of the handle's surface (its outermost point, on the x axis of the arc).
  double handle_reach() const { return d_.handle_centre_x + d_.handle_major_radius + d_.handle_tube_radius; }

  /// True when p (object frame) lies in the material of the body or the handle (boundary included).
  /// Exact for the parametric solid, not for the tessellated mesh.
  bool contains(const Eigen::Vector3d& p_object) const;
  /// True when p is inside the cavity (r < inner radius, bottom < z ≤ height).
  bool in_cavity(const Eigen::Vector3d& p_object) const;

  /// Closed, outward-oriented mesh of the body (object frame).
  shape::TriangleMesh body_mesh() const;
  /// Closed, outward-oriented mesh of the handle tube with flat end caps (object frame).
  shape::TriangleMesh handle_mesh() const;
  /// Body and handle as separate meshes (object frame): what the collision world registers.
  std::vector<shape::Shape> collision_shapes() const;

  /// Volume of the material of the parametric body, π R² H − π (R − wall)² (H − bottom).
  double body_volume() const;
  /// Volume of the tessellated body mesh: the exact value for regular n-gon cross-sections,
  /// (n/2)·sin(2π/n)·[R² H − (R − wall)² (H − bottom)], n = body_segments.
  double body_mesh_volume_expected() const;
  /// Bounds of the material (object frame).
  Eigen::AlignedBox3d bounds() const;

 private:
  MugDimensions d_;
  std::string name_;
  double handle_half_angle_ = 0.0;
};

/// Reads an object model file ("format: garrt-object", "type: mug"; docs/scenes.md).
/// @throws ParseError "<file>:<line>: <field>: <what>"; IoError if it cannot be read.
Mug read_mug(const std::filesystem::path& path);

}  // namespace garrt::grasp
