// URDF <mesh> collision geometry: file lookup (package://, file://, relative) and scaling.

#include "urdf_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <system_error>

#include "garrt/error.hpp"
#include "garrt/shape/mesh_file.hpp"

namespace garrt::robot::internal {

namespace {

namespace fs = std::filesystem;

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) && !fs::is_directory(p, ec);
}

/// The folders a package is looked for in, in order: the caller's, the base folder and its
/// ancestors, then ROS_PACKAGE_PATH's.
std::vector<fs::path> package_roots(const fs::path& base, const std::vector<fs::path>& package_dirs) {
  std::vector<fs::path> roots(package_dirs.begin(), package_dirs.end());
  if (!base.empty()) {
    std::error_code ec;
    fs::path a = fs::absolute(base, ec);
    for (; !ec && !a.empty(); a = a.parent_path()) {
      roots.push_back(a);
      if (a == a.parent_path()) break;
    }
  }
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream ss(env);
    for (std::string dir; std::getline(ss, dir, ':');) {
      if (!dir.empty()) roots.emplace_back(dir);
    }
  }
  return roots;
}

MeshLocation locate_package(const std::string& rest_of_uri, const fs::path& base, const std::vector<fs::path>& package_dirs) {
  const auto slash = rest_of_uri.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == rest_of_uri.size()) {
    return {{}, "not of the form package://NAME/path/to/file"};
  }
  const std::string name = rest_of_uri.substr(0, slash);
  const fs::path rest = rest_of_uri.substr(slash + 1);
  const std::vector<fs::path> roots = package_roots(base, package_dirs);
  for (const fs::path& root : roots) {
    if (root.filename() == name && is_file(root / rest)) return {root / rest, {}};
    if (is_file(root / name / rest)) return {root / name / rest, {}};
  }
  std::string looked;
  for (const fs::path& root : roots) looked += (looked.empty() ? "" : ", ") + root.string();
  return {{}, "package '" + name + "' with " + rest.string() + " not found (looked in: " + looked +
                  "): name the folder that holds the package in the scene's robot.packages "
                  "(RobotModelOptions::package_dirs) or in ROS_PACKAGE_PATH"};
}

std::string number(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

}  // namespace

MeshLocation locate_urdf_mesh(const std::string& filename, const fs::path& base, const std::vector<fs::path>& package_dirs) {
  const std::string package = "package://", file = "file://";
  if (filename.empty()) return {{}, "empty file name"};
  if (filename.rfind(package, 0) == 0) return locate_package(filename.substr(package.size()), base, package_dirs);
  fs::path path;
  if (filename.rfind(file, 0) == 0) {
    path = filename.substr(file.size());
    if (!path.is_absolute()) return {{}, "a file:// name must be an absolute path (file:///path/to/mesh.stl)"};
  } else if (const auto colon = filename.find("://"); colon != std::string::npos) {
    return {{}, "the URI scheme '" + filename.substr(0, colon) + "://' is not supported (package://, file:// or a path)"};
  } else {
    path = filename;
    if (path.is_relative()) {
      if (base.empty()) return {{}, "a relative mesh file name needs the URDF's folder (RobotModelOptions::base_directory)"};
      path = base / path;
    }
  }
  if (!is_file(path)) return {{}, path.string() + ": does not exist"};
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {{}, path.string() + ": not a regular file (a device or a pipe)"};
  return {path, {}};
}

shape::TriangleMesh read_urdf_mesh(const fs::path& file, const Eigen::Vector3d& scale) {
  shape::MeshReadOptions o;
  o.min_extent = 0.0;  // checked below, after the URDF's scale, with a URDF hint
  o.max_extent = std::numeric_limits<double>::max();
  shape::TriangleMesh mesh = shape::read_mesh_file(file, o).combined();
  for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
  if (scale.prod() < 0.0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  const double extent = mesh.bounds().sizes().maxCoeff();
  constexpr double kMin = 1e-4, kMax = 10.0;
  if (extent >= kMin && extent <= kMax) return mesh;
  std::string hint;
  for (const double f : {1e-3, 1e-2, 1e3}) {
    if (hint.empty() && extent * f >= 1e-2 && extent * f <= 3.0) {
      const std::string s = number(scale.x() * f) + " " + number(scale.y() * f) + " " + number(scale.z() * f);
      const std::string why = f == 1e-3 ? "are its coordinates millimetres" : f == 1e-2 ? "are its coordinates centimetres"
                                                                             : "is it scaled twice";
      hint = ": " + why + "? (give the <mesh> scale=\"" + s + "\")";
    }
  }
  throw ParseError(garrt::detail::concat(file.string(), ": mesh is ", number(extent), " m across after the URDF's scale (allowed ",
                                         number(kMin), " to ", number(kMax), " m)", hint));
}

}  // namespace garrt::robot::internal
