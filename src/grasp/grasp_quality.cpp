// The analytic grasp-quality measure (docs/graspmap.md): SDF of the parametric mug, open-gripper
// boxes by subdivision, pads by sphere-traced ray grids, antipodal × centring.

#include "garrt/grasp/grasp_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "mesh_solid.hpp"

namespace garrt::grasp {

namespace {

constexpr const char* kWhere = "garrt::grasp::GraspQuality";
constexpr int kMaxTraceSteps = 256;
constexpr int kMaxPatchRays = 512;

// Signed distance of a 2-D box with centre c and half extents h.
inline double box2(double px, double pz, double cx, double cz, double hx, double hz) {
  const double qx = std::abs(px - cx) - hx, qz = std::abs(pz - cz) - hz;
  const double ox = std::max(qx, 0.0), oz = std::max(qz, 0.0);
  return std::sqrt(ox * ox + oz * oz) + std::min(std::max(qx, qz), 0.0);
}

// √(a² + b²) without std::hypot's overflow care (lengths here are metres near the mug): the
// SDF is the hot path and std::hypot is several times slower.
inline double norm2(double a, double b) { return std::sqrt(a * a + b * b); }

inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

std::string_view to_string(GraspType type) {
  switch (type) {
    case GraspType::kHandle: return "handle";
    case GraspType::kBody: return "body";
    case GraspType::kRim: return "rim";
    case GraspType::kNone: break;
  }
  return "none";
}

GraspType grasp_type_from_string(std::string_view text) {
  for (GraspType t : {GraspType::kNone, GraspType::kHandle, GraspType::kBody, GraspType::kRim}) {
    if (to_string(t) == text) return t;
  }
  throw InvalidArgument(detail::concat("garrt::grasp::grasp_type_from_string: unknown grasp type '", text,
                                       "' (expected none, handle, body or rim)"));
}

struct GraspQuality::PadHit {
  int region = 0;      // mesh objects: the surface region under the contact
  double depth = 0.0;  // distance travelled by the pad to its first contact
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
};

GraspQuality::GraspQuality(Mug mug, Gripper gripper, QualityOptions options)
    : mug_(std::move(mug)), gripper_(std::move(gripper)), options_(options) {
  setup();
}

GraspQuality::GraspQuality(MeshObject mesh, Gripper gripper, QualityOptions options)
    : gripper_(std::move(gripper)), options_(options) {
  mesh_ = std::make_shared<const MeshObject>(std::move(mesh));
  solid_ = std::make_shared<const internal::MeshSolid>(mesh_->mesh, mesh_->triangle_part);
  setup();
}

GraspQuality::GraspQuality(const ObjectModel& object, Gripper gripper, QualityOptions options)
    : GraspQuality(object.is_mug() ? GraspQuality(object.mug(), std::move(gripper), options)
                                   : GraspQuality(object.mesh_object(), std::move(gripper), options)) {}

const Mug& GraspQuality::mug() const {
  check_arg(mesh_ == nullptr, "garrt::grasp::GraspQuality::mug", "the object is a mesh, not the parametric mug");
  return mug_;
}

const MeshObject& GraspQuality::mesh_object() const {
  check_arg(mesh_ != nullptr, "garrt::grasp::GraspQuality::mesh_object", "the object is the parametric mug");
  return *mesh_;
}

void GraspQuality::setup() {
  const QualityOptions& o = options_;
  check_positive(o.friction, kWhere, "friction");
  check_positive(o.centring_width, kWhere, "centring_width");
  check_positive(o.centring_length, kWhere, "centring_length");
  check_positive(o.patch_tolerance, kWhere, "patch_tolerance");
  check_positive(o.collision_tolerance, kWhere, "collision_tolerance");
  check_positive(o.trace_tolerance, kWhere, "trace_tolerance");
  check_arg(std::isfinite(o.ray_spacing) && o.ray_spacing >= 1e-4, kWhere, "ray_spacing: must be >= 1e-4 m, got ",
            o.ray_spacing);
  check_arg(std::isfinite(o.pre_grasp_opening), kWhere, "pre_grasp_opening: not finite");
  opening_ = o.pre_grasp_opening < 0.0 ? gripper_.stroke() : o.pre_grasp_opening;
  check_arg(opening_ > 0.0 && opening_ <= gripper_.stroke(), kWhere, "pre_grasp_opening: must be in (0, stroke = ",
            gripper_.stroke(), "], got ", opening_);
  const FingerPad pad = gripper_.pad(FingerSide::kLeft, opening_);
  check_arg(std::isfinite(o.pad_margin) && o.pad_margin >= 0.0 && 2.0 * o.pad_margin < pad.width &&
                2.0 * o.pad_margin < pad.length,
            kWhere, "pad_margin: must be >= 0 and leave part of the ", pad.width, " x ", pad.length, " m pad, got ",
            o.pad_margin);

  const auto shapes = gripper_.shapes(opening_);
  for (std::size_t i = 0; i < 3; ++i) {
    boxes_[i].centre = shapes[i].pose.translation();
    boxes_[i].half = 0.5 * std::get<shape::Box>(shapes[i].geometry).size;
  }
  // A grid through the TCP's line (u = 0, v = 0) with spacing ray_spacing, plus the inset edges:
  // symmetric under u -> -u, and centred grasps are sampled exactly at their centre.
  auto grid = [&](double centre, double extent, std::vector<double>& out) {
    const double lo = centre - 0.5 * extent + o.pad_margin, hi = centre + 0.5 * extent - o.pad_margin;
    const double s = o.ray_spacing;
    out.push_back(lo);
    for (long k = static_cast<long>(std::floor(lo / s)) + 1; k * s < hi; ++k) {
      if (k * s - lo > 1e-3 * s && hi - k * s > 1e-3 * s) out.push_back(k * s);
    }
    out.push_back(hi);
  };
  // The grid's size, counted before it is built (a pad of 1e6 m filled the memory first): the two
  // ends and the multiples of s strictly between them, as grid() takes them.
  auto count = [&](double centre, double extent) {
    const double lo = centre - 0.5 * extent + o.pad_margin, hi = centre + 0.5 * extent - o.pad_margin, s = o.ray_spacing;
    return 2.0 + std::max(0.0, std::ceil((hi - 1e-3 * s) / s) - std::floor((lo + 1e-3 * s) / s) - 1.0);
  };
  const double rays = count(pad.centre.x(), pad.width) * count(pad.centre.z(), pad.length);
  check_arg(rays <= kMaxPatchRays * 8.0, kWhere, "the ", pad.width, " x ", pad.length, " m finger pad needs ", rays,
            " rays at ray_spacing ", o.ray_spacing, " m, at most ", kMaxPatchRays * 8,
            " (a pad this large needs a coarser ray_spacing)");
  std::vector<double> us, vs;
  grid(pad.centre.x(), pad.width, us);
  grid(pad.centre.z(), pad.length, vs);
  check_arg(us.size() * vs.size() <= static_cast<std::size_t>(kMaxPatchRays) * 8, kWhere,
            "ray_spacing: too fine (", us.size() * vs.size(), " rays per pad)");
  for (double v : vs) {
    for (double u : us) {
      ray_u_.push_back(u);
      ray_v_.push_back(v);
    }
  }
  cos_half_angle_ = std::cos(mug_.handle_half_angle());
  sin_half_angle_ = std::sin(mug_.handle_half_angle());
}

double GraspQuality::body_distance(const Eigen::Vector3d& p) const {
  const MugDimensions& d = mug_.dimensions();
  const double r = norm2(p.x(), p.y());
  // The body's cross-section in (r, z) is the union of the bottom slab and the wall.
  const double slab = box2(r, p.z(), 0.0, 0.5 * d.bottom, d.outer_radius, 0.5 * d.bottom);
  const double wall = box2(r, p.z(), d.outer_radius - 0.5 * d.wall, 0.5 * d.height, 0.5 * d.wall, 0.5 * d.height);
  return std::min(slab, wall);
}

double GraspQuality::handle_distance(const Eigen::Vector3d& p) const {
  const MugDimensions& d = mug_.dimensions();
  const double dx = p.x() - d.handle_centre_x, dz = p.z() - d.handle_centre_z;
  const double rho = norm2(dx, dz);
  const double torus = norm2(rho - d.handle_major_radius, p.y()) - d.handle_tube_radius;
  if (dx >= rho * cos_half_angle_) return torus;
  // Beyond an end of the arc: the distance to the arc's wedge is a lower bound (the ends are buried
  // in the wall, so this only matters inside the body's material or cavity).
  const double ex = cos_half_angle_, ez = dz >= 0.0 ? sin_half_angle_ : -sin_half_angle_;
  const double t = std::max(0.0, dx * ex + dz * ez);
  return std::max(torus, norm2(dx - t * ex, dz - t * ez));
}

double GraspQuality::signed_distance(const Eigen::Vector3d& p) const {
  return std::min(body_distance(p), handle_distance(p));
}

Eigen::Vector3d GraspQuality::normal(const Eigen::Vector3d& p) const {
  constexpr double h = 1e-7;
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d a = p, b = p;
    a[k] += h;
    b[k] -= h;
    g[k] = signed_distance(a) - signed_distance(b);
  }
  const double n = g.norm();
  return n > 0.0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::Zero();
}

bool GraspQuality::on_handle(const Eigen::Vector3d& p) const { return handle_distance(p) < body_distance(p); }

bool GraspQuality::box_collides(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, const BoxTcp& box) const {
  const double tol = options_.collision_tolerance;
  // Depth-first subdivision with an explicit stack (no allocation: depth ≤ ~3·log2(size/tol)).
  std::array<BoxTcp, 160> stack;
  std::size_t top = 0;
  stack[top++] = box;
  while (top > 0) {
    const BoxTcp cell = stack[--top];
    const double d = signed_distance(p + r * cell.centre);
    const double rho = cell.half.norm();
    if (d < tol) return true;
    if (d >= rho + tol) continue;
    if (rho < 0.5 * tol || top + 2 > stack.size()) return true;
    int k = 0;
    cell.half.maxCoeff(&k);
    BoxTcp a = cell, b = cell;
    a.half[k] *= 0.5;
    b.half[k] *= 0.5;
    a.centre[k] -= a.half[k];
    b.centre[k] += b.half[k];
    stack[top++] = a;
    stack[top++] = b;
  }
  return false;
}

bool GraspQuality::trace_pad(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, double side, PadHit& hit) const {
  const double travel = 0.5 * opening_;
  const double tol = options_.trace_tolerance;
  const Eigen::Vector3d dir = -side * r.col(1);
  const std::size_t n = ray_u_.size();
  // Quick rejection: the whole swept prism is farther from the mug than its circumradius.
  {
    const FingerPad pad = gripper_.pad(FingerSide::kLeft, opening_);
    const Eigen::Vector3d centre(pad.centre.x(), side * 0.5 * travel, pad.centre.z());
    const double radius = 0.5 * std::sqrt(pad.width * pad.width + pad.length * pad.length + travel * travel);
    if (signed_distance(p + r * centre) > radius + tol) return false;
  }
  std::array<double, 8 * kMaxPatchRays> depth;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    depth[i] = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d origin = p + r * Eigen::Vector3d(ray_u_[i], side * travel, ray_v_[i]);
    const double limit = std::min(travel, best + options_.patch_tolerance);
    double t = 0.0;
    for (int step = 0; step < kMaxTraceSteps; ++step) {
      const double d = signed_distance(origin + t * dir);
      if (d < tol) {
        depth[i] = t;
        best = std::min(best, t);
        break;
      }
      t += d;
      if (t > limit) break;
    }
  }
  if (!std::isfinite(best)) return false;
  // Elastic-foundation pad: a ray whose surface lies e behind the first contact presses with
  // weight (δ − e)/δ, δ = patch_tolerance (the pad's compliance).
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  const double delta = options_.patch_tolerance;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(depth[i] <= best + delta)) continue;
    const double w = (delta - (depth[i] - best)) / delta;
    if (w <= 0.0) continue;
    const Eigen::Vector3d q = p + r * Eigen::Vector3d(ray_u_[i], side * travel, ray_v_[i]) + depth[i] * dir;
    point += w * q;
    nsum += w * normal(q);
    wsum += w;
  }
  hit.depth = best;
  hit.point = point / wsum;
  const double len = nsum.norm();
  hit.normal = len > 0.0 ? Eigen::Vector3d(nsum / len) : Eigen::Vector3d(-dir);
  return true;
}

bool GraspQuality::mesh_box_collides(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, const BoxTcp& box) const {
  const Eigen::Vector3d centre = p + r * box.centre;
  const Eigen::Vector3d half = box.half + Eigen::Vector3d::Constant(options_.collision_tolerance);
  return solid_->box_meets_surface(r, centre, half) || solid_->contains(centre);
}

bool GraspQuality::trace_pad_mesh(const Eigen::Matrix3d& r, const Eigen::Vector3d& p, double side, PadHit& hit) const {
  const double travel = 0.5 * opening_;
  const Eigen::Vector3d dir = -side * r.col(1);
  const std::size_t n = ray_u_.size();
  std::array<double, 8 * kMaxPatchRays> depth;
  std::array<std::uint32_t, 8 * kMaxPatchRays> tri;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    depth[i] = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d origin = p + r * Eigen::Vector3d(ray_u_[i], side * travel, ray_v_[i]);
    internal::MeshSolid::Hit h;
    if (solid_->first_hit(origin, dir, std::min(travel, best + options_.patch_tolerance), h)) {
      depth[i] = h.t;
      tri[i] = h.triangle;
      best = std::min(best, h.t);
    }
  }
  if (!std::isfinite(best)) return false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero();
  double wsum = 0.0, wmax = 0.0;
  const double delta = options_.patch_tolerance;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(depth[i] <= best + delta)) continue;
    const double w = (delta - (depth[i] - best)) / delta;
    if (w <= 0.0) continue;
    point += w * (p + r * Eigen::Vector3d(ray_u_[i], side * travel, ray_v_[i]) + depth[i] * dir);
    nsum += w * solid_->normal(tri[i]);
    wsum += w;
    if (w > wmax) {  // the region under the most pressed ray (first in grid order on ties)
      wmax = w;
      hit.region = mesh_->triangle_region[tri[i]];
    }
  }
  hit.depth = best;
  hit.point = point / wsum;
  const double len = nsum.norm();
  hit.normal = len > 0.0 ? Eigen::Vector3d(nsum / len) : Eigen::Vector3d(-dir);
  return true;
}

void GraspQuality::classify(GraspGrade& g, const PadHit& left, const PadHit& right) const {
  if (mesh_) {
    g.type = GraspType::kBody;
    std::string a = mesh_->region_names[static_cast<std::size_t>(left.region)];
    std::string b = mesh_->region_names[static_cast<std::size_t>(right.region)];
    if (b < a) std::swap(a, b);
    g.region = a == b ? a : a + "/" + b;
    return;
  }
  const MugDimensions& d = mug_.dimensions();
  auto cavity_side = [&](const Eigen::Vector3d& c) {
    return std::hypot(c.x(), c.y()) < d.outer_radius - 0.5 * d.wall && c.z() > 0.5 * d.bottom;
  };
  // Classify by the surface points under the contacts (the patch means may lie off the surface).
  const Eigen::Vector3d sl = left.point, sr = right.point;
  if (on_handle(sl) && on_handle(sr)) {
    g.type = GraspType::kHandle;
  } else if (cavity_side(sl) || cavity_side(sr)) {
    g.type = GraspType::kRim;
  } else {
    g.type = GraspType::kBody;
  }
}

GraspGrade GraspQuality::grade(const Eigen::Isometry3d& object_T_tcp) const {
  check_arg(object_T_tcp.matrix().allFinite(), "garrt::grasp::GraspQuality::grade", "pose is not finite");
  GraspGrade g;
  const Eigen::Matrix3d r = object_T_tcp.linear();
  const Eigen::Vector3d p = object_T_tcp.translation();
  const std::string word = object_word();

  for (int i = 0; i < 3; ++i) {
    if (mesh_ ? mesh_box_collides(r, p, boxes_[i]) : box_collides(r, p, boxes_[i])) {
      // The fingers are mirror images: name the part only for the palm, so that mirrored poses agree.
      g.reason = "open gripper collides with the " + word + (i == 0 ? " (palm)" : " (finger)");
      return g;
    }
  }

  PadHit left, right;
  const bool hit_left = mesh_ ? trace_pad_mesh(r, p, 1.0, left) : trace_pad(r, p, 1.0, left);
  const bool hit_right = mesh_ ? trace_pad_mesh(r, p, -1.0, right) : trace_pad(r, p, -1.0, right);
  if (!hit_left || !hit_right) {
    g.reason = (hit_left || hit_right ? "a jaw misses the " : "both jaws miss the ") + word;
    return g;
  }
  g.contact_left = left.point;
  g.contact_right = right.point;
  g.normal_left = left.normal;
  g.normal_right = right.normal;
  g.closed_opening = std::max(0.0, opening_ - left.depth - right.depth);

  // The jaws push along their closing line ±y: each contact's inward normal must lie within the
  // friction cone about it.
  const Eigen::Vector3d closing = r.col(1);
  // Per contact, the share of the available friction that holding a force along the closing line
  // leaves unused, 1 − tan α / μ (0 at the cone's edge); their geometric mean.
  auto margin = [&](double alpha) {
    return alpha >= 0.5 * kPi ? 0.0 : std::max(0.0, 1.0 - std::tan(alpha) / options_.friction);
  };
  const double a_left = angle_between(left.normal, closing), a_right = angle_between(right.normal, -closing);
  g.antipodal = std::sqrt(margin(a_left) * margin(a_right));

  const Eigen::Vector3d mid = r.transpose() * (0.5 * (left.point + right.point) - p);
  const double mx = mid.x() / options_.centring_width, mz = mid.z() / options_.centring_length;
  g.centring = std::exp(-0.5 * (mx * mx + mz * mz));
  g.quality = std::clamp(g.antipodal * g.centring, 0.0, 1.0);
  classify(g, left, right);
  if (g.quality <= 0.0) {
    g.quality = 0.0;
    g.type = GraspType::kNone;
    g.region.clear();
    g.reason = g.antipodal <= 0.0 ? "contact outside the friction cone" : "contacts far from the pad centre";
  }
  return g;
}

}  // namespace garrt::grasp
