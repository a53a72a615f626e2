// Primitive shapes: description, validation, tessellation, volumes.

#include "garrt/shape/shape.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::shape {

namespace {

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

std::uint32_t add_vertex(TriangleMesh& m, const Eigen::Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

TriangleMesh box_mesh(const Box& b) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * b.size;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const std::uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

TriangleMesh cylinder_mesh(const Cylinder& c, int n) {
  TriangleMesh m;
  const double h = 0.5 * c.length;
  const std::uint32_t bottom = add_vertex(m, Eigen::Vector3d(0, 0, -h));
  const std::uint32_t top = add_vertex(m, Eigen::Vector3d(0, 0, h));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    m.vertices.emplace_back(c.radius * std::cos(a), c.radius * std::sin(a), -h);
    m.vertices.emplace_back(c.radius * std::cos(a), c.radius * std::sin(a), h);
  }
  for (int i = 0; i < n; ++i) {
    const auto j = static_cast<std::uint32_t>((i + 1) % n);
    const auto b0 = static_cast<std::uint32_t>(2 + 2 * i), t0 = b0 + 1;
    const std::uint32_t b1 = 2 + 2 * j, t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({top, t0, t1});
  }
  return m;
}

TriangleMesh sphere_mesh(const Sphere& s, int n) {
  TriangleMesh m;
  const int rings = std::max(2, n / 2);
  const std::uint32_t south = add_vertex(m, Eigen::Vector3d(0, 0, -s.radius));
  const std::uint32_t north = add_vertex(m, Eigen::Vector3d(0, 0, s.radius));
  for (int r = 1; r < rings; ++r) {
    const double polar = kPi * r / rings;  // from the south pole
    const double z = -s.radius * std::cos(polar), rho = s.radius * std::sin(polar);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      m.vertices.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  auto at = [&](int r, int i) { return static_cast<std::uint32_t>(2 + (r - 1) * n + ((i % n) + n) % n); };
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({south, at(1, i + 1), at(1, i)});
    m.triangles.push_back({north, at(rings - 1, i), at(rings - 1, i + 1)});
    for (int r = 1; r + 1 < rings; ++r) {
      m.triangles.push_back({at(r, i), at(r, i + 1), at(r + 1, i + 1)});
      m.triangles.push_back({at(r, i), at(r + 1, i + 1), at(r + 1, i)});
    }
  }
  return m;
}

}  // namespace

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& t) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(t * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& f : other.triangles) triangles.push_back({f[0] + base, f[1] + base, f[2] + base});
}

double TriangleMesh::volume() const {
  double six_v = 0.0;
  for (const auto& f : triangles) six_v += vertices[f[0]].dot(vertices[f[1]].cross(vertices[f[2]]));
  return six_v / 6.0;
}

bool TriangleMesh::is_closed() const {
  // Each directed edge must occur once, and its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : triangles) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[{f[k], f[(k + 1) % 3]}] > 1) return false;
    }
  }
  for (const auto& [edge, count] : directed) {
    if (directed.find({edge.second, edge.first}) == directed.end()) return false;
  }
  return !triangles.empty();
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

std::string describe(const Geometry& geometry) {
  std::ostringstream os;
  os.precision(6);
  std::visit(Overloaded{[&](const Box& b) { os << "box " << b.size.x() << " x " << b.size.y() << " x " << b.size.z(); },
                        [&](const Cylinder& c) { os << "cylinder r " << c.radius << " l " << c.length; },
                        [&](const Sphere& s) { os << "sphere r " << s.radius; },
                        [&](const TriangleMesh& m) { os << "mesh " << m.triangles.size() << " triangles"; }},
             geometry);
  return os.str();
}

std::string validate(const Geometry& geometry) {
  return std::visit(
      Overloaded{[](const Box& b) -> std::string {
                   return positive(b.size.x()) && positive(b.size.y()) && positive(b.size.z())
                              ? std::string()
                              : std::string("box size must be finite and > 0");
                 },
                 [](const Cylinder& c) -> std::string {
                   return positive(c.radius) && positive(c.length) ? std::string()
                                                                   : std::string("cylinder radius and length must be finite and > 0");
                 },
                 [](const Sphere& s) -> std::string {
                   return positive(s.radius) ? std::string() : std::string("sphere radius must be finite and > 0");
                 },
                 [](const TriangleMesh& m) -> std::string {
                   if (m.triangles.empty()) return "mesh has no triangles";
                   for (const auto& v : m.vertices) {
                     if (!v.allFinite()) return "mesh has a non-finite vertex";
                   }
                   for (const auto& f : m.triangles) {
                     for (auto i : f) {
                       if (i >= m.vertices.size()) return "mesh triangle index out of range";
                     }
                   }
                   return {};
                 }},
      geometry);
}

TriangleMesh tessellate(const Geometry& geometry, int segments) {
  check_arg(segments >= 3, "garrt::shape::tessellate", "segments must be >= 3, got ", segments);
  return std::visit(Overloaded{[](const Box& b) { return box_mesh(b); },
                               [&](const Cylinder& c) { return cylinder_mesh(c, segments); },
                               [&](const Sphere& s) { return sphere_mesh(s, segments); },
                               [](const TriangleMesh& m) { return m; }},
                    geometry);
}

double volume(const Geometry& geometry) {
  return std::visit(Overloaded{[](const Box& b) { return b.size.prod(); },
                               [](const Cylinder& c) { return kPi * c.radius * c.radius * c.length; },
                               [](const Sphere& s) { return 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius; },
                               [](const TriangleMesh& m) { return m.volume(); }},
                    geometry);
}

double bounding_radius(const Geometry& geometry) {
  return std::visit(Overloaded{[](const Box& b) { return 0.5 * b.size.norm(); },
                               [](const Cylinder& c) { return std::hypot(c.radius, 0.5 * c.length); },
                               [](const Sphere& s) { return s.radius; },
                               [](const TriangleMesh& m) {
                                 double r = 0.0;
                                 for (const auto& v : m.vertices) r = std::max(r, v.norm());
                                 return r;
                               }},
                    geometry);
}

}  // namespace garrt::shape
