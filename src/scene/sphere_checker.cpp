// The conservative broad phase: robot shapes covered by balls, tested against environment parts and
// against each other, a batch of states at a time (include/garrt/scene/sphere_checker.hpp).

#include "garrt/scene/sphere_checker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <variant>

#include "garrt/error.hpp"

namespace garrt::scene {

namespace {

constexpr double kTolerance = 1e-6;  // m: added to every ball; the depth a kCollision centre needs
constexpr std::size_t kB = SphereChecker::kBatch;
constexpr std::size_t kMaxUndecided = SphereChecker::kMaxUndecided;

std::vector<Ball> box_balls(const Eigen::Vector3d& half, double excess, int cap) {
  std::array<int, 3> n{1, 1, 1};
  auto cell = [&](int i) { return half[i] / n[static_cast<std::size_t>(i)]; };
  auto radius = [&] { return std::sqrt(cell(0) * cell(0) + cell(1) * cell(1) + cell(2) * cell(2)); };
  for (;;) {
    if (radius() - std::min({cell(0), cell(1), cell(2)}) <= excess) break;
    int i = 0;
    for (int j = 1; j < 3; ++j) i = cell(j) > cell(i) ? j : i;
    const int count = n[0] * n[1] * n[2];
    if (count / n[static_cast<std::size_t>(i)] * (n[static_cast<std::size_t>(i)] + 1) > cap) break;
    ++n[static_cast<std::size_t>(i)];
  }
  std::vector<Ball> out;
  const double r = radius();
  for (int a = 0; a < n[0]; ++a) {
    for (int b = 0; b < n[1]; ++b) {
      for (int c = 0; c < n[2]; ++c) {
        const Eigen::Vector3d idx(a, b, c);
        Ball ball;
        for (int i = 0; i < 3; ++i) ball.centre[i] = -half[i] + (2.0 * idx[i] + 1.0) * cell(i);
        ball.radius = r;
        out.push_back(ball);
      }
    }
  }
  return out;
}

// A chain of balls along z when the cylinder is longer than its radius, else the cells of its
// bounding prism's grid that meet the cylinder.
std::vector<Ball> cylinder_balls(double radius, double length, double excess, int cap) {
  const double half = 0.5 * length;
  if (radius <= length) {
    const double s_max = std::sqrt((radius + excess) * (radius + excess) - radius * radius);
    const int n = std::clamp(static_cast<int>(std::ceil(half / s_max)), 1, cap);
    const double s = half / n;
    std::vector<Ball> out;
    for (int k = 0; k < n; ++k) {
      out.push_back({Eigen::Vector3d(0.0, 0.0, -half + (2.0 * k + 1.0) * s), std::sqrt(radius * radius + s * s), true});
    }
    return out;
  }
  std::vector<Ball> grid = box_balls(Eigen::Vector3d(radius, radius, half), excess, cap), out;
  const double cell_x = grid.empty() ? 0.0 : radius - std::fabs(grid.front().centre.x());  // half-edge in x
  const double cell_y = grid.empty() ? 0.0 : radius - std::fabs(grid.front().centre.y());
  for (const Ball& b : grid) {
    // Nearest point of the cell to the axis, in the x-y plane.
    const double dx = std::max(0.0, std::fabs(b.centre.x()) - cell_x);
    const double dy = std::max(0.0, std::fabs(b.centre.y()) - cell_y);
    if (dx * dx + dy * dy > radius * radius) continue;
    out.push_back(b);
    out.back().centre_inside = b.centre.head<2>().norm() <= radius;
  }
  return out;
}

}  // namespace

std::vector<Ball> covering_balls(const shape::Geometry& geometry, double max_excess, int max_balls) {
  constexpr const char* kWhere = "garrt::scene::covering_balls";
  const std::string why = shape::validate(geometry);
  check_arg(why.empty(), kWhere, why);
  check_arg(std::isfinite(max_excess) && max_excess > 0.0, kWhere, "max_excess must be > 0");
  check_arg(max_balls >= 1, kWhere, "max_balls must be >= 1");
  return std::visit(
      shape::Overloaded{
          [&](const shape::Box& b) { return box_balls(0.5 * b.size, max_excess, max_balls); },
          [&](const shape::Cylinder& c) { return cylinder_balls(c.radius, c.length, max_excess, max_balls); },
          [&](const shape::Sphere& s) { return std::vector<Ball>{{Eigen::Vector3d::Zero(), s.radius, true}}; },
          [&](const shape::TriangleMesh& m) {
            const Eigen::AlignedBox3d box = m.bounds();
            // Half-edges of at least 1e-9 m so that a flat mesh still gets balls.
            std::vector<Ball> out = box_balls((0.5 * box.sizes()).cwiseMax(1e-9), max_excess, max_balls);
            for (Ball& ball : out) {
              ball.centre += box.center();
              ball.centre_inside = false;  // FCL sees the mesh's surface only
            }
            return out;
          }},
      geometry);
}

namespace {

// The robot geometry grown by the padding, as CollisionWorld grows it (meshes are not grown).
shape::Geometry padded(const shape::Geometry& g, double p) {
  return std::visit(shape::Overloaded{[&](const shape::Box& b) -> shape::Geometry {
                                        return shape::Box{(b.size.array() + 2.0 * p).matrix()};
                                      },
                                      [&](const shape::Cylinder& c) -> shape::Geometry {
                                        return shape::Cylinder{c.radius + p, c.length + 2.0 * p};
                                      },
                                      [&](const shape::Sphere& s) -> shape::Geometry { return shape::Sphere{s.radius + p}; },
                                      [&](const shape::TriangleMesh& m) -> shape::Geometry { return m; }},
                    g);
}

// An environment part: a box, ball or cylinder in its own frame (local = rot · (p − origin)).
struct Part {
  enum Kind { kBox, kBall, kCylinder } kind = kBox;
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half-edges; cylinder: (radius, −, half length)
  double radius = 0.0;                             // ball radius
  bool solid = true;                               // false: a box around mesh triangles
  Eigen::AlignedBox3d box;                         // world-frame bounds
};

// World bounds of a part (a cylinder by its bounding prism).
Eigen::AlignedBox3d part_box(const Part& p) {
  Eigen::Vector3d h = p.half;
  if (p.kind == Part::kBall) h = Eigen::Vector3d::Constant(p.radius);
  if (p.kind == Part::kCylinder) h = Eigen::Vector3d(p.half.x(), p.half.x(), p.half.z());
  const Eigen::Vector3d e = p.rot.transpose().cwiseAbs() * h;
  return Eigen::AlignedBox3d(p.origin - e, p.origin + e);
}

// The parts of one environment shape: a primitive is one solid part; a mesh is the world-aligned
// boxes of clusters of its triangles, inside the box of all of them (`bound`).
struct Group {
  int env = -1;
  bool has_bound = false;
  Part bound;
  std::vector<Part> parts;
};

Part aabb_part(const Eigen::AlignedBox3d& box) {
  Part p;
  p.origin = box.center();
  p.half = (0.5 * box.sizes()).cwiseMax(0.0);
  p.solid = false;
  p.box = box;
  return p;
}

Part primitive_part(const shape::Shape& s) {
  Part p;
  p.rot = s.pose.linear().transpose();
  p.origin = s.pose.translation();
  std::visit(shape::Overloaded{[&](const shape::Box& b) { p.half = 0.5 * b.size; },
                               [&](const shape::Cylinder& c) {
                                 p.kind = Part::kCylinder;
                                 p.half = Eigen::Vector3d(c.radius, 0.0, 0.5 * c.length);
                               },
                               [&](const shape::Sphere& b) {
                                 p.kind = Part::kBall;
                                 p.radius = b.radius;
                               },
                               [&](const shape::TriangleMesh&) {}},
             s.geometry);
  p.box = part_box(p);
  return p;
}

// Clusters of at most `leaf` triangles by recursive median splits along the longest axis.
void mesh_leaves(const std::vector<Eigen::AlignedBox3d>& tri_boxes, std::vector<int> ids, int leaf,
                 std::vector<Part>& out) {
  Eigen::AlignedBox3d all;
  for (int i : ids) all.extend(tri_boxes[static_cast<std::size_t>(i)]);
  if (static_cast<int>(ids.size()) <= leaf) {
    out.push_back(aabb_part(all));
    return;
  }
  int axis = 0;
  all.sizes().maxCoeff(&axis);
  const auto mid = ids.begin() + static_cast<std::ptrdiff_t>(ids.size() / 2);
  std::nth_element(ids.begin(), mid, ids.end(), [&](int a, int b) {
    return tri_boxes[static_cast<std::size_t>(a)].center()[axis] < tri_boxes[static_cast<std::size_t>(b)].center()[axis];
  });
  mesh_leaves(tri_boxes, std::vector<int>(ids.begin(), mid), leaf, out);
  mesh_leaves(tri_boxes, std::vector<int>(mid, ids.end()), leaf, out);
}

Group mesh_group(const shape::TriangleMesh& m, const Eigen::Isometry3d& pose, int leaf) {
  std::vector<Eigen::AlignedBox3d> tri_boxes;
  Eigen::AlignedBox3d all;
  for (const auto& t : m.triangles) {
    Eigen::AlignedBox3d b;
    for (const auto v : t) b.extend(pose * m.vertices[v]);
    tri_boxes.push_back(b);
    all.extend(b);
  }
  std::vector<int> ids(tri_boxes.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  Group g;
  g.has_bound = true;
  g.bound = aabb_part(all);
  mesh_leaves(tri_boxes, ids, std::max(1, leaf), g.parts);
  return g;
}

// The lanes of one quantity, as an Eigen array (its operations run on SIMD packets).
using Lane = Eigen::Array<double, static_cast<int>(kB), 1>;
using LaneMask = Eigen::Array<bool, static_cast<int>(kB), 1>;
using LaneMap = Eigen::Map<const Lane>;

// Squared distance from lane points to a solid of kind K, and the depth (signed distance, negative
// inside) of the points.
template <int K>
EIGEN_STRONG_INLINE void part_distance(const Part& p, const double* x, const double* y, const double* z, Lane& d2, Lane& depth) {
  const Eigen::Matrix3d& m = p.rot;
  const Lane dx = LaneMap(x) - p.origin.x(), dy = LaneMap(y) - p.origin.y(), dz = LaneMap(z) - p.origin.z();
  const Lane lx = m(0, 0) * dx + m(0, 1) * dy + m(0, 2) * dz;
  const Lane ly = m(1, 0) * dx + m(1, 1) * dy + m(1, 2) * dz;
  const Lane lz = m(2, 0) * dx + m(2, 1) * dy + m(2, 2) * dz;
  if constexpr (K == Part::kBox) {
    const Lane qx = lx.abs() - p.half.x(), qy = ly.abs() - p.half.y(), qz = lz.abs() - p.half.z();
    d2 = qx.max(0.0).square() + qy.max(0.0).square() + qz.max(0.0).square();
    depth = qx.max(qy).max(qz);
  } else if constexpr (K == Part::kBall) {
    const Lane c = (lx.square() + ly.square() + lz.square()).sqrt() - p.radius;
    d2 = c.max(0.0).square();
    depth = c;
  } else {
    const Lane qr = (lx.square() + ly.square()).sqrt() - p.half.x(), qz = lz.abs() - p.half.z();
    d2 = qr.max(0.0).square() + qz.max(0.0).square();
    depth = qr.max(qz);
  }
}

// Lanes of ball centres against a part: `near` |= the ball (radius r) reaches it, `inside` |= the
// centre lies deeper than kTolerance inside it (only when `centre_inside`). Eigen arrays over the
// lanes, one instantiation per kind, so that the loops run on SIMD packets without branches.
__attribute__((flatten)) void test_part(const Part& p, const double* x, const double* y, const double* z, double r,
                                        const double* grow, std::uint8_t* near, std::uint8_t* inside, bool centre_inside) {
  Lane d2, depth;
  if (p.kind == Part::kBox) {
    part_distance<Part::kBox>(p, x, y, z, d2, depth);
  } else if (p.kind == Part::kBall) {
    part_distance<Part::kBall>(p, x, y, z, d2, depth);
  } else {
    part_distance<Part::kCylinder>(p, x, y, z, d2, depth);
  }
  const LaneMask hit = grow ? LaneMask(d2 <= (LaneMap(grow) + (r + kTolerance)).square())
                            : LaneMask(d2 <= (r + kTolerance) * (r + kTolerance));
  for (std::size_t k = 0; k < kB; ++k) near[k] |= static_cast<std::uint8_t>(hit[static_cast<Eigen::Index>(k)]);
  if (!(p.solid && centre_inside)) return;
  const LaneMask deep = depth < -kTolerance;
  for (std::size_t k = 0; k < kB; ++k) inside[k] |= static_cast<std::uint8_t>(deep[static_cast<Eigen::Index>(k)]);
}

// Lanes of two ball centres: `near` |= the balls (radii sum r) overlap.
__attribute__((flatten)) void test_balls(const double* ax, const double* ay, const double* az, const double* bx, const double* by,
                                         const double* bz, double r, const double* grow, std::uint8_t* near) {
  const Lane d2 = (LaneMap(ax) - LaneMap(bx)).square() + (LaneMap(ay) - LaneMap(by)).square() +
                  (LaneMap(az) - LaneMap(bz)).square();
  const LaneMask hit = grow ? LaneMask(d2 <= (LaneMap(grow) + (r + kTolerance)).square())
                            : LaneMask(d2 <= (r + kTolerance) * (r + kTolerance));
  for (std::size_t k = 0; k < kB; ++k) near[k] |= static_cast<std::uint8_t>(hit[static_cast<Eigen::Index>(k)]);
}

// Lanes still to decide: not yet in `a` nor in `b`, among `near`.
bool pending(std::uint8_t* near, const std::uint8_t* a, const std::uint8_t* b) {
  std::uint8_t left = 0;
  for (std::size_t k = 0; k < kB; ++k) {
    near[k] = static_cast<std::uint8_t>(near[k] & ~(a[k] | b[k]) & 1);
    left |= near[k];
  }
  return left != 0;
}

// The kB lane flags (0 or 1 each) as one word.
std::uint64_t lanes_word(const std::uint8_t* v) {
  std::uint64_t w = 0;
  std::memcpy(&w, v, sizeof w);
  return w;
}

bool any(const std::uint8_t* v) { return lanes_word(v) != 0; }

}  // namespace

// Centres of many balls over the lanes of a batch: x[i · kB + lane].
struct Lanes {
  std::vector<double> x, y, z;
  void resize(std::size_t balls) { x.assign(balls * kB, 0.0), y = x, z = x; }
  void set(std::size_t i, std::size_t k, const Eigen::Vector3d& c) {
    x[i * kB + k] = c.x(), y[i * kB + k] = c.y(), z[i * kB + k] = c.z();
  }
  const double* px(std::size_t i) const { return &x[i * kB]; }
  const double* py(std::size_t i) const { return &y[i * kB]; }
  const double* pz(std::size_t i) const { return &z[i * kB]; }
};

struct SphereChecker::Impl {
  struct Cluster {
    Ball bound;  // link frame, contains balls[first, first + count)
    std::size_t first = 0, count = 0;
  };
  struct RobotShape {
    int link = -1;
    int frame = -1;  // the link whose pose places the balls (below): `link` or a rigid ancestor
    Ball bound;  // link frame, contains every ball of the shape
    std::size_t first = 0, count = 0;  // its clusters
  };
  // The poses the balls need: a frame per link that an active joint moves (and the root), each the
  // pose of its parent frame times a rigid offset times the joint's motion; a link without an
  // active joint above it within its frame rides on that frame (its balls are stored in it).
  struct FrameStep {
    int frame = -1, parent = -1;  // link indices; parent −1: the root (pose world_T_base)
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
    int joint = -1;  // the active joint above `frame`
  };
  robot::RobotModel model;
  Eigen::Isometry3d world_T_base;
  std::vector<FrameStep> steps;  // parents first
  std::vector<int> link_frame;   // per link: the frame that places it
  std::vector<Ball> balls;  // link frame
  std::vector<Cluster> clusters;
  std::vector<RobotShape> shapes;
  std::vector<Group> groups;
  std::vector<std::vector<char>> env_allowed;    // [shape][group]
  std::vector<std::pair<int, int>> self_pairs;  // shape pairs of non-allowed link pairs
  // Scratch: link poses per lane, world centres of the shape bounds, clusters and balls.
  std::array<std::vector<Eigen::Isometry3d>, kB> poses;
  Lanes shape_c, cluster_c, ball_c;
  std::vector<char> fine_ready, cluster_ready;
  std::vector<Eigen::AlignedBox3d> shape_box;  // per shape: bounds of its bound ball over the lanes
  std::vector<Eigen::AlignedBox3d> cluster_box;  // per cluster, the same (set by ensure_fine())
  // Per lane of the last classify(): the pairs left undecided, and whether the lane is settled (in
  // collision, or more undecided pairs than noted), so that no further test can change what FCL does.
  struct LanePairs {
    std::size_t count = 0;
    bool overflow = false;
    std::array<ShapePair, kMaxUndecided> pairs{};
  };
  std::array<LanePairs, kB> lane_pairs{};
  // Joint boxes (classify() with half-widths): per shape and joint a bound (m/rad) on how far its
  // ball centres move; per self pair, the same for the joints that move one shape against the
  // other; the growth of the balls per shape (or pair) and lane of the current batch.
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix arm_rows, pair_arm_rows;   // (shapes or pairs) × joints, m/rad
  RowMatrix grow_rows, pair_grow_rows;  // (shapes or pairs) × kB
  Eigen::Matrix<double, Eigen::Dynamic, static_cast<int>(kB)> half_lanes;  // joints × kB
  std::vector<double> max_grow;
  bool growing = false;
  std::array<std::uint8_t, kB> settled{};
  int only_frame = -1;  // ≥ 0: classify() tests the shapes on this frame against the environment only

  Impl(const CollisionWorld& world, const SphereCheckerOptions& o) : model(world.model()), world_T_base(world.world_T_base()) {
    constexpr const char* kWhere = "garrt::scene::SphereChecker";
    check_arg(std::isfinite(o.max_excess) && o.max_excess > 0.0, kWhere, "max_excess must be > 0");
    check_arg(o.max_balls_per_shape >= 1 && o.mesh_leaf_triangles >= 1, kWhere, "counts must be >= 1");
    add_robot(world, o);
    add_environment(world, o);
    shape_c.resize(shapes.size());
    cluster_c.resize(clusters.size());
    ball_c.resize(balls.size());
    fine_ready.assign(shapes.size(), 0);
    cluster_ready.assign(clusters.size(), 0);
    cluster_box.resize(clusters.size());
    compute_arms();
  }

  Ball bounding_ball(std::size_t first, std::size_t count, const Eigen::Vector3d& centre) const {
    Ball bound{centre, 0.0, false};
    for (std::size_t i = first; i < first + count; ++i) {
      bound.radius = std::max(bound.radius, (balls[i].centre - centre).norm() + balls[i].radius);
    }
    return bound;
  }

  void add_shape(int link, const shape::Shape& s, double padding, const SphereCheckerOptions& o) {
    RobotShape rs;
    rs.link = link;
    rs.first = clusters.size();
    const std::size_t first_ball = balls.size();
    for (Ball b : covering_balls(padded(s.geometry, padding), o.max_excess, o.max_balls_per_shape)) {
      b.centre = s.pose * b.centre;
      balls.push_back(b);
    }
    for (std::size_t i = first_ball; i < balls.size(); i += 8) {
      Cluster c;
      c.first = i;
      c.count = std::min<std::size_t>(8, balls.size() - i);
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = i; j < i + c.count; ++j) mean += balls[j].centre / static_cast<double>(c.count);
      c.bound = bounding_ball(c.first, c.count, mean);
      clusters.push_back(c);
    }
    rs.count = clusters.size() - rs.first;
    rs.bound = bounding_ball(first_ball, balls.size() - first_ball, s.pose.translation());
    shapes.push_back(rs);
  }

  void add_robot(const CollisionWorld& world, const SphereCheckerOptions& o) {
    const auto& links = model.links();
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (const auto& s : links[l].collision) add_shape(static_cast<int>(l), s, world.options().padding, o);
    }
    set_frames();
    for (std::size_t a = 0; a < shapes.size(); ++a) {
      for (std::size_t b = a + 1; b < shapes.size(); ++b) {
        const auto& na = links[static_cast<std::size_t>(shapes[a].link)].name;
        const auto& nb = links[static_cast<std::size_t>(shapes[b].link)].name;
        if (shapes[a].link != shapes[b].link && !world.is_allowed(na, nb)) self_pairs.emplace_back(a, b);
      }
    }
  }

  // The frames (FrameStep), and every centre moved from its link's frame into its frame.
  void set_frames() {
    const auto& links = model.links();
    const auto& joints = model.joints();
    std::vector<Eigen::Isometry3d> t0;
    model.forward_kinematics(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof())), t0);
    std::vector<int> frame_of(links.size(), -1), depth(links.size(), 0);
    std::function<int(int)> frame = [&](int l) -> int {
      auto& f = frame_of[static_cast<std::size_t>(l)];
      if (f >= 0) return f;
      const int pj = links[static_cast<std::size_t>(l)].parent_joint;
      if (pj < 0) return f = l;
      const robot::Joint& j = joints[static_cast<std::size_t>(pj)];
      if (j.active_index >= 0) return f = l;
      return f = frame(j.parent_link);
    };
    for (std::size_t l = 0; l < links.size(); ++l) {
      frame(static_cast<int>(l));
      for (int a = static_cast<int>(l); links[static_cast<std::size_t>(a)].parent_joint >= 0;
           a = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(a)].parent_joint)].parent_link) {
        ++depth[l];
      }
    }
    steps.clear();
    for (std::size_t l = 0; l < links.size(); ++l) {
      if (frame_of[l] != static_cast<int>(l)) continue;
      FrameStep st;
      st.frame = static_cast<int>(l);
      const int pj = links[l].parent_joint;
      if (pj >= 0) {
        const robot::Joint& j = joints[static_cast<std::size_t>(pj)];
        st.parent = frame_of[static_cast<std::size_t>(j.parent_link)];
        st.offset = t0[static_cast<std::size_t>(st.parent)].inverse() * t0[static_cast<std::size_t>(j.parent_link)] * j.origin;
        st.joint = pj;
      }
      steps.push_back(st);
    }
    std::stable_sort(steps.begin(), steps.end(), [&](const FrameStep& a, const FrameStep& b) {
      return depth[static_cast<std::size_t>(a.frame)] < depth[static_cast<std::size_t>(b.frame)];
    });
    link_frame = frame_of;
    for (RobotShape& rs : shapes) {
      rs.frame = frame_of[static_cast<std::size_t>(rs.link)];
      const Eigen::Isometry3d f_T_l = t0[static_cast<std::size_t>(rs.frame)].inverse() * t0[static_cast<std::size_t>(rs.link)];
      rs.bound.centre = f_T_l * rs.bound.centre;
      for (std::size_t c = rs.first; c < rs.first + rs.count; ++c) {
        clusters[c].bound.centre = f_T_l * clusters[c].bound.centre;
        for (std::size_t i = clusters[c].first; i < clusters[c].first + clusters[c].count; ++i) balls[i].centre = f_T_l * balls[i].centre;
      }
    }
  }

  // World poses of the frames at q (entries of other links are left as they were).
  void frame_poses(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& out) const {
    out.resize(model.links().size());
    for (const FrameStep& st : steps) {
      const auto f = static_cast<std::size_t>(st.frame);
      if (st.parent < 0) {
        out[f] = world_T_base;
        continue;
      }
      const robot::Joint& j = model.joints()[static_cast<std::size_t>(st.joint)];
      out[f] = out[static_cast<std::size_t>(st.parent)] * st.offset;
      robot::apply_joint_motion(j, q[j.active_index], out[f]);
    }
  }

  void add_environment(const CollisionWorld& world, const SphereCheckerOptions& o) {
    const auto names = world.environment_names();
    for (std::size_t e = 0; e < names.size(); ++e) {
      for (const auto& s : world.environment_shapes(e)) {
        Group g;
        if (const auto* m = std::get_if<shape::TriangleMesh>(&s.geometry)) {
          g = mesh_group(*m, s.pose, o.mesh_leaf_triangles);
        } else {
          g.parts.push_back(primitive_part(s));
        }
        g.env = static_cast<int>(e);
        groups.push_back(std::move(g));
      }
    }
    const auto& links = model.links();
    for (const auto& rs : shapes) {
      std::vector<char> row;
      for (const auto& g : groups) {
        row.push_back(world.is_allowed(links[static_cast<std::size_t>(rs.link)].name, names[static_cast<std::size_t>(g.env)]) ? 1 : 0);
      }
      env_allowed.push_back(std::move(row));
    }
  }

  // Link poses of the n states; the lanes beyond n repeat the last state (every kernel runs kB lanes).
  void place(const Eigen::Ref<const Eigen::MatrixXd>& states, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) frame_poses(states.col(static_cast<Eigen::Index>(k)), poses[k]);
    for (std::size_t k = n; k < kB; ++k) poses[k] = poses[n - 1];
    shape_box.resize(shapes.size());
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      shape_box[s].setEmpty();
      for (std::size_t k = 0; k < kB; ++k) {
        const Eigen::Vector3d c = poses[k][static_cast<std::size_t>(shapes[s].frame)] * shapes[s].bound.centre;
        shape_c.set(s, k, c);
        shape_box[s].extend(c);
      }
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(shapes[s].bound.radius + max_grow[s] + kTolerance);
      shape_box[s] = Eigen::AlignedBox3d(shape_box[s].min() - r, shape_box[s].max() + r);
    }
    std::fill(fine_ready.begin(), fine_ready.end(), 0);
  }

  void ensure_fine(std::size_t s) {
    if (fine_ready[s]) return;
    fine_ready[s] = 1;
    const RobotShape& rs = shapes[s];
    for (std::size_t c = rs.first; c < rs.first + rs.count; ++c) {
      cluster_ready[c] = 0;
      cluster_box[c].setEmpty();
      for (std::size_t k = 0; k < kB; ++k) {
        const Eigen::Vector3d x = poses[k][static_cast<std::size_t>(rs.frame)] * clusters[c].bound.centre;
        cluster_c.set(c, k, x);
        cluster_box[c].extend(x);
      }
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(clusters[c].bound.radius + max_grow[s] + kTolerance);
      cluster_box[c] = Eigen::AlignedBox3d(cluster_box[c].min() - r, cluster_box[c].max() + r);
    }
  }

  // World centres of the balls of cluster c (of a shape that ensure_fine() placed; `frame`: its frame).
  void ensure_balls(std::size_t c, int frame) {
    if (cluster_ready[c]) return;
    cluster_ready[c] = 1;
    for (std::size_t k = 0; k < kB; ++k) {
      const Eigen::Isometry3d& t = poses[k][static_cast<std::size_t>(frame)];
      for (std::size_t i = clusters[c].first; i < clusters[c].first + clusters[c].count; ++i) ball_c.set(i, k, t * balls[i].centre);
    }
  }

  // The balls of cluster c against part p.
  void cluster_vs_part(std::size_t c, std::size_t s, const Part& p, std::uint8_t* unknown, std::uint8_t* certain) {
    if (!cluster_box[c].intersects(p.box)) return;
    std::array<std::uint8_t, kB> near{}, ignored{};
    const double* g = shape_growth(s);
    test_part(p, cluster_c.px(c), cluster_c.py(c), cluster_c.pz(c), clusters[c].bound.radius, g, near.data(), ignored.data(), false);
    if (!any(near.data())) return;
    ensure_balls(c, shapes[s].frame);
    for (std::size_t i = clusters[c].first; i < clusters[c].first + clusters[c].count; ++i) {
      test_part(p, ball_c.px(i), ball_c.py(i), ball_c.pz(i), balls[i].radius, g, unknown, certain, balls[i].centre_inside);
    }
  }

  // The shape against one group: `unknown` |= a ball reaches a part (a primitive), or the shape's
  // bounding ball reaches a box of the mesh's triangles (a mesh: FCL's own hierarchy decides such a
  // pair faster than the balls do, measured on the mug; the boxes keep far shapes away from FCL).
  void shape_vs_group(std::size_t s, const Group& g, std::uint8_t* unknown, std::uint8_t* certain) {
    const RobotShape& rs = shapes[s];
    const double *x = shape_c.px(s), *y = shape_c.py(s), *z = shape_c.pz(s);
    const Part& first = g.has_bound ? g.bound : g.parts.front();
    if (!shape_box[s].intersects(first.box)) return;  // the lanes' bounds miss the part's
    std::array<std::uint8_t, kB> near{}, ignored{};
    const double* grown = shape_growth(s);
    test_part(first, x, y, z, rs.bound.radius, grown, near.data(), ignored.data(), false);
    if (!pending(near.data(), settled.data(), certain)) return;
    if (g.has_bound) {
      for (const Part& p : g.parts) {
        if (!shape_box[s].intersects(p.box)) continue;
        std::array<std::uint8_t, kB> part_near{};
        test_part(p, x, y, z, rs.bound.radius, grown, part_near.data(), ignored.data(), false);
        for (std::size_t k = 0; k < kB; ++k) unknown[k] |= near[k] & part_near[k];
        if (!pending(near.data(), unknown, settled.data())) return;  // every lane near is undecided
      }
      return;
    }
    ensure_fine(s);
    for (std::size_t c = rs.first; c < rs.first + rs.count; ++c) cluster_vs_part(c, s, first, unknown, certain);
  }

  // Two shapes' balls: `unknown` |= some pair overlaps.
  void shape_vs_shape(std::size_t pair, std::uint8_t* unknown, const std::uint8_t* certain) {
    const auto a = static_cast<std::size_t>(self_pairs[pair].first), b = static_cast<std::size_t>(self_pairs[pair].second);
    const double* g = pair_growth(pair);
    if (!shape_box[a].intersects(shape_box[b])) return;
    std::array<std::uint8_t, kB> near{};
    test_balls(shape_c.px(a), shape_c.py(a), shape_c.pz(a), shape_c.px(b), shape_c.py(b), shape_c.pz(b),
               shapes[a].bound.radius + shapes[b].bound.radius, g, near.data());
    if (!pending(near.data(), settled.data(), certain)) return;
    ensure_fine(a);
    ensure_fine(b);
    for (std::size_t ca = shapes[a].first; ca < shapes[a].first + shapes[a].count; ++ca) {
      for (std::size_t cb = shapes[b].first; cb < shapes[b].first + shapes[b].count; ++cb) {
        if (!cluster_box[ca].intersects(cluster_box[cb])) continue;
        std::array<std::uint8_t, kB> cn{};
        test_balls(cluster_c.px(ca), cluster_c.py(ca), cluster_c.pz(ca), cluster_c.px(cb), cluster_c.py(cb),
                   cluster_c.pz(cb), clusters[ca].bound.radius + clusters[cb].bound.radius, g, cn.data());
        if (!pending(cn.data(), unknown, settled.data())) continue;
        ensure_balls(ca, shapes[a].frame);
        ensure_balls(cb, shapes[b].frame);
        balls_vs_balls(ca, cb, g, unknown);
      }
    }
  }

  void balls_vs_balls(std::size_t ca, std::size_t cb, const double* g, std::uint8_t* unknown) const {
    for (std::size_t i = clusters[ca].first; i < clusters[ca].first + clusters[ca].count; ++i) {
      std::array<std::uint8_t, kB> near{};
      test_balls(ball_c.px(i), ball_c.py(i), ball_c.pz(i), cluster_c.px(cb), cluster_c.py(cb), cluster_c.pz(cb),
                 balls[i].radius + clusters[cb].bound.radius, g, near.data());
      if (!any(near.data())) continue;
      for (std::size_t j = clusters[cb].first; j < clusters[cb].first + clusters[cb].count; ++j) {
        test_balls(ball_c.px(i), ball_c.py(i), ball_c.pz(i), ball_c.px(j), ball_c.py(j), ball_c.pz(j),
                   balls[i].radius + balls[j].radius, g, unknown);
      }
    }
  }

  // After one pair's test (`got`: the lanes it left undecided): those lanes are undecided and the
  // pair is noted for FCL; a lane is settled once in collision or with too many pairs to note.
  void record(const std::uint8_t* got, ShapePair pair, std::uint8_t* unknown, const std::uint8_t* certain) {
    if (lanes_word(got) == 0) return;
    for (std::size_t k = 0; k < kB; ++k) {
      if (!got[k] || certain[k]) continue;
      unknown[k] = 1;
      LanePairs& l = lane_pairs[k];
      if (l.count < kMaxUndecided) {
        l.pairs[l.count++] = pair;
      } else {
        l.overflow = true;
        settled[k] = 1;
      }
    }
  }

  // Every lane in collision or settled.
  bool all_settled(const std::uint8_t* certain) const {
    static_assert(kB == 8, "the lanes' flags are read as one 64-bit word");
    return (lanes_word(settled.data()) | lanes_word(certain)) == 0x0101010101010101ULL;
  }

  const double* shape_growth(std::size_t s) const { return growing ? grow_rows.data() + s * kB : nullptr; }
  const double* pair_growth(std::size_t p) const { return growing ? pair_grow_rows.data() + p * kB : nullptr; }

  // A bound (m/rad) on how far the point c of frame link `link` moves per unit of active joint i,
  // whatever the other joints: its distance to the axis, bounded through the chain of joint
  // origins after i (each link-to-link offset is rigid; the distance to an axis is 1-Lipschitz).
  double centre_arm(std::size_t i, int link, const Eigen::Vector3d& c, const std::vector<Eigen::Isometry3d>& t) const {
    const robot::Joint& ji = model.active_joint(i);
    const int from = ji.child_link;
    if (link != from && !model.is_ancestor(from, link)) return 0.0;
    if (ji.type == robot::JointType::kPrismatic) return ji.axis.norm();
    const auto& links = model.links();
    const auto& joints = model.joints();
    auto parent_of = [&](int l) { return joints[static_cast<std::size_t>(links[static_cast<std::size_t>(l)].parent_joint)]; };
    std::vector<int> path;  // links after `from`, down to `link`
    for (int l = link; l != from; l = parent_of(l).parent_link) path.push_back(l);
    std::reverse(path.begin(), path.end());
    const Eigen::Vector3d a = ji.axis.normalized();
    auto perp = [&](const Eigen::Vector3d& v) { return (v - a * a.dot(v)).norm(); };
    int anchor = from;  // the child link of the last active joint passed
    bool first = true;
    double arm = 0.0;
    for (const int l : path) {
      const robot::Joint& j = parent_of(l);
      if (j.active_index < 0) continue;  // fixed, or passive: rigid while the checker lives
      const auto u = static_cast<std::size_t>(anchor), pl = static_cast<std::size_t>(j.parent_link);
      const Eigen::Vector3d o = (t[u].inverse() * t[pl] * j.origin).translation();  // joint j's origin
      arm += first ? perp(o) : o.norm();
      first = false;
      if (j.type == robot::JointType::kPrismatic) arm += std::max(std::fabs(j.lower), std::fabs(j.upper)) * j.axis.norm();
      anchor = l;
    }
    const Eigen::Vector3d p = t[static_cast<std::size_t>(anchor)].inverse() * (t[static_cast<std::size_t>(link)] * c);
    return arm + (first ? perp(p) : p.norm());
  }

  void compute_arms() {
    std::vector<Eigen::Isometry3d> t;
    model.forward_kinematics(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof())), t);
    const auto joints = static_cast<Eigen::Index>(model.dof());
    arm_rows.setZero(static_cast<Eigen::Index>(shapes.size()), joints);
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      const auto row = static_cast<Eigen::Index>(s);
      for (std::size_t c = shapes[s].first; c < shapes[s].first + shapes[s].count; ++c) {
        for (std::size_t b = clusters[c].first; b < clusters[c].first + clusters[c].count; ++b) {
          for (Eigen::Index i = 0; i < joints; ++i) {
            const double arm = centre_arm(static_cast<std::size_t>(i), shapes[s].frame, balls[b].centre, t);
            arm_rows(row, i) = std::max(arm_rows(row, i), arm);
          }
        }
      }
    }
    arm_rows *= 1.0 + 1e-9;  // the rounding of the transforms above
    // A joint that moves both shapes of a pair moves them rigidly together.
    auto moves = [&](Eigen::Index i, int link) {
      const int c = model.active_joint(static_cast<std::size_t>(i)).child_link;
      return link == c || model.is_ancestor(c, link);
    };
    pair_arm_rows.setZero(static_cast<Eigen::Index>(self_pairs.size()), joints);
    for (std::size_t p = 0; p < self_pairs.size(); ++p) {
      const auto a = static_cast<std::size_t>(self_pairs[p].first), b = static_cast<std::size_t>(self_pairs[p].second);
      for (Eigen::Index i = 0; i < joints; ++i) {
        if (moves(i, shapes[a].link) && moves(i, shapes[b].link)) continue;
        pair_arm_rows(static_cast<Eigen::Index>(p), i) =
            arm_rows(static_cast<Eigen::Index>(a), i) + arm_rows(static_cast<Eigen::Index>(b), i);
      }
    }
    grow_rows.setZero(static_cast<Eigen::Index>(shapes.size()), static_cast<Eigen::Index>(kB));
    pair_grow_rows.setZero(static_cast<Eigen::Index>(self_pairs.size()), static_cast<Eigen::Index>(kB));
    half_lanes.setZero(static_cast<Eigen::Index>(model.dof()), static_cast<Eigen::Index>(kB));
    max_grow.assign(shapes.size(), 0.0);
  }

  // Growth of the balls in each lane for the joint boxes `half` (half-widths, rad; lanes beyond n
  // repeat the last one); none without boxes.
  void set_growth(const Eigen::Ref<const Eigen::MatrixXd>* half, std::size_t n) {
    growing = half != nullptr && (half->array() > 0.0).any();
    std::fill(max_grow.begin(), max_grow.end(), 0.0);
    if (!growing) return;
    const auto m = static_cast<Eigen::Index>(n);
    half_lanes.leftCols(m) = *half;
    for (Eigen::Index k = m; k < static_cast<Eigen::Index>(kB); ++k) half_lanes.col(k) = half_lanes.col(m - 1);
    grow_rows.noalias() = arm_rows * half_lanes;
    pair_grow_rows.noalias() = pair_arm_rows * half_lanes;
    for (std::size_t s = 0; s < shapes.size(); ++s) max_grow[s] = grow_rows.row(static_cast<Eigen::Index>(s)).maxCoeff();
  }

  void classify(const Eigen::Ref<const Eigen::MatrixXd>& states, const Eigen::Ref<const Eigen::MatrixXd>* half, BroadVerdict* out) {
    const std::size_t n = static_cast<std::size_t>(states.cols());
    set_growth(half, n);
    place(states, n);
    std::array<std::uint8_t, kB> unknown{}, certain{};
    settled.fill(0);
    for (LanePairs& l : lane_pairs) l = LanePairs{};
    // Lanes beyond n repeat the last state: settled from the start, so that they never hold a
    // batch up.
    for (std::size_t k = n; k < kB; ++k) settled[k] = 1;
    bool done = false;
    for (std::size_t s = 0; s < shapes.size() && !done; ++s) {
      if (only_frame >= 0 && shapes[s].frame != only_frame) continue;
      for (std::size_t g = 0; g < groups.size() && !done; ++g) {
        if (env_allowed[s][g]) continue;
        std::array<std::uint8_t, kB> got{};
        shape_vs_group(s, groups[g], got.data(), certain.data());
        record(got.data(), {static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(g), false}, unknown.data(), certain.data());
        done = all_settled(certain.data());
      }
    }
    for (std::size_t p = 0; p < self_pairs.size() && !done && only_frame < 0; ++p) {
      std::array<std::uint8_t, kB> got{};
      const auto a = static_cast<std::size_t>(self_pairs[p].first), b = static_cast<std::size_t>(self_pairs[p].second);
      shape_vs_shape(p, got.data(), certain.data());
      record(got.data(), {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), true}, unknown.data(), certain.data());
      done = all_settled(certain.data());
    }
    for (std::size_t k = 0; k < n; ++k) {
      out[k] = certain[k] ? BroadVerdict::kCollision : unknown[k] ? BroadVerdict::kUnknown : BroadVerdict::kFree;
    }
  }
};

SphereChecker::SphereChecker(const CollisionWorld& world, const SphereCheckerOptions& options)
    : impl_(std::make_unique<Impl>(world, options)) {}
SphereChecker::~SphereChecker() = default;
SphereChecker::SphereChecker(SphereChecker&&) noexcept = default;
SphereChecker& SphereChecker::operator=(SphereChecker&&) noexcept = default;

BroadVerdict SphereChecker::classify(const Eigen::Ref<const Eigen::VectorXd>& q) {
  BroadVerdict v = BroadVerdict::kUnknown;
  classify(Eigen::Ref<const Eigen::MatrixXd>(q), &v);
  return v;
}

void SphereChecker::classify(const Eigen::Ref<const Eigen::MatrixXd>& states, BroadVerdict* out) {
  check_arg(static_cast<std::size_t>(states.rows()) == impl_->model.dof(), "garrt::scene::SphereChecker::classify",
            "states have ", states.rows(), " rows, the model has ", impl_->model.dof(), " active joints");
  check_arg(static_cast<std::size_t>(states.cols()) <= kBatch, "garrt::scene::SphereChecker::classify", "at most ",
            kBatch, " states at once, got ", states.cols());
  check_arg(states.allFinite(), "garrt::scene::SphereChecker::classify", "states must be finite");
  if (states.cols() > 0) impl_->classify(states, nullptr, out);
}

void SphereChecker::classify(const Eigen::Ref<const Eigen::MatrixXd>& states, const Eigen::Ref<const Eigen::MatrixXd>& half_widths,
                             BroadVerdict* out) {
  constexpr const char* kWhere = "garrt::scene::SphereChecker::classify";
  check_arg(static_cast<std::size_t>(states.rows()) == impl_->model.dof(), kWhere, "states have ", states.rows(),
            " rows, the model has ", impl_->model.dof(), " active joints");
  check_arg(static_cast<std::size_t>(states.cols()) <= kBatch, kWhere, "at most ", kBatch, " states at once, got ", states.cols());
  check_arg(half_widths.rows() == states.rows() && half_widths.cols() == states.cols(), kWhere,
            "half_widths must have the shape of states");
  check_arg(states.allFinite(), kWhere, "states must be finite");
  check_arg((half_widths.array() >= 0.0).all() && half_widths.allFinite(), kWhere, "half_widths must be finite and >= 0");
  if (states.cols() > 0) impl_->classify(states, &half_widths, out);
}

BroadVerdict SphereChecker::classify_rigid_with(const Eigen::Ref<const Eigen::VectorXd>& q, int link) {
  constexpr const char* kWhere = "garrt::scene::SphereChecker::classify_rigid_with";
  check_arg(static_cast<std::size_t>(q.size()) == impl_->model.dof(), kWhere, "q has ", q.size(),
            " entries, the model has ", impl_->model.dof(), " active joints");
  check_arg(q.allFinite(), kWhere, "q must be finite, got [", q.transpose(), "]");
  check_arg(link >= 0 && static_cast<std::size_t>(link) < impl_->link_frame.size(), kWhere, "link ", link, " out of range");
  BroadVerdict v = BroadVerdict::kUnknown;
  impl_->only_frame = impl_->link_frame[static_cast<std::size_t>(link)];
  impl_->classify(Eigen::Ref<const Eigen::MatrixXd>(q), nullptr, &v);
  impl_->only_frame = -1;
  return v;
}

double SphereChecker::travel(const Eigen::Ref<const Eigen::VectorXd>& dq) const {
  check_arg(static_cast<std::size_t>(dq.size()) == impl_->model.dof(), "garrt::scene::SphereChecker::travel", "dq has ",
            dq.size(), " entries, the model has ", impl_->model.dof(), " active joints");
  return impl_->shapes.empty() ? 0.0 : (impl_->arm_rows * dq.cwiseAbs()).maxCoeff();
}

std::size_t SphereChecker::ball_count() const { return impl_->balls.size(); }

const ShapePair* SphereChecker::undecided_pairs(std::size_t lane, std::size_t& n, bool* complete) const {
  check_arg(lane < kBatch, "garrt::scene::SphereChecker::undecided_pairs", "lane ", lane, " out of range");
  const auto& l = impl_->lane_pairs[lane];
  n = l.count;
  if (complete) *complete = !l.overflow;
  return l.pairs.data();
}

void SphereChecker::world_balls(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Ball>& balls,
                                std::vector<int>& links) const {
  check_arg(static_cast<std::size_t>(q.size()) == impl_->model.dof(), "garrt::scene::SphereChecker::world_balls", "q has ",
            q.size(), " entries, the model has ", impl_->model.dof(), " active joints");
  check_arg(q.allFinite(), "garrt::scene::SphereChecker::world_balls", "q must be finite, got [", q.transpose(), "]");
  std::vector<Eigen::Isometry3d> poses;
  impl_->frame_poses(q, poses);
  balls.clear();
  links.clear();
  for (const auto& rs : impl_->shapes) {
    for (std::size_t c = rs.first; c < rs.first + rs.count; ++c) {
      const auto& cl = impl_->clusters[c];
      for (std::size_t i = cl.first; i < cl.first + cl.count; ++i) {
        const Ball& b = impl_->balls[i];
        balls.push_back({poses[static_cast<std::size_t>(rs.frame)] * b.centre, b.radius, b.centre_inside});
        links.push_back(rs.link);
      }
    }
  }
}

bool in_collision_broad_first(SphereChecker& checker, CollisionWorld& world, const Eigen::Ref<const Eigen::VectorXd>& q,
                              std::size_t* fcl_calls) {
  const BroadVerdict v = checker.classify(q);
  if (v != BroadVerdict::kUnknown) return v == BroadVerdict::kCollision;
  if (fcl_calls) ++*fcl_calls;
  return fcl_undecided(checker, world, 0, q);
}

bool fcl_undecided(const SphereChecker& checker, CollisionWorld& world, std::size_t lane,
                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  std::size_t n = 0;
  bool complete = false;
  const ShapePair* pairs = checker.undecided_pairs(lane, n, &complete);
  if (world.pairs_in_collision(q, pairs, n)) return true;
  return !complete && world.in_collision(q);
}

}  // namespace garrt::scene
