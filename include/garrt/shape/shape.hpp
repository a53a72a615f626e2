#pragma once
/// @file
/// Geometric primitives shared by robot links, obstacles, the object and the gripper: boxes,
/// cylinders, spheres and closed triangle meshes, each placed by a pose in some frame.
///
/// Conventions (those of URDF): a Box is centred on its frame with full edge lengths `size`; a
/// Cylinder is centred on its frame with its axis along z; a Sphere is centred on its frame.
/// Lengths are in metres. These are plain value types with no dependency beyond Eigen, so that
/// grasp grading and rendering can use them without FCL.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace garrt::shape {

/// Axis-aligned box centred on its frame; `size` holds the full edge lengths along x, y, z.
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// Solid cylinder centred on its frame, axis along z, spanning z in [−length/2, length/2].
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
};

/// Solid ball centred on its frame.
struct Sphere {
  double radius = 0.0;
};

/// A triangle mesh: vertices and counter-clockwise triangles (outward normals by the right-hand
/// rule) indexing them. Collision checking treats it as a triangle soup (its surface); volume()
/// and is_closed() are meaningful for closed meshes.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  /// Appends `other`, transformed by `t`, to this mesh.
  void append(const TriangleMesh& other, const Eigen::Isometry3d& t = Eigen::Isometry3d::Identity());
  /// Enclosed volume by the divergence theorem, Σ v0·(v1×v2)/6: exact for a closed, consistently
  /// oriented mesh (positive when the normals point outwards).
  double volume() const;
  /// True when every edge is shared by exactly two triangles with opposite orientations (a closed,
  /// consistently oriented 2-manifold).
  bool is_closed() const;
  /// Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
};

/// One of the primitives or a mesh.
using Geometry = std::variant<Box, Cylinder, Sphere, TriangleMesh>;

/// The visitor of a Geometry from one lambda per alternative:
/// `std::visit(Overloaded{[](const Box&) {...}, [](const Cylinder&) {...}, ...}, geometry)`.
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

/// A geometry placed in a frame: `pose` is frame_T_shape (the shape's centre frame expressed in
/// the frame that owns the shape: a link frame, the world, the object frame).
struct Shape {
  Geometry geometry;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// "box 0.05 x 0.1 x 0.2", "cylinder r 0.03 l 0.3", "sphere r 0.1", "mesh 1536 triangles".
std::string describe(const Geometry& geometry);

/// Checks a primitive's dimensions: every length finite and > 0, a mesh non-empty with valid
/// indices. @returns an empty string when valid, else the reason ("box size must be > 0").
std::string validate(const Geometry& geometry);

/// Triangle mesh of a geometry in its own frame: boxes exactly (12 triangles), cylinders as
/// `segments`-gon prisms, spheres as UV spheres with `segments` longitudes and segments/2
/// latitudes; a mesh is returned unchanged. Every result is closed and outward oriented.
/// @throws InvalidArgument if segments < 3.
TriangleMesh tessellate(const Geometry& geometry, int segments = 32);

/// Volume of the solid: exact for primitives, TriangleMesh::volume() for meshes.
double volume(const Geometry& geometry);

/// Radius of the smallest ball about the shape's frame origin that contains the geometry.
double bounding_radius(const Geometry& geometry);

}  // namespace garrt::shape
