#pragma once
/// @file
/// The object to grasp: the parametric mug (mug.hpp) or any closed triangle mesh read from a file
/// (STL, OBJ, PLY, DAE; docs/formats.md, "Object model"). Both are `format: garrt-object` files:
///
/// ```yaml
/// format: garrt-object
/// version: 1
/// type: mesh
/// name: box 5 x 7 x 15 cm
/// mesh: box.stl                 # relative to this file
/// units: mm                     # m (default), cm or mm: the unit of the mesh file's coordinates
/// scale: 1                      # optional factor (> 0) after the units, for a model drawn at another size
/// frame: { xyz: [0, 0, 0], rpy: [0, 0, 0] }   # optional: the object frame in the file's coordinates
/// ```
///
/// `frame.xyz` is in the file's units, `frame.rpy` in degrees (URDF order); vertices in the object
/// frame are object_T_file · (s · v) with s = metres per unit × scale and object_T_file the inverse
/// of the frame's pose (its xyz scaled by s too).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "garrt/grasp/mug.hpp"
#include "garrt/shape/shape.hpp"

namespace garrt::grasp {

/// A closed mesh object in its object frame (metres), with a surface region for each triangle: the
/// file's named parts when it has two or more (a part named "none" or with a '/' gets another region
/// name, said in repairs), else the nearest of the 26 directions
/// {−1, 0, 1}³ \ 0 to the triangle's outward normal ("+x", "-y+z", ...).
struct MeshObject {
  std::string name;
  std::filesystem::path source;                ///< the mesh file
  shape::TriangleMesh mesh;                    ///< all parts, object frame, metres
  std::vector<int> triangle_part;              ///< part index per triangle
  std::vector<std::string> part_names;
  std::vector<int> triangle_region;            ///< region index per triangle
  std::vector<std::string> region_names;       ///< names of the regions (indexed by triangle_region)
  std::vector<std::string> repairs;            ///< what reading the file repaired, for the user

  /// Builds the regions and checks the parts. @throws InvalidArgument for an empty part list, an
  /// invalid or open part.
  static MeshObject from_parts(std::string name, std::filesystem::path source, std::vector<std::string> part_names,
                               const std::vector<shape::TriangleMesh>& parts);
  /// One Shape per part (object frame).
  std::vector<shape::Shape> collision_shapes() const;
  Eigen::AlignedBox3d bounds() const { return mesh.bounds(); }
};

/// The object of a scene or a map: the parametric mug or a mesh.
class ObjectModel {
 public:
  ObjectModel() = default;  ///< the default mug
  ObjectModel(Mug mug) : v_(std::move(mug)) {}            // NOLINT: implicit on purpose
  ObjectModel(MeshObject mesh) : v_(std::move(mesh)) {}   // NOLINT
  bool is_mug() const { return std::holds_alternative<Mug>(v_); }
  /// @throws InvalidArgument when the object is a mesh.
  const Mug& mug() const;
  /// @throws InvalidArgument when the object is the parametric mug.
  const MeshObject& mesh_object() const;
  const std::string& name() const;
  /// "mug" or "mesh".
  std::string type() const { return is_mug() ? "mug" : "mesh"; }
  /// Collision shapes in the object frame (the mug's body and handle meshes, or the mesh's parts).
  std::vector<shape::Shape> collision_shapes() const;
  Eigen::AlignedBox3d bounds() const;

 private:
  std::variant<Mug, MeshObject> v_;
};

/// Reads an object model file: `type: mug` (read_mug()) or `type: mesh` (see the file comment).
/// A mesh must be closed (each part), between 5 mm and 2 m across in its stated units; vertices are
/// welded, degenerate triangles dropped and inside-out parts turned (recorded in repairs).
/// @throws ParseError "<file>:<line>: <field>: <what>" (a bad mesh file: "<yaml>:<line>: mesh:
///         <mesh file>: <what>"); IoError if the YAML file cannot be read.
ObjectModel read_object(const std::filesystem::path& path);

/// The file a mesh object's triangles were read from, as (what it is, path): what a tool's outputs
/// must not replace (tools/tool_common.hpp, check_not_inputs); none for the mug.
std::vector<std::pair<std::string, std::string>> object_files(const ObjectModel& object);

}  // namespace garrt::grasp
