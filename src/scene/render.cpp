// Scene pictures: orthographic SVG views and OBJ export.

#include "garrt/scene/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "garrt/error.hpp"
#include "garrt/scene/scene.hpp"

namespace garrt::scene {

namespace {

struct Rgb {
  double r, g, b;
};

Rgb parse_colour(const std::string& hex) {
  auto h = [&](std::size_t i) { return std::stoi(hex.substr(i, 2), nullptr, 16) / 255.0; };
  if (hex.size() != 7 || hex[0] != '#') return {0.5, 0.5, 0.5};
  return {h(1), h(3), h(5)};
}

std::string to_hex(Rgb c) {
  auto q = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", q(c.r), q(c.g), q(c.b));
  return buf;
}

std::string default_colour(RenderPart part) {
  switch (part) {
    case RenderPart::kRobot: return "#2f6db5";     // Motoman blue
    case RenderPart::kGripper: return "#4a4d52";   // anodised dark grey
    case RenderPart::kObstacle: return "#c8a165";  // wood
    case RenderPart::kObject: return "#4fa89f";    // teal: stands out from wood and steel
  }
  return "#808080";
}

struct View {
  const char* title;
  Eigen::Vector3d right, up, toward;  // toward: from the scene to the viewer
};

struct Panel {
  View view;
  bool grid = true;                 // metric grid and tick labels (axis-aligned views)
  double x0 = 0, y0 = 0;            // top-left corner (px)
  double min_right = 0, max_up = 0; // world coordinates at that corner
  double width = 0, height = 0;     // px

  /// Sizes the panel to show `bounds` at `ppm` pixels per metre.
  void fit(const Eigen::AlignedBox3d& bounds, double ppm) {
    double r0 = 1e300, r1 = -1e300, u0 = 1e300, u1 = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      r0 = std::min(r0, corner.dot(view.right));
      r1 = std::max(r1, corner.dot(view.right));
      u0 = std::min(u0, corner.dot(view.up));
      u1 = std::max(u1, corner.dot(view.up));
    }
    min_right = r0;
    max_up = u1;
    width = (r1 - r0) * ppm;
    height = (u1 - u0) * ppm;
  }

  /// Sizes the panel to the projected vertices of `items` plus `margin` metres.
  void fit(const std::vector<RenderItem>& items, double margin, double ppm) {
    double r0 = 1e300, r1 = -1e300, u0 = 1e300, u1 = -1e300;
    for (const auto& it : items) {
      for (const auto& v : it.mesh.vertices) {
        r0 = std::min(r0, v.dot(view.right));
        r1 = std::max(r1, v.dot(view.right));
        u0 = std::min(u0, v.dot(view.up));
        u1 = std::max(u1, v.dot(view.up));
      }
    }
    min_right = r0 - margin;
    max_up = u1 + margin;
    width = (r1 - r0 + 2 * margin) * ppm;
    height = (u1 - u0 + 2 * margin) * ppm;
  }
};

struct Face {
  double depth;
  std::array<double, 8> xy;
  int corners;  // 3 or 4
  std::string fill;
};

/// Faces of a mesh: each triangle, or two consecutive coplanar triangles sharing an edge merged
/// into a quad (box faces, cylinder sides), which avoids antialiasing seams along the diagonals.
std::vector<std::vector<std::uint32_t>> mesh_faces(const shape::TriangleMesh& m) {
  std::vector<std::vector<std::uint32_t>> out;
  auto normal = [&](const std::array<std::uint32_t, 3>& f) {
    const Eigen::Vector3d n = (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]);
    const double len = n.norm();
    return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  };
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    if (i + 1 < m.triangles.size()) {
      const auto& u = m.triangles[i + 1];
      bool merged = false;
      for (int k = 0; k < 3 && !merged; ++k) {
        const std::uint32_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
        for (int e = 0; e < 3; ++e) {
          if (u[static_cast<std::size_t>(e)] == b && u[static_cast<std::size_t>((e + 1) % 3)] == a &&
              (normal(t) - normal(u)).norm() < 1e-9) {
            out.push_back({a, u[static_cast<std::size_t>((e + 2) % 3)], b, t[static_cast<std::size_t>((k + 2) % 3)]});
            merged = true;
            break;
          }
        }
      }
      if (merged) {
        ++i;
        continue;
      }
    }
    out.push_back({t[0], t[1], t[2]});
  }
  return out;
}

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}


/// Where a world point lands in a panel at `ppm` pixels per metre.
struct Projector {
  const Panel& p;
  double ppm;
  void operator()(const Eigen::Vector3d& w, double& x, double& y) const {
    x = p.x0 + (w.dot(p.view.right) - p.min_right) * ppm;
    y = p.y0 + (p.max_up - w.dot(p.view.up)) * ppm;
  }
};

/// Grid every 0.25 m, labelled every 0.5 m, and the floor z = 0 in the side and front views.
void draw_grid(std::ostream& os, const Panel& p, double ppm) {
  const View& v = p.view;
  const double r_lo = p.min_right, r_hi = p.min_right + p.width / ppm;
  const double u_hi = p.max_up, u_lo = p.max_up - p.height / ppm;
  os << "<g stroke=\"#e3e3dc\" stroke-width=\"0.6\">\n";
  for (double g = std::ceil(r_lo / 0.25) * 0.25; g <= r_hi; g += 0.25) {
    const double x = p.x0 + (g - r_lo) * ppm;
    os << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(p.y0) << "\" x2=\"" << fmt(x) << "\" y2=\"" << fmt(p.y0 + p.height) << "\"/>\n";
  }
  for (double g = std::ceil(u_lo / 0.25) * 0.25; g <= u_hi; g += 0.25) {
    const double y = p.y0 + (u_hi - g) * ppm;
    os << "<line x1=\"" << fmt(p.x0) << "\" y1=\"" << fmt(y) << "\" x2=\"" << fmt(p.x0 + p.width) << "\" y2=\"" << fmt(y) << "\"/>\n";
  }
  os << "</g>\n<g font-family=\"sans-serif\" font-size=\"9\" fill=\"#777\">\n";
  for (double g = std::ceil(r_lo / 0.5) * 0.5; g <= r_hi; g += 0.5) {
    os << "<text x=\"" << fmt(p.x0 + (g - r_lo) * ppm) << "\" y=\"" << fmt(p.y0 + p.height + 11)
       << "\" text-anchor=\"middle\">" << fmt(g + 0.0) << "</text>\n";
  }
  for (double g = std::ceil(u_lo / 0.5) * 0.5; g <= u_hi; g += 0.5) {
    os << "<text x=\"" << fmt(p.x0 - 3) << "\" y=\"" << fmt(p.y0 + (u_hi - g) * ppm + 3) << "\" text-anchor=\"end\">"
       << fmt(g + 0.0) << "</text>\n";
  }
  os << "</g>\n";
  if (std::abs(v.up.z()) > 0.5 && u_lo < 0.0 && u_hi > 0.0) {
    const double y = p.y0 + u_hi * ppm;
    os << "<line x1=\"" << fmt(p.x0) << "\" y1=\"" << fmt(y) << "\" x2=\"" << fmt(p.x0 + p.width) << "\" y2=\"" << fmt(y)
       << "\" stroke=\"#888\" stroke-width=\"1.2\"/>\n";
  }
}

/// Appends a projected polygon of `count` corners filled with `fill`.
void add_face(std::vector<Face>& faces, const Projector& project, const Eigen::Vector3d& toward,
              const Eigen::Vector3d* corners, int count, const std::string& fill) {
  Face face;
  face.corners = count;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < count; ++k) {
    centroid += corners[k];
    project(corners[k], face.xy[static_cast<std::size_t>(2 * k)], face.xy[static_cast<std::size_t>(2 * k + 1)]);
  }
  face.depth = (centroid / count).dot(toward);
  face.fill = fill;
  faces.push_back(std::move(face));
}

/// Painter's order by centroid fails for large faces (a table top drawn over the mug on it):
/// a quad a, b, c, d is split into pieces of at most kMaxPiece so that depth is sorted locally.
void add_quad_pieces(std::vector<Face>& faces, const Projector& project, const Eigen::Vector3d& toward,
                     const std::array<Eigen::Vector3d, 4>& q, const std::string& fill) {
  const Eigen::Vector3d &a = q[0], &b = q[1], &c = q[2], &d = q[3];
  constexpr double kMaxPiece = 0.2;
  const int nu = std::max(1, static_cast<int>(std::ceil(std::max((b - a).norm(), (c - d).norm()) / kMaxPiece)));
  const int nv = std::max(1, static_cast<int>(std::ceil(std::max((d - a).norm(), (c - b).norm()) / kMaxPiece)));
  auto at = [&](double u, double w) { return (1 - u) * (1 - w) * a + u * (1 - w) * b + u * w * c + (1 - u) * w * d; };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u0 = double(i) / nu, u1 = double(i + 1) / nu, w0 = double(j) / nv, w1 = double(j + 1) / nv;
      const Eigen::Vector3d piece[4] = {at(u0, w0), at(u1, w0), at(u1, w1), at(u0, w1)};
      add_face(faces, project, toward, piece, 4, fill);
    }
  }
}

/// The items' front faces, shaded, in back-to-front order.
std::vector<Face> visible_faces(const View& v, const Projector& project, const std::vector<RenderItem>& items) {
  const Eigen::Vector3d light = (v.toward + 0.7 * v.up + 0.35 * v.right).normalized();
  std::vector<Face> faces;
  for (const auto& item : items) {
    const Rgb base = parse_colour(item.highlight ? std::string("#d62728")
                                                 : (item.colour.empty() ? default_colour(item.part) : item.colour));
    for (const auto& f : mesh_faces(item.mesh)) {
      const Eigen::Vector3d& a = item.mesh.vertices[f[0]];
      const Eigen::Vector3d& b = item.mesh.vertices[f[1]];
      const Eigen::Vector3d& c = item.mesh.vertices[f[2]];
      Eigen::Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      if (len < 1e-18) continue;
      n /= len;
      if (n.dot(v.toward) <= 1e-9) continue;  // back face or edge-on
      const double shade = 0.45 + 0.55 * std::max(0.0, n.dot(light));
      const std::string fill = to_hex({base.r * shade, base.g * shade, base.b * shade});
      if (f.size() == 4) {
        add_quad_pieces(faces, project, v.toward, {a, b, c, item.mesh.vertices[f[3]]}, fill);
      } else {
        const Eigen::Vector3d tri[3] = {a, b, c};
        add_face(faces, project, v.toward, tri, 3, fill);
      }
    }
  }
  std::stable_sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.depth < y.depth; });
  return faces;
}

void draw_faces(std::ostream& os, const std::vector<Face>& faces) {
  for (const auto& f : faces) {
    // A hairline stroke in the fill colour hides the seams between neighbouring faces.
    os << "<polygon points=\"";
    for (int k = 0; k < f.corners; ++k) {
      os << (k ? " " : "") << fmt(f.xy[static_cast<std::size_t>(2 * k)]) << ',' << fmt(f.xy[static_cast<std::size_t>(2 * k + 1)]);
    }
    os << "\" fill=\"" << f.fill << "\" stroke=\"" << f.fill << "\"/>\n";
  }
}

/// The object's outline, dashed, on top: it stays visible behind obstacles.
void draw_object_outlines(std::ostream& os, const Projector& project, const std::vector<RenderItem>& items) {
  for (const auto& item : items) {
    if (item.part != RenderPart::kObject || item.mesh.vertices.empty()) continue;
    std::vector<Eigen::Vector2d> pts;
    for (const auto& w : item.mesh.vertices) {
      double x = 0, y = 0;
      project(w, x, y);
      pts.emplace_back(x, y);
    }
    os << "<polygon points=\"";
    bool first = true;
    for (const auto& h : convex_hull(pts)) {
      os << (first ? "" : " ") << fmt(h.x()) << ',' << fmt(h.y());
      first = false;
    }
    os << "\" fill=\"none\" stroke=\"#1f6f66\" stroke-width=\"1\" stroke-dasharray=\"3,2\"/>\n";
  }
}

void draw_polylines(std::ostream& os, const Projector& project, const std::vector<SvgPolyline>& polylines) {
  for (const auto& line : polylines) {
    if (line.points.empty()) continue;
    os << "<polyline points=\"";
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      double x = 0, y = 0;
      project(line.points[k], x, y);
      os << (k ? " " : "") << fmt(x) << ',' << fmt(y);
    }
    os << "\" fill=\"none\" stroke=\"" << line.colour << "\" stroke-width=\"1.6\"/>\n";
    double x = 0, y = 0;
    project(line.points.front(), x, y);
    os << "<circle cx=\"" << fmt(x) << "\" cy=\"" << fmt(y) << "\" r=\"2.5\" fill=\"" << line.colour << "\"/>\n";
  }
}

/// Names at the obstacles' and the object's centres, moved down until they do not overlap earlier names.
void draw_labels(std::ostream& os, const Projector& project, const std::vector<RenderItem>& items) {
  os << "<g font-family=\"sans-serif\" font-size=\"9\" text-anchor=\"middle\" fill=\"#222\" stroke=\"#fff\" "
        "stroke-width=\"2.5\" paint-order=\"stroke\">\n";
  std::vector<Eigen::AlignedBox2d> placed;
  for (const auto& item : items) {
    if (item.part != RenderPart::kObstacle && item.part != RenderPart::kObject) continue;
    const Eigen::AlignedBox3d b = item.mesh.bounds();
    if (b.isEmpty()) continue;
    double x = 0, y = 0;
    project(b.center(), x, y);
    const double half = 2.7 * static_cast<double>(item.name.size());
    Eigen::AlignedBox2d box(Eigen::Vector2d(x - half, y - 5), Eigen::Vector2d(x + half, y + 5));
    for (int tries = 0; tries < 8; ++tries) {
      const bool clash = std::any_of(placed.begin(), placed.end(), [&](const Eigen::AlignedBox2d& o) { return o.intersects(box); });
      if (!clash) break;
      box.translate(Eigen::Vector2d(0.0, 10.0));
    }
    placed.push_back(box);
    os << "<text x=\"" << fmt(box.center().x()) << "\" y=\"" << fmt(box.center().y() + 3) << "\">" << markup_escaped(item.name)
       << "</text>\n";
  }
  os << "</g>\n";
}

void draw_panel(std::ostream& os, const Panel& p, const std::vector<RenderItem>& items, double ppm, bool labels,
                const std::vector<SvgPolyline>& polylines) {
  const Projector project{p, ppm};
  os << "<g>\n<rect x=\"" << fmt(p.x0) << "\" y=\"" << fmt(p.y0) << "\" width=\"" << fmt(p.width) << "\" height=\""
     << fmt(p.height) << "\" fill=\"#fbfbf8\" stroke=\"#999\"/>\n";
  if (p.grid) draw_grid(os, p, ppm);
  draw_faces(os, visible_faces(p.view, project, items));
  draw_object_outlines(os, project, items);
  draw_polylines(os, project, polylines);
  if (labels) draw_labels(os, project, items);
  os << "<text x=\"" << fmt(p.x0 + 4) << "\" y=\"" << fmt(p.y0 + 13) << "\" font-family=\"sans-serif\" font-size=\"11\" "
     << "fill=\"#333\">" << markup_escaped(p.view.title) << "</text>\n</g>\n";
}

}  // namespace

std::string markup_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<RenderItem> render_items(const Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const std::vector<std::string>& highlight, int segments) {
  check_arg(segments >= 3, "garrt::scene::render_items", "segments must be >= 3");
  const auto& model = scene.robot;
  check_arg(static_cast<std::size_t>(q.size()) == model.dof(), "garrt::scene::render_items", "q has ", q.size(),
            " entries, the robot has ", model.dof(), " active joints");
  auto marked = [&](const std::string& n) { return std::find(highlight.begin(), highlight.end(), n) != highlight.end(); };
  std::vector<Eigen::Isometry3d> poses;
  model.forward_kinematics(q, poses);
  const int mount = scene.gripper ? model.find_link(scene.gripper->urdf().mount_link) : -1;
  std::vector<RenderItem> items;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const auto& link = model.links()[l];
    if (link.collision.empty()) continue;
    RenderItem it;
    it.name = link.name;
    it.part = (mount >= 0 && model.is_ancestor(mount, static_cast<int>(l))) ? RenderPart::kGripper : RenderPart::kRobot;
    if (static_cast<int>(l) == model.root_link()) it.colour = "#8a8f96";
    const Eigen::Isometry3d world_T_link = scene.world_T_base * poses[l];
    for (const auto& s : link.collision) it.mesh.append(shape::tessellate(s.geometry, segments), world_T_link * s.pose);
    it.highlight = marked(link.name);
    items.push_back(std::move(it));
  }
  for (const auto& o : scene.obstacles) {
    RenderItem it;
    it.name = o.name;
    it.part = RenderPart::kObstacle;
    it.colour = o.colour;
    it.mesh.append(shape::tessellate(o.shape.geometry, segments), o.shape.pose);
    it.highlight = marked(o.name);
    items.push_back(std::move(it));
  }
  if (scene.object) {
    RenderItem it;
    it.name = scene.object->name;
    it.part = RenderPart::kObject;
    const grasp::ObjectModel& model = scene.object->model;
    if (model.is_mug()) {
      // A coarser tessellation than the collision mesh keeps the pictures small.
      grasp::MugDimensions d = model.mug().dimensions();
      d.body_segments = std::min(d.body_segments, std::max(segments, 8));
      d.handle_segments = std::min(d.handle_segments, std::max(segments / 2, 6));
      d.tube_segments = std::min(d.tube_segments, std::max(segments / 3, 6));
      const grasp::Mug coarse(d, model.name());
      for (const auto& s : coarse.collision_shapes()) it.mesh.append(shape::tessellate(s.geometry, segments), scene.object->world_T_object * s.pose);
    } else {
      it.mesh.append(model.mesh_object().mesh, scene.object->world_T_object);
    }
    it.highlight = marked(scene.object->name);
    items.push_back(std::move(it));
  }
  return items;
}

namespace {

// A scene with something far away (a pose in mm read as m, say) would give a drawing of millions of
// pixels and a file of gigabytes: refused beyond kMaxSvgPixels a side, naming the farthest item.
void check_drawing_size(double width, double height, const std::vector<RenderItem>& items,
                        const Eigen::AlignedBox3d& bounds, double ppm) {
  if (width <= kMaxSvgPixels && height <= kMaxSvgPixels) return;
  const RenderItem* far = &items.front();
  double far_d = -1.0;
  for (const auto& it : items) {
    const Eigen::AlignedBox3d b = it.mesh.bounds();
    const double d = std::max(b.min().cwiseAbs().maxCoeff(), b.max().cwiseAbs().maxCoeff());
    if (d > far_d) far = &it, far_d = d;
  }
  const auto px = [](double v) {
    std::ostringstream p;
    if (v < 1e12) p << std::fixed << std::setprecision(0);
    else p << std::setprecision(3);
    p << v;
    return p.str();
  };
  std::ostringstream os;
  os.precision(4);
  os << "the drawing would be " << px(width) << " x " << px(height) << " px (at most " << px(kMaxSvgPixels)
     << " a side): the scene spans " << bounds.sizes().maxCoeff() << " m, its farthest part '" << far->name
     << "' reaching " << far_d << " m from the world origin - a pose or size in the wrong units? (" << ppm
     << " px per metre; garrt-scene --scale sets it)";
  throw InvalidArgument(os.str());
}

}  // namespace

void write_svg(std::ostream& os, const std::vector<RenderItem>& items, const SvgOptions& options) {
  check_arg(!items.empty(), "garrt::scene::write_svg", "nothing to draw");
  check_arg(std::isfinite(options.pixels_per_metre) && options.pixels_per_metre > 0.0, "garrt::scene::write_svg",
            "pixels_per_metre must be > 0");
  Eigen::AlignedBox3d bounds;
  for (const auto& it : items) bounds.extend(it.mesh.bounds());
  bounds.min().array() -= 0.06;
  bounds.max().array() += 0.06;
  bounds.min().z() = std::min(bounds.min().z(), -0.03);
  const double ppm = options.pixels_per_metre;

  const double margin = 34, gap = 30, header = options.subtitle.empty() ? 34 : 50;
  Panel side{{"side (x-z), seen from -y", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY()}};
  Panel front{{"front (y-z), seen from +x", Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()}};
  Panel top{{"top (x-y), seen from +z", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}};
  // Oblique view from the front right (+y), above: the one that reads as 3-D.
  const Eigen::Vector3d toward = Eigen::Vector3d(1.0, 0.9, 0.8).normalized();
  const Eigen::Vector3d right = (-toward).cross(Eigen::Vector3d::UnitZ()).normalized();
  Panel oblique{{"oblique, seen from +x +y +z", right, right.cross(-toward), toward}};
  oblique.grid = false;
  side.fit(bounds, ppm);
  front.fit(bounds, ppm);
  top.fit(bounds, ppm);
  oblique.fit(items, 0.05, ppm);
  side.x0 = margin;
  side.y0 = header;
  front.x0 = side.x0 + side.width + gap;
  front.y0 = header;
  top.x0 = margin;
  top.y0 = side.y0 + side.height + gap;
  oblique.x0 = front.x0;
  oblique.y0 = top.y0;
  const double legend_y = std::max(top.y0 + top.height, oblique.y0 + oblique.height) + 30;
  const double width = std::max(front.x0 + front.width, oblique.x0 + oblique.width) + margin * 0.5;
  const double height = legend_y + 14;
  check_drawing_size(width, height, items, bounds, ppm);

  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fmt(width) << "\" height=\"" << fmt(height)
     << "\" viewBox=\"0 0 " << fmt(width) << ' ' << fmt(height) << "\" stroke-width=\"0.9\" stroke-linejoin=\"round\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (!options.title.empty()) {
    os << "<text x=\"" << fmt(margin) << "\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\" font-weight=\"bold\">"
       << markup_escaped(options.title) << "</text>\n";
  }
  if (!options.subtitle.empty()) {
    os << "<text x=\"" << fmt(margin) << "\" y=\"37\" font-family=\"sans-serif\" font-size=\"11\" fill=\"#444\">"
       << markup_escaped(options.subtitle) << "</text>\n";
  }
  for (const Panel* p : {&side, &front, &top, &oblique}) {
    draw_panel(os, *p, items, ppm, options.labels && p == &top, options.polylines);
  }
  // Legend: scale bar and colours.
  double x = margin;
  const double y = legend_y;
  os << "<g font-family=\"sans-serif\" font-size=\"10\" fill=\"#333\">\n"
     << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(y - 4) << "\" x2=\"" << fmt(x + 0.5 * ppm) << "\" y2=\"" << fmt(y - 4)
     << "\" stroke=\"#333\" stroke-width=\"2\"/>\n"
     << "<text x=\"" << fmt(x + 0.5 * ppm + 6) << "\" y=\"" << fmt(y) << "\">0.5 m (grid 0.25 m)</text>\n";
  x += 0.5 * ppm + 120;
  for (const auto& [colour, label] :
       {std::pair{default_colour(RenderPart::kRobot), "robot"}, std::pair{default_colour(RenderPart::kGripper), "gripper"},
        std::pair{default_colour(RenderPart::kObstacle), "obstacle"}, std::pair{default_colour(RenderPart::kObject), "object"},
        std::pair{std::string("#d62728"), "in collision"}}) {
    os << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(y - 9) << "\" width=\"12\" height=\"10\" fill=\"" << colour
       << "\" stroke=\"#555\"/>\n<text x=\"" << fmt(x + 16) << "\" y=\"" << fmt(y) << "\">" << label << "</text>\n";
    x += 30 + 6.0 * static_cast<double>(std::string(label).size());
  }
  os << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(y - 4) << "\" x2=\"" << fmt(x + 14) << "\" y2=\"" << fmt(y - 4)
     << "\" stroke=\"#1f6f66\" stroke-dasharray=\"3,2\"/>\n<text x=\"" << fmt(x + 18) << "\" y=\"" << fmt(y)
     << "\">object outline</text>\n";
  x += 110;
  for (const auto& line : options.polylines) {
    if (line.label.empty()) continue;
    os << "<line x1=\"" << fmt(x) << "\" y1=\"" << fmt(y - 4) << "\" x2=\"" << fmt(x + 14) << "\" y2=\"" << fmt(y - 4)
       << "\" stroke=\"" << line.colour << "\" stroke-width=\"1.6\"/>\n<text x=\"" << fmt(x + 18) << "\" y=\"" << fmt(y)
       << "\">" << markup_escaped(line.label) << "</text>\n";
    x += 30 + 6.0 * static_cast<double>(line.label.size());
  }
  os << "</g>\n</svg>\n";
}

void write_obj(std::ostream& os, const std::vector<RenderItem>& items) {
  os << "# GARRT scene export: world frame, metres, one group per link, obstacle and object\n";
  std::size_t base = 1;
  char buf[96];
  for (const auto& it : items) {
    std::string name = it.name;
    std::replace(name.begin(), name.end(), ' ', '_');
    os << "g " << name << '\n';
    for (const auto& v : it.mesh.vertices) {
      std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
      os << buf;
    }
    for (const auto& f : it.mesh.triangles) {
      os << "f " << base + f[0] << ' ' << base + f[1] << ' ' << base + f[2] << '\n';
    }
    base += it.mesh.vertices.size();
  }
}

}  // namespace garrt::scene
