#pragma once
// URDF <mesh> collision geometry: where its file is, and the mesh in the link's collision frame.
// Private to the robot module.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::robot::internal {

/// Where a URDF mesh file name points, or why it points nowhere.
struct MeshLocation {
  std::filesystem::path path;  ///< the file found (empty when `problem` is set)
  std::string problem;         ///< "package 'ur_description' not found (looked in: …)", or empty
};

/// Resolves a `<mesh filename>`: `package://NAME/REST` as REST inside package NAME, the first of:
/// the folder of `package_dirs` or below it (four levels) that is the package (its folder name
/// or its package.xml <name> is NAME), the URDF's folder or an ancestor that is the package, the
/// same search in ROS_PACKAGE_PATH's folders, then a folder NAME beside an ancestor; `file:///abs`
/// as that path; any other name relative to `base` (refused when `base` is empty). Other URI
/// schemes, and files that are not regular files (a device such as /dev/zero, a pipe, a folder),
/// are refused.
MeshLocation locate_urdf_mesh(const std::string& filename, const std::filesystem::path& base,
                              const std::vector<std::filesystem::path>& package_dirs);

/// The mesh file's triangles scaled by the URDF's per-axis `scale` (a mirroring scale keeps the
/// triangles outward), every part in one mesh.
/// @throws ParseError "<file>: <what>" as shape::read_mesh_file(), and for a size outside
///         [1 mm, 10 m] after the scale (with the scales of the units that would fit, mm, cm or inches,
///         or the hint that a metre file was scaled twice).
shape::TriangleMesh read_urdf_mesh(const std::filesystem::path& file, const Eigen::Vector3d& scale);

}  // namespace garrt::robot::internal
