// The FCL collision world: robot links and environment objects in two dynamic AABB trees.

#include "garrt/scene/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <variant>

#include "garrt/error.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::scene {

namespace {

// An FCL tree of bounding volumes BV over a mesh's triangles, in the mesh's frame.
template <typename BV>
std::shared_ptr<fcl::BVHModel<BV>> mesh_tree(const shape::TriangleMesh& m) {
  auto bvh = std::make_shared<fcl::BVHModel<BV>>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(m.triangles.size());
  for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(m.vertices.size()));
  bvh->addSubModel(m.vertices, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const shape::Geometry& g, double padding) {
  return std::visit(
      shape::Overloaded{[&](const shape::Box& b) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   const Eigen::Vector3d s = b.size.array() + 2.0 * padding;
                   return std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());
                 },
                 [&](const shape::Cylinder& c) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Cylinderd>(c.radius + padding, c.length + 2.0 * padding);
                 },
                 [&](const shape::Sphere& s) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   return std::make_shared<fcl::Sphered>(s.radius + padding);
                 },
                 [&](const shape::TriangleMesh& m) -> std::shared_ptr<fcl::CollisionGeometryd> {
                   // Meshes are not grown (CollisionWorld refuses a padding with robot meshes).
                   return mesh_tree<fcl::OBBRSSd>(m);
                 }},
      g);
}

// A static mesh for collision queries against robot primitives, as a tree of oriented boxes (OBB).
// With the OBBRSS tree, FCL fits an oriented box around the primitive at every query (an
// eigen-decomposition of its bounding vertices, a tenth of env4's plan time); for an OBB tree it
// has the primitive's box in closed form. The same leaves are tested either way (the boxes only
// prune), so the answers are the same. Mesh–mesh pairs and distances keep the OBBRSS model (FCL
// pairs trees of one box type only and measures distance with RSS-type trees).
std::unique_ptr<fcl::CollisionObjectd> obb_mesh(const shape::TriangleMesh& m, const Eigen::Isometry3d& pose) {
  auto object = std::make_unique<fcl::CollisionObjectd>(mesh_tree<fcl::OBBd>(m), pose);
  object->computeAABB();
  return object;
}

// Object ids stored in FCL's user-data pointer: robot geometry k → k, environment object e → −1 − e.
void* encode(std::intptr_t id) { return reinterpret_cast<void*>(id); }
std::intptr_t decode(const fcl::CollisionObjectd* o) { return reinterpret_cast<std::intptr_t>(o->getUserData()); }

// A q for a query: the model's size and finite (FCL's GJK asserts on a NaN pose; a NaN placement
// answered "no collision").
void check_q(const Eigen::Ref<const Eigen::VectorXd>& q, std::size_t dof, const char* where) {
  check_arg(static_cast<std::size_t>(q.size()) == dof, where, "q has ", q.size(), " entries, the model has ", dof,
            " active joints");
  check_arg(q.allFinite(), where, "q must be finite, got [", q.transpose(), "]");
}

// The state of a world; a moved-from one has none (it may only be assigned to or destroyed).
template <typename Impl>
Impl& alive(const std::unique_ptr<Impl>& impl, const char* where) {
  check_arg(impl != nullptr, where, "the world was moved from (it may only be assigned to or destroyed)");
  return *impl;
}

}  // namespace

struct CollisionWorld::Impl {
  struct RobotGeometry {
    int link = -1;
    Eigen::Isometry3d link_T_shape = Eigen::Isometry3d::Identity();
    std::unique_ptr<fcl::CollisionObjectd> object;
  };
  struct EnvGeometry {
    int env = -1;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::unique_ptr<fcl::CollisionObjectd> obb;  // a mesh: obb_mesh(), else null
  };
  struct AllowCall {
    std::string a, b;
    bool allowed;
  };

  robot::RobotModel model;
  Eigen::Isometry3d world_T_base;
  CollisionOptions options;
  std::vector<std::string> env_names;
  std::vector<std::vector<shape::Shape>> env_shapes;
  std::vector<AllowCall> allow_calls;

  std::vector<RobotGeometry> robot;
  std::vector<EnvGeometry> env;
  fcl::DynamicAABBTreeCollisionManagerd robot_manager;
  fcl::DynamicAABBTreeCollisionManagerd env_manager;
  std::vector<char> allowed_self;  // links × links
  std::vector<char> allowed_env;   // links × environment objects (grown as objects are added)
  std::vector<Eigen::Isometry3d> base_T_link;
  std::size_t checks = 0;
  std::vector<std::pair<const fcl::CollisionObjectd*, fcl::CollisionObjectd*>> obb_meshes;  // object → obb

  // What to test robot object r against environment object o with: o's OBB tree when o is a mesh
  // and r is not.
  fcl::CollisionObjectd* collider(const fcl::CollisionObjectd* r, fcl::CollisionObjectd* o) const {
    if (o->getObjectType() != fcl::OT_BVH || r->getObjectType() == fcl::OT_BVH) return o;
    for (const auto& [from, to] : obb_meshes) {
      if (from == o) return to;
    }
    return o;
  }

  std::size_t n_links() const { return model.links().size(); }
  char& self(int a, int b) { return allowed_self[static_cast<std::size_t>(a) * n_links() + static_cast<std::size_t>(b)]; }
  char self(int a, int b) const { return allowed_self[static_cast<std::size_t>(a) * n_links() + static_cast<std::size_t>(b)]; }
  char& with_env(int link, int e) { return allowed_env[static_cast<std::size_t>(e) * n_links() + static_cast<std::size_t>(link)]; }
  char with_env(int link, int e) const {
    return allowed_env[static_cast<std::size_t>(e) * n_links() + static_cast<std::size_t>(link)];
  }

  Impl(robot::RobotModel m, const Eigen::Isometry3d& base, const CollisionOptions& opt)
      : model(std::move(m)), world_T_base(base), options(opt) {
    check_arg(base.matrix().allFinite(), "garrt::scene::CollisionWorld", "base pose is not finite");
    check_arg(std::isfinite(opt.padding) && opt.padding >= 0.0, "garrt::scene::CollisionWorld", "padding must be >= 0");
    const auto& links = model.links();
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (const auto& s : links[l].collision) {
        check_arg(opt.padding == 0.0 || !std::holds_alternative<shape::TriangleMesh>(s.geometry), "garrt::scene::CollisionWorld",
                  "padding ", opt.padding, " m: link '", links[l].name, "' has mesh collision geometry, which cannot be grown");
        RobotGeometry g;
        g.link = static_cast<int>(l);
        g.link_T_shape = s.pose;
        g.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(s.geometry, options.padding));
        g.object->setUserData(encode(static_cast<std::intptr_t>(robot.size())));
        robot.push_back(std::move(g));
      }
    }
    for (auto& g : robot) robot_manager.registerObject(g.object.get());
    robot_manager.setup();
    env_manager.setup();
    allowed_self.assign(links.size() * links.size(), 0);
    derive_allowed_pairs();
  }

  bool has_geometry(int link) const { return !model.links()[static_cast<std::size_t>(link)].collision.empty(); }

  void derive_allowed_pairs() {
    const auto& links = model.links();
    const auto& joints = model.joints();
    const int n = static_cast<int>(links.size());
    // Rigid bodies: links joined by fixed joints.
    std::vector<int> body(static_cast<std::size_t>(n));
    for (int l = 0; l < n; ++l) body[static_cast<std::size_t>(l)] = l;
    std::function<int(int)> find = [&](int x) {
      while (body[static_cast<std::size_t>(x)] != x) x = body[static_cast<std::size_t>(x)] = body[static_cast<std::size_t>(body[static_cast<std::size_t>(x)])];
      return x;
    };
    for (const auto& j : joints) {
      if (!j.is_moving()) body[static_cast<std::size_t>(find(j.child_link))] = find(j.parent_link);
    }
    // Body graph over moving joints.
    std::map<int, std::set<int>> neighbours;
    std::map<int, bool> body_geometry;
    for (int l = 0; l < n; ++l) body_geometry[find(l)] = body_geometry[find(l)] || has_geometry(l);
    for (const auto& j : joints) {
      if (!j.is_moving()) continue;
      const int a = find(j.parent_link), b = find(j.child_link);
      neighbours[a].insert(b);
      neighbours[b].insert(a);
    }
    // Adjacent bodies: one joint apart, looking through bodies without geometry.
    std::set<std::pair<int, int>> adjacent;
    for (const auto& [start, unused] : body_geometry) {
      (void)unused;
      if (!body_geometry[start]) continue;
      std::set<int> seen{start};
      std::vector<int> frontier{start};
      while (!frontier.empty()) {
        const int b = frontier.back();
        frontier.pop_back();
        for (const int nb : neighbours[b]) {
          if (!seen.insert(nb).second) continue;
          if (body_geometry[nb]) {
            adjacent.insert({std::min(start, nb), std::max(start, nb)});
          } else {
            frontier.push_back(nb);
          }
        }
      }
    }
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const int ba = find(a), bb = find(b);
        if (ba == bb || adjacent.count({std::min(ba, bb), std::max(ba, bb)})) self(a, b) = 1;
      }
    }
    // Pairs already in contact at q = 0, at the current passive positions and with passive joints at
    // their lower limits (a closed gripper's fingers touch).
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
    const robot::RobotModel saved = model;
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) model.set_passive_to_lower_limits();
      place(zero);
      std::vector<std::pair<int, int>> pairs;
      self_pairs(pairs, false);
      for (const auto& [a, b] : pairs) self(a, b) = self(b, a) = 1;
    }
    model = saved;
  }

  void place(const Eigen::Ref<const Eigen::VectorXd>& q) {
    model.forward_kinematics(q, base_T_link);
    for (auto& g : robot) {
      g.object->setTransform(world_T_base * base_T_link[static_cast<std::size_t>(g.link)] * g.link_T_shape);
      g.object->computeAABB();
    }
    robot_manager.update();
  }

  struct CollideData {
    Impl* world = nullptr;
    bool stop_at_first = true;
    bool found = false;
    std::vector<std::pair<int, int>>* pairs = nullptr;  // (link, link) or (link, −1 − env)
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
  };

  /// Link index and other body (link, or −1 − env) of a candidate pair; false when allowed.
  bool resolve(const fcl::CollisionObjectd* o1, const fcl::CollisionObjectd* o2, int& first, int& second) const {
    std::intptr_t a = decode(o1), b = decode(o2);
    if (a < 0) std::swap(a, b);
    if (a < 0) return false;  // two environment objects
    first = robot[static_cast<std::size_t>(a)].link;
    if (b >= 0) {
      second = robot[static_cast<std::size_t>(b)].link;
      return !self(first, second);
    }
    const int e = static_cast<int>(-1 - b);
    second = -1 - e;
    return !with_env(first, e);
  }

  static bool collide_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* d = static_cast<CollideData*>(data);
    int first = -1, second = -1;
    if (!d->world->resolve(o1, o2, first, second)) return false;
    // Self pairs are keyed (smaller link, larger link); environment pairs (link, −1 − env).
    const std::pair<int, int> key = second >= 0 ? std::make_pair(std::min(first, second), std::max(first, second))
                                                : std::make_pair(first, second);
    if (d->pairs != nullptr && std::find(d->pairs->begin(), d->pairs->end(), key) != d->pairs->end()) {
      return false;  // already found through another primitive of the same links
    }
    d->result.clear();
    // FCL's narrow phase is not symmetric at grazing contacts (GJK: a box and a cylinder 1e-9 m
    // apart can touch in one order and not in the other), and the manager hands pairs over in the
    // order of its tree: test every pair in one order, robot before environment, lower robot shape
    // first, so that the answer depends on the pair only (and pairs_in_collision() agrees).
    const std::intptr_t i1 = decode(o1), i2 = decode(o2);
    if (i2 >= 0 && (i1 < 0 || i2 < i1)) std::swap(o1, o2);
    fcl::collide(o1, decode(o2) < 0 ? d->world->collider(o1, o2) : o2, d->request, d->result);
    if (!d->result.isCollision()) return false;
    d->found = true;
    if (d->pairs != nullptr) d->pairs->push_back(key);
    return d->stop_at_first;
  }

  void self_pairs(std::vector<std::pair<int, int>>& pairs, bool stop_at_first) {
    CollideData d;
    d.world = this;
    d.stop_at_first = stop_at_first;
    d.pairs = &pairs;
    robot_manager.collide(&d, &Impl::collide_callback);
  }

  bool any_collision() {
    CollideData d;
    d.world = this;
    if (!env.empty()) robot_manager.collide(&env_manager, &d, &Impl::collide_callback);
    if (!d.found) robot_manager.collide(&d, &Impl::collide_callback);
    return d.found;
  }

  struct DistanceData {
    Impl* world = nullptr;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    Proximity best;
  };

  static bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data, double& dist) {
    auto* d = static_cast<DistanceData*>(data);
    int first = -1, second = -1;
    if (!d->world->resolve(o1, o2, first, second)) {
      dist = d->best.distance;
      return false;
    }
    d->result.clear();
    fcl::distance(o1, o2, d->request, d->result);
    const double dd = std::max(0.0, d->result.min_distance);
    if (dd < d->best.distance) {
      // Report the robot side first.
      const bool swapped = decode(o1) < 0;
      d->best.distance = dd;
      d->best.first = d->world->name_of(first);
      d->best.second = d->world->name_of(second);
      d->best.point_first = d->result.nearest_points[swapped ? 1 : 0];
      d->best.point_second = d->result.nearest_points[swapped ? 0 : 1];
    }
    dist = d->best.distance;
    return dist <= 0.0;
  }

  Proximity closest() {
    DistanceData d;
    d.world = this;
    d.request.enable_nearest_points = true;
    d.best.distance = std::numeric_limits<double>::infinity();
    if (!env.empty()) robot_manager.distance(&env_manager, &d, &Impl::distance_callback);
    if (d.best.distance > 0.0) robot_manager.distance(&d, &Impl::distance_callback);
    return d.best;
  }

  std::string name_of(int body) const {
    if (body >= 0) return model.links()[static_cast<std::size_t>(body)].name;
    return env_names[static_cast<std::size_t>(-1 - body)];
  }

  void add_environment(const std::string& name, const std::vector<shape::Shape>& shapes) {
    check_arg(!name.empty(), "garrt::scene::CollisionWorld::add_environment", "empty name");
    check_arg(model.find_link(name) < 0 && std::find(env_names.begin(), env_names.end(), name) == env_names.end(),
              "garrt::scene::CollisionWorld::add_environment", "name '", name, "' is already used");
    for (const auto& s : shapes) {
      const std::string why = shape::validate(s.geometry);
      check_arg(why.empty(), "garrt::scene::CollisionWorld::add_environment", "'", name, "': ", why);
      check_arg(s.pose.matrix().allFinite(), "garrt::scene::CollisionWorld::add_environment", "'", name,
                "': pose not finite");
    }
    const int e = static_cast<int>(env_names.size());
    env_names.push_back(name);
    env_shapes.push_back(shapes);
    allowed_env.resize(allowed_env.size() + n_links(), 0);
    for (const auto& s : shapes) {
      EnvGeometry g;
      g.env = e;
      g.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(s.geometry, 0.0), s.pose);
      g.object->computeAABB();
      g.object->setUserData(encode(-1 - static_cast<std::intptr_t>(e)));
      if (const auto* m = std::get_if<shape::TriangleMesh>(&s.geometry)) {
        g.obb = obb_mesh(*m, s.pose);
        obb_meshes.emplace_back(g.object.get(), g.obb.get());
      }
      env_manager.registerObject(g.object.get());
      env.push_back(std::move(g));
    }
    env_manager.setup();
  }

  void allow(std::string_view a, std::string_view b, bool allowed) {
    const int la = model.find_link(a), lb = model.find_link(b);
    auto env_index = [&](std::string_view n) {
      const auto it = std::find(env_names.begin(), env_names.end(), n);
      return it == env_names.end() ? -1 : static_cast<int>(it - env_names.begin());
    };
    const char* where = "garrt::scene::CollisionWorld::allow";
    if (la >= 0 && lb >= 0) {
      self(la, lb) = self(lb, la) = allowed ? 1 : 0;
    } else if (la >= 0 || lb >= 0) {
      const int link = la >= 0 ? la : lb;
      const int e = env_index(la >= 0 ? b : a);
      check_arg(e >= 0, where, "unknown body '", la >= 0 ? b : a, "' (not a link or an environment object)");
      with_env(link, e) = allowed ? 1 : 0;
    } else {
      check_arg(env_index(a) >= 0, where, "unknown body '", a, "'");
      check_arg(env_index(b) >= 0, where, "unknown body '", b, "'");
      check_arg(false, where, "'", a, "' and '", b, "' are both environment objects (never checked against each other)");
    }
    allow_calls.push_back({std::string(a), std::string(b), allowed});
  }
};

CollisionWorld::CollisionWorld(robot::RobotModel model, const Eigen::Isometry3d& world_T_base, const CollisionOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), world_T_base, options)) {}

CollisionWorld::CollisionWorld(const Scene& scene) : CollisionWorld(scene.robot, scene.world_T_base, scene.collision) {
  for (const auto& o : scene.obstacles) add_environment(o.name, {o.shape});
  if (scene.object) add_environment(scene.object->name, scene.object_world_shapes());
  for (const auto& [a, b] : scene.allowed_contacts) allow(a, b);
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

CollisionWorld::CollisionWorld(const CollisionWorld& other) {
  const Impl& o = alive(other.impl_, "garrt::scene::CollisionWorld (copy)");
  impl_ = std::make_unique<Impl>(o.model, o.world_T_base, o.options);
  for (std::size_t e = 0; e < o.env_names.size(); ++e) impl_->add_environment(o.env_names[e], o.env_shapes[e]);
  for (const auto& c : o.allow_calls) impl_->allow(c.a, c.b, c.allowed);
}

CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) *this = CollisionWorld(other);
  return *this;
}

void CollisionWorld::add_environment(const std::string& name, const std::vector<shape::Shape>& world_shapes) {
  alive(impl_, "garrt::scene::CollisionWorld::add_environment").add_environment(name, world_shapes);
}

void CollisionWorld::allow(std::string_view a, std::string_view b, bool allowed) {
  alive(impl_, "garrt::scene::CollisionWorld::allow").allow(a, b, allowed);
}

bool CollisionWorld::is_allowed(std::string_view a, std::string_view b) const {
  const Impl& w = alive(impl_, "garrt::scene::CollisionWorld::is_allowed");
  const int la = w.model.find_link(a), lb = w.model.find_link(b);
  if (la >= 0 && lb >= 0) return w.self(la, lb) != 0;
  const int link = la >= 0 ? la : lb;
  const std::string_view other = la >= 0 ? b : a;
  const auto it = std::find(w.env_names.begin(), w.env_names.end(), other);
  if (link < 0 || it == w.env_names.end()) return false;
  return w.with_env(link, static_cast<int>(it - w.env_names.begin())) != 0;
}

std::vector<std::pair<std::string, std::string>> CollisionWorld::allowed_link_pairs() const {
  const Impl& w = alive(impl_, "garrt::scene::CollisionWorld::allowed_link_pairs");
  std::vector<std::pair<std::string, std::string>> out;
  const auto& links = w.model.links();
  for (std::size_t a = 0; a < links.size(); ++a) {
    for (std::size_t b = a + 1; b < links.size(); ++b) {
      if (links[a].collision.empty() || links[b].collision.empty()) continue;
      if (w.self(static_cast<int>(a), static_cast<int>(b))) {
        out.emplace_back(std::min(links[a].name, links[b].name), std::max(links[a].name, links[b].name));
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

const robot::RobotModel& CollisionWorld::model() const { return alive(impl_, "garrt::scene::CollisionWorld::model").model; }
const Eigen::Isometry3d& CollisionWorld::world_T_base() const {
  return alive(impl_, "garrt::scene::CollisionWorld::world_T_base").world_T_base;
}
std::vector<std::string> CollisionWorld::environment_names() const {
  return alive(impl_, "garrt::scene::CollisionWorld::environment_names").env_names;
}
std::size_t CollisionWorld::collision_checks() const {
  return alive(impl_, "garrt::scene::CollisionWorld::collision_checks").checks;
}
const CollisionOptions& CollisionWorld::options() const {
  return alive(impl_, "garrt::scene::CollisionWorld::options").options;
}

const std::vector<shape::Shape>& CollisionWorld::environment_shapes(std::size_t e) const {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::environment_shapes";
  const Impl& w = alive(impl_, kWhere);
  check_arg(e < w.env_shapes.size(), kWhere, "index ", e, " out of range (", w.env_shapes.size(), " objects)");
  return w.env_shapes[e];
}

bool CollisionWorld::in_collision(const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::in_collision";
  Impl& w = alive(impl_, kWhere);
  check_q(q, w.model.dof(), kWhere);
  ++w.checks;
  w.place(q);
  return w.any_collision();
}

bool CollisionWorld::pairs_in_collision(const Eigen::Ref<const Eigen::VectorXd>& q, const ShapePair* pairs, std::size_t n) {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::pairs_in_collision";
  Impl& w = alive(impl_, kWhere);
  check_q(q, w.model.dof(), kWhere);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t others = pairs[i].other_is_robot ? w.robot.size() : w.env.size();
    check_arg(pairs[i].robot < w.robot.size() && pairs[i].other < others, kWhere, "shape index out of range");
  }
  ++w.checks;
  w.model.forward_kinematics(q, w.base_T_link);
  auto placed = [&](std::uint32_t r) -> fcl::CollisionObjectd* {
    Impl::RobotGeometry& g = w.robot[r];
    g.object->setTransform(w.world_T_base * w.base_T_link[static_cast<std::size_t>(g.link)] * g.link_T_shape);
    g.object->computeAABB();
    return g.object.get();
  };
  fcl::CollisionRequestd request;
  for (std::size_t i = 0; i < n; ++i) {
    // The order of collide_callback(): robot first, the lower robot shape first.
    const bool self = pairs[i].other_is_robot;
    const std::uint32_t r = self ? std::min(pairs[i].robot, pairs[i].other) : pairs[i].robot;
    fcl::CollisionObjectd* a = placed(r);
    fcl::CollisionObjectd* b = self ? placed(std::max(pairs[i].robot, pairs[i].other)) : w.collider(a, w.env[pairs[i].other].object.get());
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result) > 0) return true;
  }
  return false;
}

std::vector<Contact> CollisionWorld::contacts(const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::contacts";
  Impl& w = alive(impl_, kWhere);
  check_q(q, w.model.dof(), kWhere);
  w.place(q);
  std::vector<std::pair<int, int>> env_pairs, self_pairs;
  if (!w.env.empty()) {
    Impl::CollideData d;
    d.world = &w;
    d.stop_at_first = false;
    d.pairs = &env_pairs;
    w.robot_manager.collide(&w.env_manager, &d, &Impl::collide_callback);
  }
  w.self_pairs(self_pairs, false);
  std::vector<Contact> out;
  for (const auto* list : {&env_pairs, &self_pairs}) {
    for (const auto& [a, b] : *list) out.push_back({w.name_of(a), w.name_of(b)});
  }
  return out;
}

double CollisionWorld::clearance(const Eigen::Ref<const Eigen::VectorXd>& q) { return closest(q).distance; }

Proximity CollisionWorld::closest(const Eigen::Ref<const Eigen::VectorXd>& q) {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::closest";
  Impl& w = alive(impl_, kWhere);
  check_q(q, w.model.dof(), kWhere);
  w.place(q);
  if (w.any_collision()) {
    Proximity p;
    const auto hits = contacts(q);
    if (!hits.empty()) {
      p.first = hits.front().first;
      p.second = hits.front().second;
    }
    return p;
  }
  Proximity p = w.closest();
  if (!std::isfinite(p.distance)) p.distance = std::numeric_limits<double>::infinity();
  return p;
}

void CollisionWorld::link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& world_T_link) const {
  constexpr const char* kWhere = "garrt::scene::CollisionWorld::link_poses";
  const Impl& w = alive(impl_, kWhere);
  check_q(q, w.model.dof(), kWhere);
  w.model.forward_kinematics(q, world_T_link);
  for (auto& t : world_T_link) t = w.world_T_base * t;
}

}  // namespace garrt::scene
