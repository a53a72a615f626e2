// AABB tree over a closed mesh: ray first hit (Möller–Trumbore), oriented box vs triangle
// (separating axes, Akenine-Möller), inside test by crossing parity.

#include "mesh_solid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace garrt::grasp::internal {

namespace {

constexpr int kLeaf = 4;

// Möller–Trumbore; t of the crossing or −1.
double ray_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return -1.0;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  return e2.dot(q) * inv;
}

bool ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d, double t_max, const Eigen::AlignedBox3d& b) {
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double ta = (b.min()[k] - o[k]) * inv_d[k], tb = (b.max()[k] - o[k]) * inv_d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Triangle (in the box frame) against the box [−h, h]: separating axis test over 13 axes.
bool triangle_box(const Eigen::Vector3d& v0, const Eigen::Vector3d& v1, const Eigen::Vector3d& v2, const Eigen::Vector3d& h) {
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > h[k] || std::max({v0[k], v1[k], v2[k]}) < -h[k]) return false;
  }
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Eigen::Vector3d n = e[0].cross(e[1]);
  if (std::abs(n.dot(v0)) > h.dot(n.cwiseAbs())) return false;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k).cross(e[i]);
      const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
      const double r = h.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

}  // namespace

MeshSolid::MeshSolid(const shape::TriangleMesh& mesh, std::vector<int> triangle_part) : part_(std::move(triangle_part)) {
  for (const auto& t : mesh.triangles) {
    tri_.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
    const Eigen::Vector3d n = (tri_.back().b - tri_.back().a).cross(tri_.back().c - tri_.back().a);
    normals_.push_back(n.normalized());
  }
  if (part_.size() != tri_.size()) part_.assign(tri_.size(), 0);
  parts_ = part_.empty() ? 1 : *std::max_element(part_.begin(), part_.end()) + 1;
  order_.resize(tri_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
  nodes_.reserve(2 * tri_.size() / kLeaf + 2);
  if (!tri_.empty()) build(0, static_cast<int>(tri_.size()));
}

int MeshSolid::build(int first, int count) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, centres;
  for (int i = first; i < first + count; ++i) {
    const Tri& t = tri_[order_[i]];
    box.extend(t.a).extend(t.b).extend(t.c);
    centres.extend(((t.a + t.b + t.c) / 3.0).eval());
  }
  nodes_[id].box = box;
  if (count <= kLeaf) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  int axis = 0;
  centres.sizes().maxCoeff(&axis);
  const int mid = first + count / 2;
  auto key = [&](std::uint32_t i) { return tri_[i].a[axis] + tri_[i].b[axis] + tri_[i].c[axis]; };
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](std::uint32_t x, std::uint32_t y) { return key(x) < key(y) || (key(x) == key(y) && x < y); });
  const int l = build(first, mid - first);
  const int r = build(mid, first + count - mid);
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

bool MeshSolid::first_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, Hit& hit) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  double best = t_max;
  bool found = false;
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!ray_box(o, inv, best, n.box)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const std::uint32_t k = order_[i];
        const double t = ray_triangle(o, d, tri_[k].a, tri_[k].b, tri_[k].c);
        if (t >= 0.0 && (t < best || (t == best && found && k < hit.triangle) || (!found && t <= best))) {
          best = t;
          hit.t = t;
          hit.triangle = k;
          found = true;
        }
      }
    } else if (top + 2 <= static_cast<int>(stack.size())) {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return found;
}

bool MeshSolid::box_meets_surface(const Eigen::Matrix3d& r, const Eigen::Vector3d& c, const Eigen::Vector3d& h) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d world_half = r.cwiseAbs() * h;
  const Eigen::AlignedBox3d query(c - world_half, c + world_half);
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!n.box.intersects(query)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const Tri& t = tri_[order_[i]];
        if (triangle_box(r.transpose() * (t.a - c), r.transpose() * (t.b - c), r.transpose() * (t.c - c), h)) return true;
      }
    } else if (top + 2 <= static_cast<int>(stack.size())) {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return false;
}

bool MeshSolid::parity_inside(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
  std::vector<int> crossings(static_cast<std::size_t>(parts_), 0);
  const Eigen::Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  const double far = std::numeric_limits<double>::infinity();
  std::array<int, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!ray_box(p, inv, far, n.box)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const std::uint32_t k = order_[i];
        if (ray_triangle(p, d, tri_[k].a, tri_[k].b, tri_[k].c) > 0.0) ++crossings[static_cast<std::size_t>(part_[k])];
      }
    } else if (top + 2 <= static_cast<int>(stack.size())) {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  for (int c : crossings) {
    if (c % 2 == 1) return true;
  }
  return false;
}

bool MeshSolid::contains(const Eigen::Vector3d& p) const {
  if (nodes_.empty() || !nodes_[0].box.contains(p)) return false;
  // Three skew directions: a ray through an edge or a vertex may count a crossing twice.
  static const Eigen::Vector3d dirs[3] = {Eigen::Vector3d(0.5773, 0.5781, 0.5763).normalized(),
                                          Eigen::Vector3d(-0.3119, 0.8467, 0.4309).normalized(),
                                          Eigen::Vector3d(0.7071, -0.1303, -0.6951).normalized()};
  int votes = 0;
  for (const auto& d : dirs) votes += parity_inside(p, d);
  return votes >= 2;
}

}  // namespace garrt::grasp::internal
