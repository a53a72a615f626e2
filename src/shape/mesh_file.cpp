// Mesh files: reading through assimp with welding, degenerate-triangle repair, size and
// closedness checks; writing STL (ASCII, binary), OBJ and PLY.

#include "garrt/shape/mesh_file.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <unordered_map>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::shape {

namespace {

std::string number(double x) {
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw ParseError(path.string() + ": " + what);
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// The parts of a scene that check_scene() and check_meshes() accepted and Triangulate rebuilt.
struct Collector {
  const aiScene* scene = nullptr;
  std::filesystem::path path;
  std::string fallback_name;
  std::vector<MeshPart> parts;

  MeshPart& part(const std::string& name) {
    for (auto& p : parts) {
      if (p.name == name) return p;
    }
    parts.push_back(MeshPart{name, {}});
    return parts.back();
  }

  void visit(const aiNode* node, const Eigen::Matrix4d& parent) {
    const Eigen::Matrix4d t = parent * to_eigen(node->mTransformation);
    // A node's meshes are one part, named by its first mesh: assimp cuts an OBJ object into one
    // mesh per material (named after the material from the second on), whose edges only the
    // welding of the whole part joins.
    if (node->mNumMeshes > 0) {
      std::string name = scene->mMeshes[node->mMeshes[0]]->mName.C_Str();
      if (name.empty()) name = node->mName.C_Str();
      if (name.empty() || name == "<STL_BINARY>" || name == "defaultobject") name = fallback_name;
      MeshPart& p = part(name);
      for (unsigned k = 0; k < node->mNumMeshes; ++k) add(p, *scene->mMeshes[node->mMeshes[k]], t);
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], t);
  }

  void add(MeshPart& part, const aiMesh& m, const Eigen::Matrix4d& t) const {
    TriangleMesh& out = part.mesh;
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      const aiVector3D& v = m.mVertices[i];
      const Eigen::Vector4d p = t * Eigen::Vector4d(v.x, v.y, v.z, 1.0);
      const Eigen::Vector3d x = p.head<3>() / p.w();
      if (!x.allFinite()) {
        // No index: assimp's vertex numbers are not the file's (an OBJ's 4th vertex was "vertex 6").
        fail(path, "part '" + part.name + "': a vertex is not finite (" + number(v.x) + ", " + number(v.y) + ", " +
                       number(v.z) + ")");
      }
      out.vertices.push_back(x);
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
};

// OFF and PLY files declare their element counts up front, and assimp reserves memory for them
// before reading a single element: the 309 bytes of assimp-testmodels' invalid/OutOfMemory.off
// declare 3.5e11 vertices and took 16 GB and 25 s. Every element takes at least a byte, so a count
// above the file's size is refused before assimp sees the file.
// `head`: the file's first 4096 bytes (or all of them), `size` its length.
void check_declared_counts(const std::filesystem::path& path, const std::string& head, std::uintmax_t size) {
  auto too_many = [&](const std::string& count, const std::string& what) {
    char* end = nullptr;
    const double n = std::strtod(count.c_str(), &end);
    if (end == count.c_str() || *end != '\0' || !(n > static_cast<double>(size))) return;
    fail(path, "declares " + count + " " + what + " but is only " + std::to_string(size) + " bytes long");
  };
  std::istringstream lines(head);
  std::vector<std::string> off;  // OFF: the first words, '#' comments left out
  bool ply = false;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream ws(ply ? line : line.substr(0, line.find('#')));
    std::vector<std::string> w;
    for (std::string x; ws >> x;) w.push_back(x);
    if (w.empty()) continue;
    if (off.empty() && !ply && w[0] == "ply") {
      ply = true;
    } else if (ply) {  // only "element NAME COUNT" lines; a comment's words are not declarations
      if (w[0] == "end_header") return;
      if (w[0] == "element" && w.size() >= 3) too_many(w[2], w[1] + " elements");
    } else {
      off.insert(off.end(), w.begin(), w.end());
      if (off.size() >= 3) break;
    }
  }
  if (off.size() >= 3 && off[0].size() >= 3 && off[0].compare(off[0].size() - 3, 3, "OFF") == 0) {
    too_many(off[1], "vertices");
    too_many(off[2], "faces");
  }
}

// What assimp's ValidateDataStructure step would refuse and the code below or assimp's Triangulate
// step cannot take (a null child node: RAW files; a face without indices or past the vertices:
// Triangulate's assertion). ValidateDataStructure itself also refuses what does no harm here — an
// empty solid in an STL, a light without a node — so it is not run.
void check_scene(const std::filesystem::path& path, const aiScene& scene, const aiNode* node, int depth = 0) {
  if (node == nullptr) fail(path, "not a readable mesh file (a node of the scene graph is missing)");
  if (depth > 1000) fail(path, "node tree deeper than 1000 levels");
  if (node->mNumMeshes > 0 && node->mMeshes == nullptr) fail(path, "a node's mesh list is missing");
  for (unsigned k = 0; k < node->mNumMeshes; ++k)
    if (node->mMeshes[k] >= scene.mNumMeshes) fail(path, "a node names a mesh the file does not have");
  if (node->mNumChildren > 0 && node->mChildren == nullptr) fail(path, "a node's child list is missing");
  for (unsigned c = 0; c < node->mNumChildren; ++c) check_scene(path, scene, node->mChildren[c], depth + 1);
}

void check_meshes(const std::filesystem::path& path, const aiScene& scene) {
  if (scene.mNumMeshes > 0 && scene.mMeshes == nullptr) fail(path, "the mesh list is missing");
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr) fail(path, "mesh " + std::to_string(m + 1) + " is missing");
    if (mesh->mNumVertices > 0 && mesh->mVertices == nullptr) fail(path, "mesh " + std::to_string(m + 1) + ": vertices missing");
    if (mesh->mNumFaces > 0 && mesh->mFaces == nullptr) fail(path, "mesh " + std::to_string(m + 1) + ": faces missing");
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices == 0 || face.mIndices == nullptr) {
        fail(path, "mesh " + std::to_string(m + 1) + ": face " + std::to_string(f + 1) + " has no vertex indices");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          fail(path, "mesh " + std::to_string(m + 1) + ": face " + std::to_string(f + 1) + " names vertex " +
                         std::to_string(face.mIndices[k] + 1) + " of " + std::to_string(mesh->mNumVertices));
        }
      }
    }
  }
}

constexpr std::size_t kHeadBytes = 4096;  // what check_declared_counts() reads of a file

// assimp's error, with the name it gives a file read from memory ("$$$___magic___$$$.stl",
// AI_MEMORYIO_MAGIC_FILENAME and the hint) replaced by the file's.
std::string assimp_error(const Assimp::Importer& importer, const std::filesystem::path& path) {
  std::string e = importer.GetErrorString();
  const std::string magic = "$$$___magic___$$$";
  for (auto at = e.find(magic); at != std::string::npos; at = e.find(magic, at + path.string().size())) {
    const auto end = e.find_first_of("\" ", at);
    e.replace(at, (end == std::string::npos ? e.size() : end) - at, path.string());
  }
  return e;
}

[[noreturn]] void fail_unreadable(const std::filesystem::path& path, const Assimp::Importer& importer, const std::string& advice = "") {
  fail(path, "not a readable mesh file (assimp: " + assimp_error(importer, path) + ")" + advice);
}

// A regular file is read by assimp itself: it may name other files beside it (an OBJ's .mtl).
const aiScene* read_regular(Assimp::Importer& importer, const std::filesystem::path& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (size == 0 && !ec) fail(path, "empty file (no triangles)");
  if (!ec) {
    std::ifstream in(path, std::ios::binary);
    std::string head(kHeadBytes, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    check_declared_counts(path, head, size);
  }
  // Read without post-processing, checked (check_scene, check_meshes), then triangulated.
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  if (scene == nullptr || scene->mRootNode == nullptr) fail_unreadable(path, importer);
  return scene;
}

// The bytes of a file that can be read only once (a pipe, a FIFO, /dev/stdin), at most `max_bytes`.
std::string read_once(const std::filesystem::path& path, std::size_t max_bytes) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) throw IoError(path.string() + ": cannot open: " + std::strerror(errno));
  std::string bytes;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    bytes.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_bytes) {
      fail(path, "more than " + std::to_string(max_bytes) +
                     " bytes from a file that is not a regular file (a pipe, FIFO or device): a mesh that large must be "
                     "a regular file");
    }
  }
  if (in.bad()) throw IoError(path.string() + ": read error: " + std::strerror(errno));
  return bytes;
}

// A pipe, FIFO or device (`<(cat mug.stl)`, /dev/stdin) gives its bytes once, but assimp's ReadFile
// opens a file twice (to detect the format, then to read it): it hung or read nothing. Such a file
// is read into memory once, its extension the format's hint (none: assimp detects the format).
const aiScene* read_streamed(Assimp::Importer& importer, const std::filesystem::path& path, std::size_t max_bytes) {
  const std::string bytes = read_once(path, max_bytes);
  if (bytes.empty()) fail(path, "empty file (no triangles)");
  check_declared_counts(path, bytes.substr(0, kHeadBytes), bytes.size());
  std::string hint = path.extension().string();
  if (!hint.empty()) hint.erase(0, 1);  // "stl", as assimp takes it
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint.c_str());
  if (scene == nullptr || scene->mRootNode == nullptr) {
    fail_unreadable(path, importer, hint.empty() ? "; its format was guessed from its content, as it is not a regular file "
                                                   "and its name has no extension: give it a name with the format's "
                                                   "extension (.stl, .obj, .ply, ...) or read it from a regular file"
                                                 : "");
  }
  return scene;
}

// True for a scene of assimp's COLLADA importer, which applies the file's <unit> (metres per unit) to
// the root node: its coordinates come out in metres, whatever the file's unit.
bool read_in_metres(const aiScene& scene) {
  aiString format;
  return scene.mMetaData != nullptr && scene.mMetaData->Get("SourceAsset_Format", format) &&
         std::string(format.C_Str()).find("Collada") != std::string::npos;
}

// A COLLADA file comes out in metres: a unit other than m would scale it twice (a 50 mm cube declared
// in millimetres, `units: mm`, was 50 µm across).
void check_units_of_metres(const std::filesystem::path& path, const MeshReadOptions& o) {
  if (o.units == "m") return;
  fail(path, "units '" + o.units + "': a COLLADA file is read in metres (its <unit> is applied), so units must be m "
             "(leave units out; scale gives another size)");
}

// `metres`: set when the file's coordinates come out in metres whatever its unit (read_in_metres).
std::vector<MeshPart> import_parts(const std::filesystem::path& path, const MeshReadOptions& o, bool& metres) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": mesh file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, not a mesh file");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = std::filesystem::is_regular_file(path, ec) ? read_regular(importer, path)
                                                                    : read_streamed(importer, path, o.max_stream_bytes);
  check_scene(path, *scene, scene->mRootNode);
  check_meshes(path, *scene);
  metres = read_in_metres(*scene);
  if (metres) check_units_of_metres(path, o);
  // Not SortByPType: it refuses an empty mesh ("Mesh with invalid primitive type": an STL's empty
  // solid), and Collector::add() keeps the triangles alone anyway (points and lines dropped).
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr) fail_unreadable(path, importer);
  Collector c;
  c.scene = scene;
  c.path = path;
  c.fallback_name = path.stem().string();
  c.visit(scene->mRootNode, Eigen::Matrix4d::Identity());
  return std::move(c.parts);
}

/// The bounds of the vertices that triangles use (a file's unused vertices do not count).
Eigen::AlignedBox3d used_bounds(const std::vector<MeshPart>& parts) {
  Eigen::AlignedBox3d b;
  for (const auto& p : parts) {
    for (const auto& t : p.mesh.triangles) {
      for (auto i : t) b.extend(p.mesh.vertices[i]);
    }
  }
  return b;
}

double extent_of(const Eigen::AlignedBox3d& b) { return b.isEmpty() ? 0.0 : b.sizes().maxCoeff(); }

// `metres`: the file's coordinates are metres whatever its unit (read_in_metres): a scale is suggested.
void check_size(const std::filesystem::path& path, const Eigen::AlignedBox3d& b, const MeshReadOptions& o, bool metres) {
  const double extent = extent_of(b);
  if (extent >= o.min_extent && extent <= o.max_extent) return;
  // Suggest the unit that brings the size nearest (on a log scale) to the middle of the range.
  std::string hint;
  double best = std::numeric_limits<double>::infinity();
  const double middle = std::sqrt(o.min_extent * o.max_extent);
  for (const char* u : {"m", "cm", "mm"}) {
    const double e = extent / o.scale * length_unit_scale(u) * o.factor;
    const double off = std::abs(std::log(e / middle));
    if (u != o.units && e >= o.min_extent && e <= o.max_extent && off < best) {
      best = off;
      hint = std::string(": are its units ") + u + "? (set units: " + u + ")";
      if (metres) hint = std::string(": is it drawn in ") + u + "? (set scale: " + number(length_unit_scale(u) * o.factor) + ")";
    }
  }
  const std::string factor = o.factor == 1.0 ? "" : " and scale " + number(o.factor);
  fail(path, "mesh is " + number(extent) + " m across in units '" + o.units + "'" + factor + " (allowed " + number(o.min_extent) +
                 " to " + number(o.max_extent) + " m)" + hint);
}

// The shells of a closed part: its triangles grouped by connection through shared edges, each a
// list of triangle indices, in order of their first triangle. A part may hold several (a CAD
// export's solid of separate bodies, a hollow body's outer and cavity surfaces), and each has its
// own orientation. In a closed part every directed edge has its one reverse in the neighbouring
// triangle; shells that touch at a vertex alone share no edge and stay apart.
std::vector<std::vector<std::uint32_t>> shells_of(const TriangleMesh& mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; };
  std::unordered_map<std::uint64_t, std::uint32_t> owner;  // directed edge -> its triangle
  owner.reserve(3 * static_cast<std::size_t>(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) owner[key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])] = t;
  }
  std::vector<std::uint32_t> root(n);  // union-find over the triangles
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](std::uint32_t t) {
    while (root[t] != t) t = root[t] = root[root[t]];
    return t;
  };
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto it = owner.find(key(mesh.triangles[t][(k + 1) % 3], mesh.triangles[t][k]));
      if (it != owner.end()) root[find(t)] = find(it->second);
    }
  }
  std::vector<std::vector<std::uint32_t>> shells;
  std::unordered_map<std::uint32_t, std::size_t> shell_of_root;
  for (std::uint32_t t = 0; t < n; ++t) {
    const auto [it, added] = shell_of_root.emplace(find(t), shells.size());
    if (added) shells.emplace_back();
    shells[it->second].push_back(t);
  }
  return shells;
}

// A shell's signed volume (positive with outward normals), about one of its own vertices rather
// than the origin, so a shell far from the origin keeps its digits.
double signed_volume(const TriangleMesh& m, const std::vector<std::uint32_t>& shell) {
  const Eigen::Vector3d r = m.vertices[m.triangles[shell[0]][0]];
  double six = 0.0;
  for (auto t : shell) {
    const auto& f = m.triangles[t];
    six += (m.vertices[f[0]] - r).dot((m.vertices[f[1]] - r).cross(m.vertices[f[2]] - r));
  }
  return six / 6.0;
}

// Point-in-shell tests by ray parity along the three coordinate axes. A winding number over every
// triangle of the outer shell made a part of many cavities quadratic (2,000 cavities in a
// 388,800-triangle cube took 20 s); here each shell's triangles are binned once per axis in a
// uniform grid over the two other coordinates, so a ray visits only the triangles near its line.
class ShellRays {
 public:
  // `on_surface`: how near a point may lie to the shell along a ray and count as on it.
  ShellRays(const TriangleMesh& m, const std::vector<std::uint32_t>& shell, double on_surface)
      : m_(m), shell_(shell), on_surface_(on_surface) {
    for (int axis = 0; axis < 3; ++axis) grids_[axis] = build(axis);
  }

  // What the three axis lines through p tell: the votes of the axes whose rays crossed no edge or
  // vertex and did not start on the surface, and the nearest crossing along any of them (a stand-in
  // for the distance to the surface, within a factor √3 near a face).
  struct Probe {
    int inside = 0, outside = 0;
    double clearance = std::numeric_limits<double>::infinity();
  };
  Probe probe(const Eigen::Vector3d& p) const {
    Probe out;
    for (int axis = 0; axis < 3; ++axis) {
      bool ambiguous = false;
      int crossings = 0;
      line(axis, p, ambiguous, crossings, out.clearance);
      if (!ambiguous) ++(crossings % 2 == 1 ? out.inside : out.outside);
    }
    return out;
  }

 private:
  // The shell's triangles binned by the bounds of their projection along `axis`.
  struct Grid {
    Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
    double cell = 1.0;
    int n[2] = {1, 1};
    std::vector<std::uint32_t> start, items;  // cell c holds items[start[c], start[c + 1])
    int index(int k, double x) const { return std::min(n[k] - 1, static_cast<int>((x - lo[k]) / cell)); }
  };

  static Eigen::Vector2d project(const Eigen::Vector3d& p, int axis) { return {p[(axis + 1) % 3], p[(axis + 2) % 3]}; }

  Grid build(int axis) const {
    Grid g;
    Eigen::AlignedBox2d box;
    for (auto t : shell_) {
      for (auto v : m_.triangles[t]) box.extend(project(m_.vertices[v], axis));
    }
    g.lo = box.min();
    g.hi = box.max();
    // About one cell per triangle: a shell's triangles are of a size with its cells.
    const int res = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(shell_.size())))), 1, 2048);
    g.cell = std::max(box.sizes().maxCoeff() / res, std::numeric_limits<double>::min());
    for (int k = 0; k < 2; ++k) g.n[k] = std::max(1, static_cast<int>((g.hi[k] - g.lo[k]) / g.cell) + 1);
    g.start.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {  // count, then fill
      std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
      if (pass == 1) g.items.resize(g.start.back());
      for (std::size_t i = 0; i < shell_.size(); ++i) {
        Eigen::AlignedBox2d tb;
        for (auto v : m_.triangles[shell_[i]]) tb.extend(project(m_.vertices[v], axis));
        for (int a = g.index(0, tb.min()[0]); a <= g.index(0, tb.max()[0]); ++a) {
          for (int b = g.index(1, tb.min()[1]); b <= g.index(1, tb.max()[1]); ++b) {
            const std::size_t c = static_cast<std::size_t>(a) * g.n[1] + b;
            if (pass == 0) ++g.start[c + 1];
            else g.items[fill[c]++] = static_cast<std::uint32_t>(i);
          }
        }
      }
      if (pass == 0) std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
    }
    return g;
  }

  enum class Cross { kMiss, kHit, kEdge };

  // Whether the line through p along `axis` crosses triangle abc, and where (t along the axis).
  // A line through an edge or a vertex (within rounding) is kEdge: which of the neighbouring
  // triangles it crosses is the rounding's choice, so such a line does not vote.
  static Cross cross(const std::array<Eigen::Vector3d, 3>& tri, const Eigen::Vector3d& p, int axis, double& t) {
    std::array<Eigen::Vector2d, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = project(tri[k] - p, axis);
    double w[3];
    for (int k = 0; k < 3; ++k) w[k] = q[k].x() * q[(k + 1) % 3].y() - q[k].y() * q[(k + 1) % 3].x();
    const double area2 = w[0] + w[1] + w[2];
    if (area2 == 0.0) return Cross::kMiss;  // parallel to the line: its neighbours' edges tell
    bool near = false;
    for (int k = 0; k < 3; ++k) {
      const double eps = 1e-10 * q[k].norm() * q[(k + 1) % 3].norm();
      if (std::abs(w[k]) <= eps) near = true;
      else if ((w[k] < 0.0) != (area2 < 0.0)) return Cross::kMiss;
    }
    const Eigen::Vector3d n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
    t = n.dot(tri[0] - p) / n[axis];
    return near ? Cross::kEdge : Cross::kHit;
  }

  void line(int axis, const Eigen::Vector3d& p, bool& ambiguous, int& crossings, double& clearance) const {
    const Grid& g = grids_[axis];
    const Eigen::Vector2d x = project(p, axis);
    if ((x.array() < g.lo.array()).any() || (x.array() > g.hi.array()).any()) return;  // misses the shell
    const std::size_t c = static_cast<std::size_t>(g.index(0, x[0])) * g.n[1] + g.index(1, x[1]);
    for (std::uint32_t i = g.start[c]; i < g.start[c + 1]; ++i) {
      const auto& f = m_.triangles[shell_[g.items[i]]];
      double t = 0.0;
      const Cross k = cross({m_.vertices[f[0]], m_.vertices[f[1]], m_.vertices[f[2]]}, p, axis, t);
      if (k == Cross::kMiss) continue;
      clearance = std::min(clearance, std::abs(t));
      if (k == Cross::kEdge || std::abs(t) <= on_surface_) ambiguous = true;
      else if (t > 0.0) ++crossings;
    }
  }

  const TriangleMesh& m_;
  const std::vector<std::uint32_t>& shell_;
  double on_surface_;
  Grid grids_[3];
};

// The winding number of a closed shell about p: ±1 inside (the sign is the shell's orientation), 0
// outside; the sum of its triangles' solid angles (Van Oosterom and Strackee) over 4π. None when p
// lies on the shell's surface (in the plane of a triangle, within it or on its edges: a vertex of a
// body standing on another or welded to it), where the sum is 0, ±1 or between as the rounding falls.
std::optional<double> winding_number(const TriangleMesh& m, const std::vector<std::uint32_t>& shell, const Eigen::Vector3d& p) {
  double sum = 0.0;
  for (auto t : shell) {
    const auto& f = m.triangles[t];
    const Eigen::Vector3d a = m.vertices[f[0]] - p, b = m.vertices[f[1]] - p, c = m.vertices[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double triple = a.dot(b.cross(c));
    const double cosines = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    // In the triangle's plane, cosines > 0 outside it and < 0 within; near 0 on its edges.
    if (std::abs(triple) <= 1e-9 * la * lb * lc && cosines <= 1e-9 * la * lb * lc) return std::nullopt;
    sum += 2.0 * std::atan2(triple, cosines);
  }
  return sum / (4.0 * kPi);
}

// The first 64 vertices of `inner` (of its triangles, in order), bounding the cost of a test.
template <typename F>
void for_samples(const TriangleMesh& m, const std::vector<std::uint32_t>& inner, F&& f) {
  constexpr int kTries = 64;
  int tries = 0;
  for (auto t : inner) {
    for (auto v : m.triangles[t]) {
      if (!f(m.vertices[v]) || ++tries == kTries) return;
    }
  }
}

// Whether shell `inner` lies inside shell `outer`, whatever the orientation of either. Shells
// meant to nest may still touch or cross by float noise (a die resting on a cavity floor, written
// as float32): the vertices near `outer`'s surface are the ones noise can put on the wrong side, so
// the sample farthest from it decides. Where every sample's rays graze edges (a shell aligned with
// the other's tessellation), the first sample off the surface decides by its winding number, the
// slow way. A shell whose samples all lie on the other's is taken to be beside it, not in it.
bool is_inside(const TriangleMesh& m, const std::vector<std::uint32_t>& inner, const std::vector<std::uint32_t>& outer,
               const ShellRays& rays) {
  double best = -1.0;
  bool inside = false;
  for_samples(m, inner, [&](const Eigen::Vector3d& p) {
    const ShellRays::Probe probe = rays.probe(p);
    if (probe.inside != probe.outside && probe.clearance > best) {
      best = probe.clearance;
      inside = probe.inside > probe.outside;
    }
    return true;
  });
  if (best >= 0.0) return inside;
  for_samples(m, inner, [&](const Eigen::Vector3d& p) {
    const auto w = winding_number(m, outer, p);
    if (w) inside = std::abs(*w) > 0.5;
    return !w;
  });
  return inside;
}

// How many other shells of the part enclose each shell: 0 for a body, 1 for a cavity in it, 2 for
// a body inside that cavity.
std::vector<int> nesting_depths(const TriangleMesh& m, const std::vector<std::vector<std::uint32_t>>& shells) {
  std::vector<Eigen::AlignedBox3d> bounds(shells.size());
  Eigen::AlignedBox3d all;
  for (std::size_t s = 0; s < shells.size(); ++s) {
    for (auto t : shells[s]) {
      for (auto v : m.triangles[t]) bounds[s].extend(m.vertices[v]);
    }
    all.extend(bounds[s]);
  }
  // The bounds first (most shells of a many-body part are far from each other), with a margin for
  // the float noise that lets a body resting on a cavity's floor poke through it.
  const double margin = 1e-4 * extent_of(all);
  std::vector<int> depth(shells.size(), 0);
  for (std::size_t o = 0; o < shells.size(); ++o) {
    const Eigen::AlignedBox3d grown(bounds[o].min().array() - margin, bounds[o].max().array() + margin);
    std::optional<ShellRays> rays;  // built only for a shell that may hold another
    for (std::size_t s = 0; s < shells.size(); ++s) {
      if (s == o || !grown.contains(bounds[s])) continue;
      if (!rays) rays.emplace(m, shells[o], 1e-9 * extent_of(all));
      if (is_inside(m, shells[s], shells[o], *rays)) ++depth[s];
    }
  }
  return depth;
}

// Turns inside out each shell whose normals point into the material: a shell at an even nesting
// depth (a body) must enclose a positive volume, one at an odd depth (a cavity) a negative one.
// Judging the whole part by its volume's sign left a small inverted body beside a larger good one
// inverted, and turned a good one with a larger inverted one.
void orient_shells(MeshPart& part, std::vector<std::string>& repairs) {
  const auto shells = shells_of(part.mesh);
  const std::vector<int> depth = shells.size() > 1 ? nesting_depths(part.mesh, shells) : std::vector<int>{0};
  std::size_t turned = 0;
  for (std::size_t s = 0; s < shells.size(); ++s) {
    const double v = signed_volume(part.mesh, shells[s]);
    if (!(depth[s] % 2 == 0 ? v < 0.0 : v > 0.0)) continue;
    for (auto t : shells[s]) std::swap(part.mesh.triangles[t][1], part.mesh.triangles[t][2]);
    ++turned;
  }
  if (turned == 0) return;
  if (shells.size() == 1) {
    repairs.push_back("part '" + part.name + "' had inward normals: turned inside out");
  } else {
    repairs.push_back("part '" + part.name + "': " + std::to_string(turned) + " of " + std::to_string(shells.size()) +
                      " shells had inward normals: turned inside out");
  }
}

// `dropped`: the degenerate triangles dropped from this part, which can open a surface that only a
// zero-area triangle closed (a T-junction's sliver): the message says so.
void check_closed(const std::filesystem::path& path, MeshPart& part, std::size_t dropped, std::vector<std::string>& repairs) {
  const std::size_t open = open_edge_count(part.mesh);
  if (open > 0) {
    const std::string after =
        dropped == 0 ? "" : " after dropping its " + std::to_string(dropped) +
                                " degenerate triangles (zero-area ones can be what closed a seam, as at a T-junction)";
    fail(path, "part '" + part.name + "' is not closed" + after + ": " + std::to_string(open) +
                   " edges are not shared by exactly two triangles in opposite directions (a grasp needs a closed, "
                   "consistently oriented surface)");
  }
  orient_shells(part, repairs);
}

}  // namespace

TriangleMesh LoadedMesh::combined() const {
  TriangleMesh m;
  for (const auto& p : parts) m.append(p.mesh);
  return m;
}

double length_unit_scale(const std::string& units) {
  if (units == "m") return 1.0;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  return 0.0;
}

std::size_t weld_and_drop_degenerate(TriangleMesh& mesh) {
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<Eigen::Vector3d> welded;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const auto [it, added] = index.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, static_cast<std::uint32_t>(welded.size()));
    if (added) welded.push_back(v);
    remap[i] = it->second;
  }
  const Eigen::AlignedBox3d b = mesh.bounds();
  const double extent = b.isEmpty() ? 0.0 : b.sizes().maxCoeff();
  const double min_area = 1e-12 * extent * extent;
  std::vector<std::array<std::uint32_t, 3>> kept;
  for (const auto& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    const double area = 0.5 * (welded[w[1]] - welded[w[0]]).cross(welded[w[2]] - welded[w[0]]).norm();
    if (!(area > min_area)) continue;
    kept.push_back(w);
  }
  const std::size_t dropped = mesh.triangles.size() - kept.size();
  // Keep only the vertices still used, in order of first use.
  std::vector<std::int64_t> used(welded.size(), -1);
  mesh.vertices.clear();
  for (auto& t : kept) {
    for (auto& i : t) {
      if (used[i] < 0) {
        used[i] = static_cast<std::int64_t>(mesh.vertices.size());
        mesh.vertices.push_back(welded[i]);
      }
      i = static_cast<std::uint32_t>(used[i]);
    }
  }
  mesh.triangles = std::move(kept);
  return dropped;
}

std::size_t open_edge_count(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  }
  std::size_t open = 0;
  for (const auto& [edge, count] : directed) {
    const auto rev = directed.find({edge.second, edge.first});
    if (count != 1 || rev == directed.end() || rev->second != 1) ++open;
  }
  return open;
}

LoadedMesh read_mesh_file(const std::filesystem::path& path, const MeshReadOptions& o) {
  check_arg(std::isfinite(o.scale) && o.scale > 0.0, "garrt::shape::read_mesh_file", "scale: must be > 0");
  LoadedMesh out;
  bool metres = false;
  std::vector<MeshPart> parts = import_parts(path, o, metres);
  std::size_t dropped = 0, total = 0;
  for (auto& p : parts) {
    total += p.mesh.triangles.size();
    for (auto& v : p.mesh.vertices) v = o.scale * v;
  }
  if (total == 0) fail(path, "no triangles in the file");
  // The size before the degenerate triangles: their threshold is relative to the extent, so a
  // stray vertex or an absurd scale would otherwise be reported as degenerate triangles.
  // The size in the file's axes, before the frame moves it.
  const Eigen::AlignedBox3d scaled = used_bounds(parts);
  const double size = extent_of(scaled);
  check_size(path, scaled, o, metres);
  for (auto& p : parts) {
    for (auto& v : p.mesh.vertices) v = o.frame_T_file * v;
  }
  const Eigen::AlignedBox3d placed = used_bounds(parts);
  const double far = placed.isEmpty() ? 0.0 : std::max(placed.min().lpNorm<Eigen::Infinity>(), placed.max().lpNorm<Eigen::Infinity>());
  if (size > 0.0 && !(far <= 1e6 * size)) {
    fail(path, "the mesh lies " + number(far) + " m from the frame's origin, over 10^6 times its size of " + number(size) +
                   " m (its coordinates would lose their digits): is the frame's xyz in the file's units?");
  }
  std::map<std::string, std::size_t> dropped_in;  // per part
  for (auto& p : parts) {
    dropped_in[p.name] = weld_and_drop_degenerate(p.mesh);
    dropped += dropped_in[p.name];
  }
  parts.erase(std::remove_if(parts.begin(), parts.end(), [](const MeshPart& p) { return p.mesh.triangles.empty(); }),
              parts.end());
  if (parts.empty()) fail(path, "all " + std::to_string(total) + " triangles are degenerate (zero area)");
  if (dropped > 0) out.repairs.push_back("dropped " + std::to_string(dropped) + " degenerate triangles (zero area or a repeated vertex)");
  if (o.require_closed) {
    for (auto& p : parts) check_closed(path, p, dropped_in[p.name], out.repairs);
  }
  out.parts = std::move(parts);
  return out;
}

MeshFormat mesh_format_for(const std::filesystem::path& path, bool binary_stl) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return binary_stl ? MeshFormat::kStlBinary : MeshFormat::kStlAscii;
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  throw InvalidArgument(path.string() + ": unknown mesh format '" + ext + "' (expected .stl, .obj or .ply)");
}

namespace {

// Coordinates as float32; magnitudes below 1e-12 (rounding noise such as cos 90°) as 0, which every
// reader parses alike (assimp's ASCII parsers round tiny exponents differently from a binary float).
double written(double x) { return std::abs(x) < 1e-12 ? 0.0 : static_cast<double>(static_cast<float>(x)); }

std::string f32(double x) {
  x = written(x);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(x)));
  return buf;
}

std::string f32(const Eigen::Vector3d& v) { return f32(v.x()) + " " + f32(v.y()) + " " + f32(v.z()); }

Eigen::Vector3d facet_normal(const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
  const Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
  return n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
}

void put_f32(std::ostream& os, double x) {
  const float f = static_cast<float>(written(x));
  char b[4];
  std::memcpy(b, &f, 4);  // little-endian hosts (x86-64, aarch64)
  os.write(b, 4);
}

void write_stl_binary(std::ostream& os, const TriangleMesh& m) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "garrt binary STL");
  os.write(header, 80);
  const auto n = static_cast<std::uint32_t>(m.triangles.size());
  char count[4];
  std::memcpy(count, &n, 4);
  os.write(count, 4);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d nrm = facet_normal(m, t);
    for (int k = 0; k < 3; ++k) put_f32(os, nrm[k]);
    for (auto i : t) {
      for (int k = 0; k < 3; ++k) put_f32(os, m.vertices[i][k]);
    }
    os.write("\0\0", 2);
  }
}

}  // namespace

void write_mesh(std::ostream& os, const std::vector<MeshPart>& parts, MeshFormat format) {
  switch (format) {
    case MeshFormat::kStlAscii:
      for (const auto& p : parts) {
        os << "solid " << p.name << '\n';
        for (const auto& t : p.mesh.triangles) {
          os << "  facet normal " << f32(facet_normal(p.mesh, t)) << "\n    outer loop\n";
          for (auto i : t) os << "      vertex " << f32(p.mesh.vertices[i]) << '\n';
          os << "    endloop\n  endfacet\n";
        }
        os << "endsolid " << p.name << '\n';
      }
      return;
    case MeshFormat::kStlBinary: {
      TriangleMesh all;
      for (const auto& p : parts) all.append(p.mesh);
      write_stl_binary(os, all);
      return;
    }
    case MeshFormat::kObj: {
      std::size_t base = 1;
      for (const auto& p : parts) {
        os << "o " << p.name << '\n';
        for (const auto& v : p.mesh.vertices) os << "v " << f32(v) << '\n';
        for (const auto& t : p.mesh.triangles) os << "f " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << '\n';
        base += p.mesh.vertices.size();
      }
      return;
    }
    case MeshFormat::kPly: {
      TriangleMesh all;
      for (const auto& p : parts) all.append(p.mesh);
      os << "ply\nformat ascii 1.0\ncomment garrt mesh\nelement vertex " << all.vertices.size()
         << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << all.triangles.size()
         << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (const auto& v : all.vertices) os << f32(v) << '\n';
      for (const auto& t : all.triangles) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
      return;
    }
  }
}

}  // namespace garrt::shape
