// The parametric mug: validation, membership, meshes, and its YAML file.

#include "garrt/grasp/mug.hpp"

#include <cmath>

#include "mug_yaml.hpp"
#include "yaml/yaml_reader.hpp"
#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::grasp {

namespace {


std::uint32_t add(shape::TriangleMesh& m, const Eigen::Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

}  // namespace

Mug::Mug(const MugDimensions& d, std::string name) : d_(d), name_(std::move(name)) {
  const char* where = "garrt::grasp::Mug";
  check_positive(d.outer_radius, where, "outer_radius");
  check_positive(d.height, where, "height");
  check_positive(d.wall, where, "wall");
  check_positive(d.bottom, where, "bottom");
  check_positive(d.handle_major_radius, where, "handle.major_radius");
  check_positive(d.handle_tube_radius, where, "handle.tube_radius");
  check_arg(std::isfinite(d.handle_centre_x), where, "handle.centre_x: not finite");
  check_arg(std::isfinite(d.handle_centre_z), where, "handle.centre_z: not finite");
  check_arg(d.wall < d.outer_radius, where, "wall: must be < outer_radius");
  check_arg(d.bottom < d.height, where, "bottom: must be < height");
  check_arg(d.handle_tube_radius < d.handle_major_radius, where, "handle.tube_radius: must be < major_radius");
  check_arg(d.body_segments >= 3 && d.handle_segments >= 3 && d.tube_segments >= 3, where,
            "mesh segments must be >= 3");
  const double mid = d.outer_radius - 0.5 * d.wall;
  const double c = (mid - d.handle_centre_x) / d.handle_major_radius;
  check_arg(std::abs(c) < 1.0, where, "handle: its arc does not cross the middle of the wall (|mid-wall radius - centre_x| must be < major_radius)");
  handle_half_angle_ = std::acos(c);
  check_arg(d.handle_centre_x + d.handle_major_radius - d.handle_tube_radius > d.outer_radius, where,
            "handle: the tube touches the body between its ends (no gap for a finger)");
  const double z_top = d.handle_centre_z + d.handle_major_radius * std::sin(handle_half_angle_);
  const double z_bottom = d.handle_centre_z - d.handle_major_radius * std::sin(handle_half_angle_);
  check_arg(z_bottom - d.handle_tube_radius >= 0.0 && z_top + d.handle_tube_radius <= d.height, where,
            "handle: its ends must lie within the body's height [0, height]");
}

Eigen::Vector3d Mug::handle_point(double phi) const {
  return {d_.handle_centre_x + d_.handle_major_radius * std::cos(phi), 0.0,
          d_.handle_centre_z + d_.handle_major_radius * std::sin(phi)};
}

bool Mug::in_cavity(const Eigen::Vector3d& p) const {
  return std::hypot(p.x(), p.y()) < inner_radius() && p.z() > d_.bottom && p.z() <= d_.height;
}

bool Mug::contains(const Eigen::Vector3d& p) const {
  const double r = std::hypot(p.x(), p.y());
  if (p.z() >= 0.0 && p.z() <= d_.height && r <= d_.outer_radius && !(r < inner_radius() && p.z() > d_.bottom)) {
    return true;
  }
  const double dx = p.x() - d_.handle_centre_x, dz = p.z() - d_.handle_centre_z;
  const double phi = std::atan2(dz, dx);
  if (std::abs(phi) > handle_half_angle_) return false;
  return std::hypot(std::hypot(dx, dz) - d_.handle_major_radius, p.y()) <= d_.handle_tube_radius;
}

shape::TriangleMesh Mug::body_mesh() const {
  shape::TriangleMesh m;
  const int n = d_.body_segments;
  const double ro = d_.outer_radius, ri = inner_radius(), h = d_.height, b = d_.bottom;
  const std::uint32_t centre_bottom = add(m, Eigen::Vector3d(0, 0, 0));
  const std::uint32_t centre_inner = add(m, Eigen::Vector3d(0, 0, b));
  // Per segment i: outer bottom, outer top, inner top, inner bottom.
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n, ca = std::cos(a), sa = std::sin(a);
    m.vertices.emplace_back(ro * ca, ro * sa, 0.0);
    m.vertices.emplace_back(ro * ca, ro * sa, h);
    m.vertices.emplace_back(ri * ca, ri * sa, h);
    m.vertices.emplace_back(ri * ca, ri * sa, b);
  }
  auto v = [&](int i, int k) { return static_cast<std::uint32_t>(2 + 4 * (i % n) + k); };
  for (int i = 0; i < n; ++i) {
    const int j = i + 1;
    m.triangles.push_back({v(i, 0), v(j, 0), v(j, 1)});  // outer wall
    m.triangles.push_back({v(i, 0), v(j, 1), v(i, 1)});
    m.triangles.push_back({v(i, 1), v(j, 1), v(j, 2)});  // rim
    m.triangles.push_back({v(i, 1), v(j, 2), v(i, 2)});
    m.triangles.push_back({v(i, 3), v(j, 2), v(j, 3)});  // inner wall (normals towards the axis)
    m.triangles.push_back({v(i, 3), v(i, 2), v(j, 2)});
    m.triangles.push_back({centre_inner, v(i, 3), v(j, 3)});   // inner bottom, facing up
    m.triangles.push_back({centre_bottom, v(j, 0), v(i, 0)});  // outer bottom, facing down
  }
  return m;
}

shape::TriangleMesh Mug::handle_mesh() const {
  shape::TriangleMesh m;
  const int na = d_.handle_segments, nt = d_.tube_segments;
  const double r = d_.handle_tube_radius;
  // Rings along the arc; ring frame (N, B, T): N radial in the x–z plane, B = +y, T the tangent.
  for (int a = 0; a <= na; ++a) {
    const double phi = -handle_half_angle_ + 2.0 * handle_half_angle_ * a / na;
    const Eigen::Vector3d c = handle_point(phi);
    const Eigen::Vector3d nrm(std::cos(phi), 0.0, std::sin(phi)), bin(0.0, 1.0, 0.0);
    for (int t = 0; t < nt; ++t) {
      const double psi = 2.0 * kPi * t / nt;
      m.vertices.push_back(c + r * (std::cos(psi) * nrm + std::sin(psi) * bin));
    }
  }
  auto v = [&](int a, int t) { return static_cast<std::uint32_t>(a * nt + (t % nt)); };
  for (int a = 0; a < na; ++a) {
    for (int t = 0; t < nt; ++t) {
      m.triangles.push_back({v(a, t), v(a, t + 1), v(a + 1, t + 1)});
      m.triangles.push_back({v(a, t), v(a + 1, t + 1), v(a + 1, t)});
    }
  }
  const std::uint32_t start = add(m, handle_point(-handle_half_angle_));
  const std::uint32_t end = add(m, handle_point(handle_half_angle_));
  for (int t = 0; t < nt; ++t) {
    m.triangles.push_back({start, v(0, t + 1), v(0, t)});
    m.triangles.push_back({end, v(na, t), v(na, t + 1)});
  }
  return m;
}

std::vector<shape::Shape> Mug::collision_shapes() const {
  return {shape::Shape{body_mesh(), Eigen::Isometry3d::Identity()}, shape::Shape{handle_mesh(), Eigen::Isometry3d::Identity()}};
}

double Mug::body_volume() const {
  const double ri = inner_radius();
  return kPi * (d_.outer_radius * d_.outer_radius * d_.height - ri * ri * (d_.height - d_.bottom));
}

double Mug::body_mesh_volume_expected() const {
  const double n = d_.body_segments, ri = inner_radius();
  return 0.5 * n * std::sin(2.0 * kPi / n) *
         (d_.outer_radius * d_.outer_radius * d_.height - ri * ri * (d_.height - d_.bottom));
}

Eigen::AlignedBox3d Mug::bounds() const {
  const double ro = d_.outer_radius;
  Eigen::AlignedBox3d b(Eigen::Vector3d(-ro, -ro, 0.0), Eigen::Vector3d(std::max(ro, handle_reach()), ro, d_.height));
  return b;
}

Mug read_mug(const std::filesystem::path& path) {
  const garrt::detail::YamlReader r(path.string());
  return internal::mug_from_yaml(r, r.load(io::read_text_file(path)));
}

Mug internal::mug_from_yaml(const garrt::detail::YamlReader& r, const YAML::Node& root) {
  r.check_keys(root, "", {"format", "version", "type", "name", "units", "body", "handle", "mesh"});
  r.check_format(root, "garrt-object");
  const YAML::Node type = r.require(root, "", "type");
  if (r.string(type, "type") != "mug") r.fail(type, "type", "unsupported object type '" + type.Scalar() + "' (supported: mug)");
  if (r.has(root, "units") && r.string(root["units"], "units") != "m") r.fail(root["units"], "units", "must be 'm'");
  const std::string name = r.has(root, "name") ? r.name(root["name"], "name") : std::string("mug");

  MugDimensions d;
  const YAML::Node body = r.require(root, "", "body");
  r.check_keys(body, "body", {"outer_radius", "height", "wall", "bottom"});
  d.outer_radius = r.positive(r.require(body, "body", "outer_radius"), "body.outer_radius");
  d.height = r.positive(r.require(body, "body", "height"), "body.height");
  d.wall = r.positive(r.require(body, "body", "wall"), "body.wall");
  d.bottom = r.positive(r.require(body, "body", "bottom"), "body.bottom");
  const YAML::Node handle = r.require(root, "", "handle");
  r.check_keys(handle, "handle", {"centre", "major_radius", "tube_radius"});
  const YAML::Node centre = r.require(handle, "handle", "centre");
  const std::vector<double> c = r.numbers(centre, "handle.centre");
  if (c.size() != 2) r.fail(centre, "handle.centre", "expected [x, z] of the arc centre");
  d.handle_centre_x = c[0];
  d.handle_centre_z = c[1];
  d.handle_major_radius = r.positive(r.require(handle, "handle", "major_radius"), "handle.major_radius");
  d.handle_tube_radius = r.positive(r.require(handle, "handle", "tube_radius"), "handle.tube_radius");
  if (r.has(root, "mesh")) {
    const YAML::Node mesh = root["mesh"];
    r.check_keys(mesh, "mesh", {"body_segments", "handle_segments", "tube_segments"});
    auto seg = [&](const char* key, int& out) {
      if (!r.has(mesh, key)) return;
      out = r.integer(mesh[key], std::string("mesh.") + key);
      if (out < 3 || out > 1024) r.fail(mesh[key], std::string("mesh.") + key, "must be in [3, 1024]");
    };
    seg("body_segments", d.body_segments);
    seg("handle_segments", d.handle_segments);
    seg("tube_segments", d.tube_segments);
  }
  try {
    return Mug(d, name);
  } catch (const InvalidArgument& e) {
    // "garrt::grasp::Mug: handle: its arc ..." → "<file>:<line of handle>: handle: its arc ..."
    std::string what = e.what();
    const std::string prefix = "garrt::grasp::Mug: ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    const auto colon = what.find(": ");
    std::string field = "body";
    if (colon != std::string::npos) {
      field = what.substr(0, colon);
      what = what.substr(colon + 2);
    }
    const bool about_handle = field.rfind("handle", 0) == 0;
    if (!about_handle && colon != std::string::npos) field = "body." + field;
    r.fail(about_handle ? handle : body, field, what);
  }
}

}  // namespace garrt::grasp
