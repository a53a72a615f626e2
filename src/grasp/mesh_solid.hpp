#pragma once
// Private to garrt::grasp: a closed triangle mesh with an AABB tree for the mesh grasp measure —
// first hit of a ray, overlap of an oriented box with the surface, point inside the solid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::grasp::internal {

class MeshSolid {
 public:
  /// @param triangle_part the part of each triangle; a point is inside when it is inside any part.
  MeshSolid(const shape::TriangleMesh& mesh, std::vector<int> triangle_part);

  struct Hit {
    double t = 0.0;
    std::uint32_t triangle = 0;
  };
  /// The nearest intersection with t in [0, t_max] of origin + t·dir (dir a unit vector).
  bool first_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, Hit& hit) const;
  /// True when the box centre + r·[−half, half] meets a triangle.
  bool box_meets_surface(const Eigen::Matrix3d& r, const Eigen::Vector3d& centre, const Eigen::Vector3d& half) const;
  /// True when p is inside a part (parity of crossings along three skew rays, majority vote).
  bool contains(const Eigen::Vector3d& p) const;
  /// Outward unit normal of a triangle.
  const Eigen::Vector3d& normal(std::uint32_t triangle) const { return normals_[triangle]; }
  std::size_t size() const { return tri_.size(); }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;      // children (internal node)
    int first = 0, count = 0;       // triangle range in order_ (leaf)
  };
  struct Tri {
    Eigen::Vector3d a, b, c;
  };
  int build(int first, int count);
  bool parity_inside(const Eigen::Vector3d& p, const Eigen::Vector3d& dir) const;

  std::vector<Tri> tri_;
  std::vector<Eigen::Vector3d> normals_;
  std::vector<int> part_;
  int parts_ = 1;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace garrt::grasp::internal
