// URDF <mesh> collision geometry: file lookup (package://, file://, relative) and scaling.

#include "urdf_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <limits>
#include <sstream>
#include <system_error>

#include "garrt/error.hpp"
#include "garrt/shape/mesh_file.hpp"

namespace garrt::robot::internal {

namespace {

namespace fs = std::filesystem;

/// A folder name without a trailing separator ("a/b/" and "a/b/." are "a/b").
fs::path normal_folder(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (n.has_parent_path() && n.filename().empty()) n = n.parent_path();
  return n;
}

/// The <name> of a folder's package.xml, or "" (no file, no name).
std::string package_xml_name(const fs::path& folder) {
  std::error_code ec;
  const fs::path file = folder / "package.xml";
  // A regular file of ROS's size only: a FIFO named package.xml would block the read.
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > (std::uintmax_t{1} << 20) || ec) return {};
  std::ifstream in(file);
  if (!in) return {};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto open = text.find("<name>"), close = text.find("</name>");
  if (open == std::string::npos || close == std::string::npos || close < open) return {};
  std::string name = text.substr(open + 6, close - open - 6);
  name.erase(0, name.find_first_not_of(" \t\r\n"));
  name.erase(name.find_last_not_of(" \t\r\n") + 1);
  return name;
}

bool is_package(const fs::path& folder, const std::string& name) {
  return folder.filename() == name || package_xml_name(folder) == name;
}

/// Folders find_below() looks into at most per search root (a ROS_PACKAGE_PATH of / stays quick).
constexpr int kMaxFoldersSearched = 20000;

/// The package `name` inside `root` as ROS finds it: `root` itself, or a folder below it (at most
/// four levels, links followed; hidden folders and /proc, /sys, /dev skipped; at most `budget`
/// folders) that is the package; the search does not enter a package.
std::optional<fs::path> find_below(const fs::path& root, const std::string& name, int& budget, int depth = 4) {
  std::error_code ec;
  if (--budget < 0 || !fs::is_directory(root, ec)) return std::nullopt;
  if (is_package(root, name)) return root;
  if (depth == 0 || fs::exists(root / "package.xml", ec)) return std::nullopt;
  std::vector<fs::path> children;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& c = it->path();
    const bool system = c == "/proc" || c == "/sys" || c == "/dev";
    if (!system && it->is_directory(ec) && c.filename().string().rfind('.', 0) != 0) children.push_back(c);
  }
  std::sort(children.begin(), children.end());  // the same answer on every file system
  for (const fs::path& c : children) {
    if (auto found = find_below(c, name, budget, depth - 1)) return found;
  }
  return std::nullopt;
}

std::optional<fs::path> find_below(const fs::path& root, const std::string& name) {
  int budget = kMaxFoldersSearched;
  return find_below(root, name, budget);
}

std::vector<fs::path> ros_package_path() {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream ss(env);
    for (std::string dir; std::getline(ss, dir, ':');) {
      if (!dir.empty()) roots.push_back(normal_folder(dir));
    }
  }
  return roots;
}

/// The folder of package `name`: the caller's folders (and below), the package holding the URDF's
/// folder, ROS_PACKAGE_PATH's folders (and below), then a folder `name` beside an ancestor.
/// `looked` lists what was searched.
std::optional<fs::path> find_package(const std::string& name, const fs::path& base, const std::vector<fs::path>& package_dirs,
                                     std::string& looked) {
  std::vector<fs::path> ancestors;
  std::error_code ec;
  if (!base.empty()) {
    for (fs::path a = normal_folder(fs::absolute(base, ec)); !ec && !a.empty(); a = a.parent_path()) {
      ancestors.push_back(a);
      if (a == a.parent_path()) break;
    }
  }
  auto note = [&](const fs::path& p) { looked += (looked.empty() ? "" : ", ") + p.string(); };
  for (const fs::path& d : package_dirs) {
    note(d);
    if (auto f = find_below(normal_folder(d), name)) return f;
  }
  for (const fs::path& a : ancestors) {
    if (is_package(a, name)) return a;
  }
  for (const fs::path& d : ros_package_path()) {
    note(d);
    if (auto f = find_below(d, name)) return f;
  }
  for (const fs::path& a : ancestors) {
    note(a);
    if (fs::is_directory(a / name, ec)) return a / name;
  }
  return std::nullopt;
}

/// Why a path found is not a mesh file to read, or "".
std::string file_problem(const fs::path& path, const std::string& package_note) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return path.string() + ": does not exist" + package_note;
  if (fs::is_directory(path, ec)) return path.string() + ": is a folder, not a mesh file" + package_note;
  if (!fs::is_regular_file(path, ec)) return path.string() + ": not a regular file (a device or a pipe)";
  return {};
}

std::string number(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

MeshLocation locate_package(const std::string& rest_of_uri, const fs::path& base, const std::vector<fs::path>& package_dirs) {
  const auto slash = rest_of_uri.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == rest_of_uri.size()) {
    return {{}, "not of the form package://NAME/path/to/file"};
  }
  const std::string name = rest_of_uri.substr(0, slash);
  const fs::path rest = rest_of_uri.substr(slash + 1);
  std::string looked;
  const auto folder = find_package(name, base, package_dirs, looked);
  if (!folder) {
    return {{}, "package '" + name + "' not found (looked in and below: " + looked +
                    "): name the folder that holds the package in the scene's robot.packages "
                    "(RobotModelOptions::package_dirs) or in ROS_PACKAGE_PATH"};
  }
  const fs::path path = *folder / rest;
  const std::string why = file_problem(path, " (package '" + name + "' found at " + folder->string() + ")");
  return why.empty() ? MeshLocation{path, {}} : MeshLocation{{}, why};
}

}  // namespace

MeshLocation locate_urdf_mesh(const std::string& filename, const fs::path& base, const std::vector<fs::path>& package_dirs) {
  const std::string package = "package://", file = "file://";
  if (filename.empty()) return {{}, "empty file name"};
  fs::path path;
  if (filename.rfind(package, 0) == 0) {
    return locate_package(filename.substr(package.size()), base, package_dirs);
  } else if (filename.rfind(file, 0) == 0) {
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
  if (const std::string why = file_problem(path, ""); !why.empty()) return {{}, why};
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
  constexpr double kMin = 1e-3, kMax = 10.0;
  if (extent >= kMin && extent <= kMax) return mesh;
  std::string hint;
  if (extent > kMax) {  // the file's units: every one that brings the link to 1 cm – 3 m
    for (const auto& [unit, f] : {std::pair<const char*, double>{"mm", 1e-3}, {"cm", 1e-2}, {"inches", 0.0254}}) {
      if (extent * f < 1e-2 || extent * f > 3.0) continue;
      hint += std::string(hint.empty() ? ": are its coordinates " : "; or ") + unit + "? (scale=\"" + number(scale.x() * f) + " " +
              number(scale.y() * f) + " " + number(scale.z() * f) + "\")";
    }
  } else if (extent * 1e3 >= 1e-2 && extent * 1e3 <= 3.0) {
    hint = ": is it scaled twice (a file in metres given a scale for millimetres)? (scale=\"" + number(scale.x() * 1e3) + " " +
           number(scale.y() * 1e3) + " " + number(scale.z() * 1e3) + "\")";
  }
  throw ParseError(garrt::detail::concat(file.string(), ": mesh is ", number(extent), " m across after the URDF's scale (allowed ",
                                         number(kMin), " to ", number(kMax), " m)", hint));
}

}  // namespace garrt::robot::internal
