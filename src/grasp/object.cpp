// Object models: the mug or a closed mesh from a file, and their object YAML.

#include "garrt/grasp/object.hpp"

#include <algorithm>
#include <cmath>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "mug_yaml.hpp"
#include "yaml/yaml_reader.hpp"

namespace garrt::grasp {

namespace {

// The 26 directions {-1, 0, 1}^3 \ 0 and their names.
struct Codebook {
  std::vector<Eigen::Vector3d> dirs;
  std::vector<std::string> names;
  Codebook() {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          dirs.push_back(Eigen::Vector3d(i, j, k).normalized());
          std::string n;
          const int c[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            if (c[a] != 0) n += std::string(c[a] > 0 ? "+" : "-") + "xyz"[a];
          }
          names.push_back(n);
        }
      }
    }
  }
};

int nearest_direction(const Codebook& book, const Eigen::Vector3d& n) {
  int best = 0;
  double best_dot = -2.0;
  for (std::size_t d = 0; d < book.dirs.size(); ++d) {
    const double dot = book.dirs[d].dot(n);
    if (dot > best_dot + 1e-12) {
      best_dot = dot;
      best = static_cast<int>(d);
    }
  }
  return best;
}

/// The grasp-type region of each part: its name, but with '/' (which joins the two contacts'
/// regions in a type) and control characters as '_', "none" (the type of quality 0) and an empty
/// name as "part", and made unique with a suffix. A renamed part is said in `notes`.
std::vector<std::string> region_names_of(const std::vector<std::string>& parts, std::vector<std::string>& notes) {
  std::vector<std::string> out;
  for (const auto& name : parts) {
    std::string r = name;
    for (char& c : r) {
      if (c == '/' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
    }
    if (r.empty() || r == "none") r = "part";
    const std::string base = r;
    for (int k = 2; std::find(out.begin(), out.end(), r) != out.end(); ++k) r = base + "_" + std::to_string(k);
    if (r != name) notes.push_back("part '" + name + "' is grasp type region '" + r +
                                   "' ('/' joins the two contacts' regions in a type, 'none' is the type of quality 0)");
    out.push_back(r);
  }
  return out;
}

}  // namespace

MeshObject MeshObject::from_parts(std::string name, std::filesystem::path source, std::vector<std::string> part_names,
                                  const std::vector<shape::TriangleMesh>& parts) {
  constexpr const char* where = "garrt::grasp::MeshObject";
  check_arg(!parts.empty() && parts.size() == part_names.size(), where, "one name per part and at least one part");
  MeshObject o;
  o.name = std::move(name);
  o.source = std::move(source);
  o.part_names = std::move(part_names);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::string bad = shape::validate(parts[p]);
    check_arg(bad.empty(), where, "part '", o.part_names[p], "': ", bad);
    check_arg(parts[p].is_closed(), where, "part '", o.part_names[p], "': not closed");
    o.mesh.append(parts[p]);
    o.triangle_part.insert(o.triangle_part.end(), parts[p].triangles.size(), static_cast<int>(p));
  }
  if (parts.size() >= 2) {
    o.region_names = region_names_of(o.part_names, o.repairs);
    o.triangle_region = o.triangle_part;
  } else {
    static const Codebook book;
    o.region_names = book.names;
    for (const auto& t : o.mesh.triangles) {
      const Eigen::Vector3d n = (o.mesh.vertices[t[1]] - o.mesh.vertices[t[0]]).cross(o.mesh.vertices[t[2]] - o.mesh.vertices[t[0]]);
      o.triangle_region.push_back(nearest_direction(book, n.normalized()));
    }
  }
  return o;
}

std::vector<shape::Shape> MeshObject::collision_shapes() const {
  std::vector<shape::TriangleMesh> parts(part_names.size());
  std::vector<std::int64_t> map(mesh.vertices.size(), -1);
  std::vector<int> owner(mesh.vertices.size(), -1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int p = triangle_part[t];
    std::array<std::uint32_t, 3> f{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[t][k];
      if (owner[v] != p) {
        owner[v] = p;
        map[v] = static_cast<std::int64_t>(parts[p].vertices.size());
        parts[p].vertices.push_back(mesh.vertices[v]);
      }
      f[k] = static_cast<std::uint32_t>(map[v]);
    }
    parts[p].triangles.push_back(f);
  }
  std::vector<shape::Shape> out;
  for (auto& p : parts) out.push_back(shape::Shape{std::move(p), Eigen::Isometry3d::Identity()});
  return out;
}

const Mug& ObjectModel::mug() const {
  const Mug* m = std::get_if<Mug>(&v_);
  check_arg(m != nullptr, "garrt::grasp::ObjectModel::mug", "the object is a mesh, not the parametric mug");
  return *m;
}

const MeshObject& ObjectModel::mesh_object() const {
  const MeshObject* m = std::get_if<MeshObject>(&v_);
  check_arg(m != nullptr, "garrt::grasp::ObjectModel::mesh_object", "the object is the parametric mug, not a mesh");
  return *m;
}

const std::string& ObjectModel::name() const { return is_mug() ? mug().name() : mesh_object().name; }

std::vector<shape::Shape> ObjectModel::collision_shapes() const {
  return is_mug() ? mug().collision_shapes() : mesh_object().collision_shapes();
}

Eigen::AlignedBox3d ObjectModel::bounds() const { return is_mug() ? mug().bounds() : mesh_object().bounds(); }

namespace {

MeshObject read_mesh_object(const detail::YamlReader& r, const YAML::Node& root, const std::filesystem::path& path) {
  r.check_keys(root, "", {"format", "version", "type", "name", "units", "scale", "mesh", "frame"});
  const YAML::Node file = r.require(root, "", "mesh");
  std::filesystem::path mesh_path = r.string(file, "mesh");
  if (mesh_path.is_relative()) mesh_path = path.parent_path() / mesh_path;
  shape::MeshReadOptions o;
  o.require_closed = true;
  o.min_extent = 0.005;
  o.max_extent = 2.0;
  o.scale = r.mesh_scale(root, "", shape::length_unit_scale, o.units, o.factor);
  if (r.has(root, "frame")) {
    Eigen::Isometry3d file_T_object = r.pose(root["frame"], "frame");
    file_T_object.translation() *= o.scale;
    o.frame_T_file = file_T_object.inverse();
  }
  shape::LoadedMesh loaded;
  try {
    loaded = shape::read_mesh_file(mesh_path, o);
  } catch (const ParseError& e) {
    r.fail(file, "mesh", e.what());
  } catch (const IoError& e) {
    r.fail(file, "mesh", e.what());
  }
  std::vector<std::string> names;
  std::vector<shape::TriangleMesh> parts;
  for (auto& p : loaded.parts) {
    names.push_back(p.name);
    parts.push_back(std::move(p.mesh));
  }
  const std::string name = r.has(root, "name") ? r.name(root["name"], "name") : mesh_path.stem().string();
  MeshObject m = MeshObject::from_parts(name, mesh_path, std::move(names), parts);
  m.repairs.insert(m.repairs.begin(), loaded.repairs.begin(), loaded.repairs.end());
  return m;
}

}  // namespace

ObjectModel read_object(const std::filesystem::path& path) {
  const detail::YamlReader r(path.string());
  const YAML::Node root = r.load(io::read_text_file(path));
  r.check_format(root, "garrt-object");
  const YAML::Node type = r.require(root, "", "type");
  const std::string t = r.string(type, "type");
  if (t == "mug") return internal::mug_from_yaml(r, root);
  if (t == "mesh") return read_mesh_object(r, root, path);
  r.fail(type, "type", "unsupported object type '" + t + "' (supported: mug, mesh)");
}

std::vector<std::pair<std::string, std::string>> object_files(const ObjectModel& object) {
  if (object.is_mug()) return {};
  return {{"mesh file of the object", object.mesh_object().source.string()}};
}

}  // namespace garrt::grasp
