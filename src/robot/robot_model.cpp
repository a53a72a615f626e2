// RobotModel: URDF loading with urdfdom (TinyXML for line numbers) and forward kinematics.

#include "garrt/robot/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <tuple>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "urdf_mesh.hpp"

namespace garrt::robot {

namespace {

/// The largest |limit| of a revolute joint: 100 turns. Far beyond any real joint (multi-turn wrists
/// have a few turns), and small enough that q + 2πn stays exact to ~1e-13 rad in IK and the
/// planner's joint box keeps a sensible extent (at ±1e15 IK solutions were 0.1 m off).
constexpr double kMaxRevoluteLimit = 100.0 * kTwoPi;

/// Collects urdfdom's console_bridge messages while a parse runs, instead of printing them.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && error.empty()) error = text;
  }
  std::string error;
};

/// Lines of the elements of a URDF, for messages (urdfdom reports none).
struct XmlLines {
  std::map<std::string, int> link, joint;
  std::map<std::string, std::vector<int>> collision;  // per link, one per <collision>
  std::map<std::string, int> joint_limit;
  int robot = 0;
};

std::string trim_message(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s;
}

/// urdfdom formats some messages with the offending attribute text as the printf format (a '%' in
/// a number becomes a conversion), so attribute values containing '%' are refused before it sees them.
void reject_percent(const TiXmlElement* e, const std::string& source) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (std::string(a->Value()).find('%') != std::string::npos) {
        throw ParseError(detail::concat(source, ":", e->Row(), ": ", e->Value(), ".", a->Name(), ": '%' is not allowed in URDF attribute values"));
      }
    }
    reject_percent(e->FirstChildElement(), source);
  }
}

/// A xacro file (macros, `${...}` properties, `$(...)` arguments) is not a URDF: urdfdom would
/// complain about '-${pi}' as a number. It is named as such, at its first xacro element or value.
void reject_xacro(const TiXmlElement* e, const std::string& source) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    bool xacro = std::string(e->Value()).rfind("xacro:", 0) == 0;
    for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr && !xacro; a = a->Next()) {
      const std::string value = a->Value();
      xacro = value.find("${") != std::string::npos || value.find("$(") != std::string::npos;  // xmlns:xacro alone is harmless
    }
    if (xacro) {
      throw ParseError(detail::concat(source, ":", e->Row(), ": ", e->Value(),
                                      ": an unexpanded xacro file (xacro macros, ${...} and $(...) are not URDF): "
                                      "expand it first, e.g. `xacro robot.urdf.xacro > robot.urdf`"));
    }
    reject_xacro(e->FirstChildElement(), source);
  }
}

/// The largest |value| of a URDF length or angle (m or rad) that is taken as one.
constexpr double kMaxUrdfMagnitude = 1e6;

/// The numeric attributes of the elements that define the arm's kinematics and collision shapes,
/// each a list of numbers separated by spaces.
bool numeric_attribute(const std::string& tag, const std::string& attribute) {
  static const std::map<std::string, std::vector<std::string>> kNumeric = {
      {"origin", {"xyz", "rpy"}}, {"axis", {"xyz"}},     {"limit", {"lower", "upper", "effort", "velocity"}},
      {"box", {"size"}},          {"sphere", {"radius"}}, {"cylinder", {"radius", "length"}}, {"mesh", {"scale"}}};
  const auto it = kNumeric.find(tag);
  return it != kNumeric.end() && std::find(it->second.begin(), it->second.end(), attribute) != it->second.end();
}

/// Refuses a numeric attribute (numeric_attribute()) holding anything but finite numbers, with its line
/// and the joint or link it belongs to: urdfdom's own message names neither ("lower value (nan) is
/// not a valid float").
void check_numbers(const TiXmlElement* e, const std::string& owner, const std::string& source) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    std::string here = owner;
    if ((tag == "joint" || tag == "link") && e->Attribute("name") != nullptr) here = tag + " '" + e->Attribute("name") + "'";
    for (const TiXmlAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (!numeric_attribute(tag, a->Name())) continue;
      const std::string at = detail::concat(source, ":", e->Row(), ": ", here.empty() ? "" : here + ": ", "<", tag,
                                            "> ", a->Name());
      std::istringstream words(a->Value());
      std::size_t count = 0;
      for (std::string w; words >> w; ++count) {
        // from_chars: no locale (strtod would refuse "0.5" under a host's de_DE); an underflow is fine.
        const char* first = w.c_str() + (w[0] == '+' ? 1 : 0);
        const char* last = w.c_str() + w.size();
        double v = 0.0;
        const auto r = std::from_chars(first, last, v, std::chars_format::general);
        const bool underflow = r.ec == std::errc::result_out_of_range && !std::isinf(std::strtod(first, nullptr));
        if (!(first != last && r.ptr == last && (r.ec == std::errc() || underflow) && std::isfinite(v))) {
          throw ParseError(at + ": not a finite number: '" + w + "'");
        }
        // A length or angle beyond 10⁶ (m or rad) is no robot's: 1e300 surfaced as a TCP "not at the
        // gripper's offset", or as positions of inf. (A <limit>'s are read_limits' to check: an
        // effort or velocity of 1e9 may stand for "none".)
        if (tag != "limit" && std::abs(v) > kMaxUrdfMagnitude) throw ParseError(at + ": " + w + " is beyond ±1e6 (m or rad)");
      }
      const bool vector = std::string(a->Name()) == "xyz" || std::string(a->Name()) == "rpy" || tag == "box" || tag == "mesh";
      if (vector && count != 3) {
        throw ParseError(detail::concat(at, ": needs 3 numbers, got ", count, ": '", a->Value(), "'"));
      }
    }
    if (tag == "mesh" && e->Attribute("filename") == nullptr) {
      throw ParseError(detail::concat(source, ":", e->Row(), ": ", here.empty() ? "" : here + ": ", "<mesh>: no filename attribute"));
    }
    check_numbers(e->FirstChildElement(), here, source);
  }
}

/// A cycle of joints that leaves no root link (every link a child), which urdfdom reports only as
/// "No root link found": refused naming a joint of it and its links. (A cycle cut off from the root
/// passes urdfdom and is refused by RobotModel::fail_unreachable().)
void check_no_cycle(const TiXmlElement* robot, const std::string& source) {
  struct Edge {
    std::string parent, joint;
    int row;
  };
  std::map<std::string, Edge> up;  // child link -> its parent link and joint (the first one seen)
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e != nullptr; e = e->NextSiblingElement("joint")) {
    const TiXmlElement* parent = e->FirstChildElement("parent");
    const TiXmlElement* child = e->FirstChildElement("child");
    const char* name = e->Attribute("name");
    if (!parent || !child || !name || !parent->Attribute("link") || !child->Attribute("link")) continue;
    up.emplace(child->Attribute("link"), Edge{parent->Attribute("link"), name, e->Row()});
  }
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e != nullptr; e = e->NextSiblingElement("link")) {
    if (e->Attribute("name") && !up.count(e->Attribute("name"))) return;  // a root
  }
  std::set<std::string> cleared;  // links known to reach a root
  for (const auto& start : up) {
    std::vector<std::string> path{start.first};
    std::set<std::string> on_path{start.first};
    for (auto it = up.find(start.first); it != up.end() && !cleared.count(it->second.parent); it = up.find(it->second.parent)) {
      const std::string& next = it->second.parent;
      if (on_path.count(next)) {
        std::string links;
        for (auto p = std::find(path.begin(), path.end(), next); p != path.end(); ++p) links = " -> " + *p + links;
        throw ParseError(detail::concat(source, ":", it->second.row, ": joint '", it->second.joint,
                                        "': kinematic loop: links ", next, links,
                                        " form a cycle, and every link is the child of a joint: no root link"));
      }
      path.push_back(next);
      on_path.insert(next);
    }
    cleared.insert(path.begin(), path.end());
  }
}

XmlLines index_xml(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    // TinyXML gives no row for an error it meets at the end of the text (a truncated file): then the
    // last line is named, where the text stops.
    const int last_line = 1 + static_cast<int>(std::count(xml.begin(), xml.end(), '\n')) - (!xml.empty() && xml.back() == '\n');
    const int row = doc.ErrorRow() > 0 ? doc.ErrorRow() : std::max(last_line, 1);
    throw ParseError(detail::concat(source, ":", row, ": XML: ", trim_message(doc.ErrorDesc()),
                                    doc.ErrorRow() > 0 ? "" : " (at the end of the file)"));
  }
  XmlLines lines;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw ParseError(source + ":1: robot: no <robot> element (not a URDF file)");
  reject_xacro(robot, source);
  reject_percent(robot, source);
  check_numbers(robot->FirstChildElement(), "", source);
  check_no_cycle(robot, source);
  lines.robot = robot->Row();
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    const std::string tag = e->Value();
    if (tag == "link") {
      lines.link[name] = e->Row();
      auto& rows = lines.collision[name];
      for (const TiXmlElement* c = e->FirstChildElement("collision"); c != nullptr; c = c->NextSiblingElement("collision")) {
        rows.push_back(c->Row());
      }
    } else if (tag == "joint") {
      lines.joint[name] = e->Row();
      if (const TiXmlElement* l = e->FirstChildElement("limit")) lines.joint_limit[name] = l->Row();
    }
  }
  return lines;
}

/// "<source>:<line>" for the first element that urdfdom's message names in brackets and the file has
/// ("child link [l] of joint [j] not found": j's line, l being the missing one).
std::string locate_message(const std::string& message, const XmlLines& lines, const std::string& source) {
  for (std::size_t open = message.find('['); open != std::string::npos; open = message.find('[', open + 1)) {
    const auto close = message.find(']', open);
    if (close == std::string::npos) break;
    const std::string name = message.substr(open + 1, close - open - 1);
    for (const auto* table : {&lines.joint, &lines.link}) {
      const auto it = table->find(name);
      if (it != table->end()) return detail::concat(source, ":", it->second);
    }
  }
  return detail::concat(source, ":", lines.robot);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

bool finite(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// The joint's position limits and speed from its <limit> (continuous: ±π, the planning limits);
/// `at` and `at_limit` prefix messages ("<file>:<line>: joint 'j'").
void read_limits(const urdf::Joint& uj, const std::string& at, const std::string& at_limit, Joint& j) {
  if (j.type == JointType::kContinuous) {
    j.lower = -kPi;
    j.upper = kPi;
  } else if (j.type != JointType::kFixed) {
    if (!uj.limits) throw ParseError(at + ": limit: missing <limit lower upper>");
    j.lower = uj.limits->lower;
    j.upper = uj.limits->upper;
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower <= j.upper)) {
      throw ParseError(detail::concat(at_limit, ": limit: need finite lower <= upper, got lower ", j.lower, ", upper ", j.upper));
    }
    if (j.type == JointType::kRevolute && std::max(-j.lower, j.upper) > kMaxRevoluteLimit) {
      std::ostringstream os;
      os.precision(6);
      os << at_limit << ": limit: lower " << j.lower << ", upper " << j.upper << ": beyond the ±" << kMaxRevoluteLimit
         << " rad (100 turns) a revolute joint may have";
      throw ParseError(os.str());
    }
  }
  if (uj.limits) {
    j.max_velocity = uj.limits->velocity;
    if (!std::isfinite(j.max_velocity) || j.max_velocity < 0.0) throw ParseError(at_limit + ": limit: velocity must be >= 0");
  }
}

}  // namespace

/// A joint of the chain whose limits are equal is locked — URDF's default for a <limit> without
/// lower and upper is 0 and 0 — and every pose off its slice of the workspace was "unreachable" in
/// the planner, with the joint unnamed. Joints off the chain (sensors, Gazebo's lumping trick) and
/// mimic joints are left alone.
namespace {
void reject_locked_chain_joints(const RobotModel& m, const XmlLines& lines, const std::string& source) {
  for (std::size_t i = 0; i < m.dof(); ++i) {
    const Joint& j = m.active_joint(i);
    if (j.lower != j.upper || !j.mimic.empty()) continue;
    const auto at = lines.joint_limit.find(j.name);
    const int line = at != lines.joint_limit.end() ? at->second : 0;
    throw ParseError(detail::concat(source, ":", line, ": joint '", j.name, "': limit: lower = upper = ", j.lower,
                                    " locks this joint of the chain (a <limit> without lower and upper gives 0 and 0): "
                                    "give its range, or make the joint fixed",
                                    j.type == JointType::kRevolute ? " or continuous" : ""));
  }
}
/// The links' mesh files, each read once (per scale), and the list of the files found.
class MeshCache {
 public:
  explicit MeshCache(const RobotModelOptions& o) : options_(o) {}

  /// The mesh of a URDF <mesh>; `at` ("robot.urdf:12: link 'l': collision") prefixes every message.
  shape::TriangleMesh get(const urdf::Mesh& m, const std::string& at) {
    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
    if (!scale.allFinite() || scale.cwiseAbs().minCoeff() < 1e-9 || scale.cwiseAbs().maxCoeff() > 1e6) {
      throw ParseError(at + ": mesh: scale: each factor finite, non-zero and at most 1e6 in magnitude");
    }
    const internal::MeshLocation where = internal::locate_urdf_mesh(m.filename, options_.base_directory, options_.package_dirs);
    if (!where.problem.empty()) throw ParseError(at + ": mesh: filename '" + m.filename + "': " + where.problem);
    const Key key{where.path.lexically_normal().string(), scale.x(), scale.y(), scale.z()};
    if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    try {
      shape::TriangleMesh mesh = internal::read_urdf_mesh(where.path, scale);
      if (std::find(files.begin(), files.end(), where.path) == files.end()) files.push_back(where.path);
      return meshes_.emplace(key, std::move(mesh)).first->second;
    } catch (const std::runtime_error& e) {  // ParseError, IoError
      throw ParseError(at + ": mesh: " + e.what());
    }
  }

  std::vector<std::filesystem::path> files;

 private:
  using Key = std::tuple<std::string, double, double, double>;  // the file and the exact scale
  const RobotModelOptions& options_;
  std::map<Key, shape::TriangleMesh> meshes_;
};

}  // namespace

RobotModel RobotModel::load(const std::filesystem::path& urdf, const RobotModelOptions& options) {
  RobotModelOptions o = options;
  if (o.base_directory.empty()) o.base_directory = urdf.parent_path().empty() ? std::filesystem::path(".") : urdf.parent_path();
  return parse(io::read_text_file(urdf), urdf.string(), o);
}

RobotModel RobotModel::parse(std::string_view urdf_xml, const std::string& source, const RobotModelOptions& options) {
  const std::string xml(urdf_xml);
  const XmlLines lines = index_xml(xml, source);

  urdf::ModelInterfaceSharedPtr parsed;
  {
    // console_bridge's handler is process-global: serialise the swap.
    static std::mutex mutex;
    const std::lock_guard<std::mutex> lock(mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      console_bridge::restorePreviousOutputHandler();
      const std::string why = trim_message(e.what());
      throw ParseError(locate_message(why, lines, source) + ": URDF: " + why);
    }
    console_bridge::restorePreviousOutputHandler();
    // urdfdom returns a model after some errors (a <collision> it cannot parse is dropped): any
    // logged error rejects the file.
    if (!parsed || !handler.error.empty()) {
      const std::string why = handler.error.empty() ? std::string("urdfdom rejected the file") : trim_message(handler.error);
      throw ParseError(locate_message(why, lines, source) + ": URDF: " + why);
    }
  }

  RobotModel m;
  m.name_ = parsed->getName();
  m.source_ = source;
  auto link_line = [&](const std::string& n) {
    const auto it = lines.link.find(n);
    return it == lines.link.end() ? 0 : it->second;
  };
  auto joint_line = [&](const std::string& n) {
    const auto it = lines.joint.find(n);
    return it == lines.joint.end() ? 0 : it->second;
  };
  auto fail_at = [&](int line, const std::string& what) -> void {
    throw ParseError(detail::concat(source, ":", line, ": ", what));
  };

  // Links in a stable order (the order of the file), then joints.
  MeshCache meshes(options);
  std::vector<std::pair<int, std::string>> link_order;
  for (const auto& [name, link] : parsed->links_) link_order.emplace_back(link_line(name), name);
  std::sort(link_order.begin(), link_order.end());
  std::map<std::string, int> link_index;
  for (const auto& [line, name] : link_order) {
    const urdf::LinkConstSharedPtr ul = parsed->getLink(name);
    Link l;
    l.name = name;
    l.line = line;
    const auto rows_it = lines.collision.find(name);
    std::size_t k = 0;
    for (const auto& c : ul->collision_array) {
      const int row = (rows_it != lines.collision.end() && k < rows_it->second.size()) ? rows_it->second[k] : line;
      ++k;
      if (!c || !c->geometry) fail_at(row, "link '" + name + "': collision: missing <geometry>");
      if (!finite(c->origin)) fail_at(row, "link '" + name + "': collision: origin: not finite");
      shape::Shape shape;
      shape.pose = to_isometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          shape.geometry = shape::Box{Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.geometry = shape::Cylinder{cy.radius, cy.length};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
          shape.geometry = shape::Sphere{s.radius};
          break;
        }
        case urdf::Geometry::MESH:
          shape.geometry = meshes.get(static_cast<const urdf::Mesh&>(*c->geometry),
                                      detail::concat(source, ":", row, ": link '", name, "': collision"));
          break;
        default: fail_at(row, "link '" + name + "': collision: geometry: not a box, cylinder, sphere or mesh");
      }
      const std::string why = shape::validate(shape.geometry);
      if (!why.empty()) fail_at(row, "link '" + name + "': collision: geometry: " + why);
      l.collision.push_back(std::move(shape));
    }
    link_index[name] = static_cast<int>(m.links_.size());
    m.links_.push_back(std::move(l));
  }

  std::vector<std::pair<int, std::string>> joint_order;
  for (const auto& [name, joint] : parsed->joints_) joint_order.emplace_back(joint_line(name), name);
  std::sort(joint_order.begin(), joint_order.end());
  for (const auto& [line, name] : joint_order) {
    const urdf::JointConstSharedPtr uj = parsed->getJoint(name);
    Joint j;
    j.name = name;
    j.line = line;
    const std::string what = "joint '" + name + "'";
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
      default: fail_at(line, what + ": type: only revolute, continuous, prismatic and fixed joints are supported");
    }
    j.parent_link = link_index.at(uj->parent_link_name);
    j.child_link = link_index.at(uj->child_link_name);
    if (!finite(uj->parent_to_joint_origin_transform)) fail_at(line, what + ": origin: not finite");
    j.origin = to_isometry(uj->parent_to_joint_origin_transform);
    if (j.is_moving()) {
      const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-12) fail_at(line, what + ": axis: must be a non-zero vector");
      j.axis = axis.normalized();
    }
    const auto limit_it = lines.joint_limit.find(name);
    const int limit_line = limit_it == lines.joint_limit.end() ? line : limit_it->second;
    read_limits(*uj, detail::concat(source, ":", line, ": ", what), detail::concat(source, ":", limit_line, ": ", what), j);
    if (uj->mimic) {
      j.mimic = uj->mimic->joint_name;
      j.mimic_multiplier = uj->mimic->multiplier;
      j.mimic_offset = uj->mimic->offset;
    }
    Link& child = m.links_[static_cast<std::size_t>(j.child_link)];
    if (child.parent_joint >= 0) {
      fail_at(line, what + ": child: link '" + child.name + "' is already the child of joint '" +
                        m.joints_[static_cast<std::size_t>(child.parent_joint)].name +
                        "' (a kinematic loop or a second parent; a URDF must be a tree)");
    }
    child.parent_joint = static_cast<int>(m.joints_.size());
    m.joints_.push_back(std::move(j));
  }
  const auto root_it = link_index.find(parsed->getRoot()->name);
  m.root_ = root_it->second;
  m.finalize(options);
  reject_locked_chain_joints(m, lines, source);
  m.mesh_files_ = std::move(meshes.files);
  return m;
}

void RobotModel::fail_unreachable() const {
  // urdfdom found one root, so the links it cannot reach hang in a cycle of parent links.
  std::vector<bool> reached(links_.size(), false);
  for (const int l : order_) reached[static_cast<std::size_t>(l)] = true;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (reached[i]) continue;
    std::string cycle = links_[i].name;
    int line = links_[i].line;
    std::vector<bool> seen(links_.size(), false);
    for (int l = static_cast<int>(i); l >= 0 && !seen[static_cast<std::size_t>(l)];) {
      seen[static_cast<std::size_t>(l)] = true;
      const int ji = links_[static_cast<std::size_t>(l)].parent_joint;
      if (ji < 0) break;
      const Joint& j = joints_[static_cast<std::size_t>(ji)];
      line = j.line;
      l = j.parent_link;
      cycle = links_[static_cast<std::size_t>(l)].name + " -> " + cycle;
    }
    throw ParseError(detail::concat(source_, ":", line, ": kinematic loop: links ", cycle,
                                    " form a cycle not connected to the root link '",
                                    links_[static_cast<std::size_t>(root_)].name, "' (a URDF must be a tree)"));
  }
  throw ParseError(source_ + ": links not connected to the root link (a URDF must be a tree)");
}

void RobotModel::finalize(const RobotModelOptions& options) {
  auto fail = [&](int line, const std::string& what) { throw ParseError(detail::concat(source_, ":", line, ": ", what)); };

  // Topological order from the root.
  std::vector<std::vector<int>> children(links_.size());
  for (const auto& j : joints_) children[static_cast<std::size_t>(j.parent_link)].push_back(j.child_link);
  order_.clear();
  std::vector<int> stack{root_};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    order_.push_back(l);
    const auto& c = children[static_cast<std::size_t>(l)];
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  if (order_.size() != links_.size()) fail_unreachable();

  // Tip.
  std::string tip = options.tip;
  if (tip.empty()) {
    if (find_link("tcp") >= 0) {
      tip = "tcp";
    } else if (find_link("tool0") >= 0) {
      tip = "tool0";
    } else {
      std::vector<std::string> leaves;
      for (std::size_t i = 0; i < links_.size(); ++i) {
        if (children[i].empty()) leaves.push_back(links_[i].name);
      }
      if (leaves.size() != 1) {
        fail(0, "tip: no link named 'tcp' or 'tool0' and " + std::to_string(leaves.size()) +
                    " leaf links (" + join(leaves) + "): name the tip link");
      }
      tip = leaves.front();
    }
  }
  tip_ = find_link(tip);
  if (tip_ < 0) {
    std::vector<std::string> names;
    for (const auto& l : links_) names.push_back(l.name);
    fail(0, "tip: unknown link '" + tip + "' (links: " + join(names) + ")");
  }

  // Active joints: non-fixed joints on the root → tip path, root first.
  active_.clear();
  for (int l = tip_; links_[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const int ji = links_[static_cast<std::size_t>(l)].parent_joint;
    if (joints_[static_cast<std::size_t>(ji)].is_moving()) active_.push_back(ji);
    l = joints_[static_cast<std::size_t>(ji)].parent_link;
  }
  std::reverse(active_.begin(), active_.end());
  for (std::size_t i = 0; i < active_.size(); ++i) {
    Joint& j = joints_[static_cast<std::size_t>(active_[i])];
    if (!j.mimic.empty()) fail(j.line, "joint '" + j.name + "': mimic: a joint on the kinematic chain cannot mimic another");
    j.active_index = static_cast<int>(i);
  }
  // Passive joints: every other moving joint, at 0 clamped into its limits.
  passive_joints_.clear();
  passive_values_.clear();
  for (std::size_t ji = 0; ji < joints_.size(); ++ji) {
    Joint& j = joints_[ji];
    if (!j.is_moving() || j.active_index >= 0) continue;
    j.passive_index = static_cast<int>(passive_joints_.size());
    passive_joints_.push_back(static_cast<int>(ji));
    passive_values_.push_back(std::clamp(0.0, j.lower, j.upper));
  }
  for (const int ji : passive_joints_) {
    const Joint& j = joints_[static_cast<std::size_t>(ji)];
    if (j.mimic.empty()) continue;
    const int src = find_joint(j.mimic);
    if (src < 0) fail(j.line, "joint '" + j.name + "': mimic: unknown joint '" + j.mimic + "'");
    const Joint& s = joints_[static_cast<std::size_t>(src)];
    if (s.passive_index < 0 || !s.mimic.empty()) {
      fail(j.line, "joint '" + j.name + "': mimic: '" + j.mimic + "' must be a passive joint that mimics no other");
    }
    joints_[static_cast<std::size_t>(ji)].mimic_index = src;
  }
}

std::vector<std::string> RobotModel::active_joint_names() const {
  std::vector<std::string> out;
  for (const int ji : active_) out.push_back(joints_[static_cast<std::size_t>(ji)].name);
  return out;
}

int RobotModel::find_link(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::find_joint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::link_index(std::string_view name) const {
  const int i = find_link(name);
  if (i < 0) {
    std::vector<std::string> names;
    for (const auto& l : links_) names.push_back(l.name);
    throw InvalidArgument("unknown link '" + std::string(name) + "' (links: " + join(names) + ")");
  }
  return i;
}

bool RobotModel::is_ancestor(int ancestor, int link) const {
  for (int l = link; l >= 0;) {
    if (l == ancestor) return true;
    const int ji = links_[static_cast<std::size_t>(l)].parent_joint;
    if (ji < 0) break;
    l = joints_[static_cast<std::size_t>(ji)].parent_link;
  }
  return false;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(dof()));
  for (std::size_t i = 0; i < dof(); ++i) v[static_cast<Eigen::Index>(i)] = active_joint(i).lower;
  return v;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(dof()));
  for (std::size_t i = 0; i < dof(); ++i) v[static_cast<Eigen::Index>(i)] = active_joint(i).upper;
  return v;
}

int RobotModel::first_violated_limit(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance) const {
  if (static_cast<std::size_t>(q.size()) != dof()) return 0;
  for (std::size_t i = 0; i < dof(); ++i) {
    const Joint& j = active_joint(i);
    const double v = q[static_cast<Eigen::Index>(i)];
    if (!std::isfinite(v)) return static_cast<int>(i);
    // Continuous joints are checked against their planning limits, the stored ±π.
    if (v < j.lower - tolerance || v > j.upper + tolerance) return static_cast<int>(i);
  }
  return -1;
}

bool RobotModel::within_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance) const {
  return static_cast<std::size_t>(q.size()) == dof() && first_violated_limit(q, tolerance) < 0;
}

void RobotModel::set_passive_position(std::string_view joint, double value) {
  const int ji = find_joint(joint);
  check_arg(ji >= 0, "garrt::robot::RobotModel::set_passive_position", "unknown joint '", joint, "'");
  const Joint& j = joints_[static_cast<std::size_t>(ji)];
  check_arg(j.passive_index >= 0, "garrt::robot::RobotModel::set_passive_position", "joint '", joint,
            "' is not passive (it is fixed or on the kinematic chain)");
  check_arg(j.mimic.empty(), "garrt::robot::RobotModel::set_passive_position", "joint '", joint, "' mimics '", j.mimic,
            "'; set that joint instead");
  check_arg(std::isfinite(value) && value >= j.lower - 1e-12 && value <= j.upper + 1e-12,
            "garrt::robot::RobotModel::set_passive_position", "joint '", joint, "': ", value, " is outside [", j.lower,
            ", ", j.upper, "]");
  passive_values_[static_cast<std::size_t>(j.passive_index)] = std::clamp(value, j.lower, j.upper);
}

double RobotModel::passive_position(std::string_view joint) const {
  const int ji = find_joint(joint);
  check_arg(ji >= 0, "garrt::robot::RobotModel::passive_position", "unknown joint '", joint, "'");
  const Joint& j = joints_[static_cast<std::size_t>(ji)];
  check_arg(j.passive_index >= 0, "garrt::robot::RobotModel::passive_position", "joint '", joint, "' is not passive");
  return joint_value(j, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof())));
}

void RobotModel::set_passive_to_lower_limits() {
  for (std::size_t k = 0; k < passive_joints_.size(); ++k) {
    passive_values_[k] = joints_[static_cast<std::size_t>(passive_joints_[k])].lower;
  }
}

double RobotModel::joint_value(const Joint& j, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (j.active_index >= 0) return q[j.active_index];
  if (j.passive_index < 0) return 0.0;
  if (j.mimic.empty()) return passive_values_[static_cast<std::size_t>(j.passive_index)];
  const Joint& s = joints_[static_cast<std::size_t>(j.mimic_index)];
  return j.mimic_multiplier * passive_values_[static_cast<std::size_t>(s.passive_index)] + j.mimic_offset;
}

Eigen::Isometry3d RobotModel::joint_motion(const Joint& j, double value) const {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (j.is_revolute()) {
    m.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  } else if (j.type == JointType::kPrismatic) {
    m.translation() = value * j.axis;
  }
  return m;
}

namespace {

// m ← m · R(angle about `axis`) when the axis is ±x, ±y or ±z (the usual URDF axes), with the
// entries of R as Eigen::AngleAxis::toRotationMatrix() computes them, but skipping the products
// with its zero entries; false (m unchanged) for any other axis.
bool rotate_about_unit_axis(const Eigen::Vector3d& axis, double angle, Eigen::Ref<Eigen::Matrix3d> m) {
  int k = -1;
  for (int i = 0; i < 3; ++i) {
    if (axis[i] == 1.0 || axis[i] == -1.0) {
      if (k >= 0) return false;
      k = i;
    } else if (axis[i] != 0.0) {
      return false;
    }
  }
  if (k < 0) return false;
  const double s = std::sin(angle) * axis[k], c = std::cos(angle);
  const double d = (1.0 - c) * axis[k] * axis[k] + c;  // the diagonal entry on the axis
  const int a = (k + 1) % 3, b = (k + 2) % 3;          // R(a,a) = R(b,b) = c, R(b,a) = s, R(a,b) = −s
  const Eigen::Vector3d ca = m.col(a), cb = m.col(b);
  m.col(a) = ca * c + cb * s;
  m.col(b) = cb * c - ca * s;
  m.col(k) *= d;
  return true;
}

}  // namespace

void apply_joint_motion(const Joint& j, double value, Eigen::Isometry3d& t) {
  if (j.is_revolute()) {
    if (!rotate_about_unit_axis(j.axis, value, t.linear())) t.linear() = t.linear() * Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  } else if (j.type == JointType::kPrismatic) {
    t.translation() += t.linear() * (value * j.axis);
  }
}

void RobotModel::forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    std::vector<Eigen::Isometry3d>& base_T_link) const {
  GARRT_ASSERT(static_cast<std::size_t>(q.size()) == dof());
  if (base_T_link.size() != links_.size()) base_T_link.resize(links_.size());
  for (const int l : order_) {
    const int ji = links_[static_cast<std::size_t>(l)].parent_joint;
    if (ji < 0) {
      base_T_link[static_cast<std::size_t>(l)].setIdentity();
      continue;
    }
    const Joint& j = joints_[static_cast<std::size_t>(ji)];
    const Eigen::Isometry3d& parent = base_T_link[static_cast<std::size_t>(j.parent_link)];
    if (j.is_moving()) {
      Eigen::Isometry3d& t = base_T_link[static_cast<std::size_t>(l)];
      t = parent * j.origin;
      apply_joint_motion(j, joint_value(j, q), t);
    } else {
      base_T_link[static_cast<std::size_t>(l)] = parent * j.origin;
    }
  }
}

Eigen::Isometry3d RobotModel::link_pose(const Eigen::Ref<const Eigen::VectorXd>& q, int link) const {
  check_arg(static_cast<std::size_t>(q.size()) == dof(), "garrt::robot::RobotModel::link_pose", "q has ", q.size(),
            " entries, the model has ", dof(), " active joints");
  check_arg(link >= 0 && static_cast<std::size_t>(link) < links_.size(), "garrt::robot::RobotModel::link_pose",
            "link index ", link, " out of range");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int l = link; links_[static_cast<std::size_t>(l)].parent_joint >= 0;) {
    const Joint& j = joints_[static_cast<std::size_t>(links_[static_cast<std::size_t>(l)].parent_joint)];
    t = (j.is_moving() ? j.origin * joint_motion(j, joint_value(j, q)) : j.origin) * t;
    l = j.parent_link;
  }
  return t;
}

void RobotModel::joint_frames(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& base_T_joint,
                              std::vector<Eigen::Vector3d>& base_axis) const {
  std::vector<Eigen::Isometry3d> poses;
  forward_kinematics(q, poses);
  base_T_joint.resize(dof());
  base_axis.resize(dof());
  for (std::size_t i = 0; i < dof(); ++i) {
    const Joint& j = active_joint(i);
    // The joint frame is origin-placed in the parent link; the axis does not move with the joint.
    base_T_joint[i] = poses[static_cast<std::size_t>(j.parent_link)] * j.origin;
    base_axis[i] = base_T_joint[i].linear() * j.axis;
  }
}

Eigen::MatrixXd RobotModel::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int link) const {
  check_arg(link >= 0 && static_cast<std::size_t>(link) < links_.size(), "garrt::robot::RobotModel::jacobian",
            "link index ", link, " out of range");
  std::vector<Eigen::Isometry3d> frames;
  std::vector<Eigen::Vector3d> axes;
  joint_frames(q, frames, axes);
  const Eigen::Vector3d p = link_pose(q, link).translation();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(dof()));
  for (std::size_t i = 0; i < dof(); ++i) {
    const Joint& j = active_joint(i);
    if (!is_ancestor(j.child_link, link)) continue;
    const auto c = static_cast<Eigen::Index>(i);
    if (j.is_revolute()) {
      jac.block<3, 1>(0, c) = axes[i].cross(p - frames[i].translation());
      jac.block<3, 1>(3, c) = axes[i];
    } else {
      jac.block<3, 1>(0, c) = axes[i];
    }
  }
  return jac;
}

Eigen::VectorXd from_file_units(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& values) {
  check_arg(static_cast<std::size_t>(values.size()) == model.dof(), "garrt::robot::from_file_units", "got ",
            values.size(), " values, the model has ", model.dof(), " active joints");
  Eigen::VectorXd q = values;
  for (std::size_t i = 0; i < model.dof(); ++i) {
    if (model.active_joint(i).is_revolute()) q[static_cast<Eigen::Index>(i)] *= kPi / 180.0;
  }
  return q;
}

Eigen::VectorXd to_file_units(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  check_arg(static_cast<std::size_t>(q.size()) == model.dof(), "garrt::robot::to_file_units", "got ", q.size(),
            " values, the model has ", model.dof(), " active joints");
  Eigen::VectorXd v = q;
  for (std::size_t i = 0; i < model.dof(); ++i) {
    if (model.active_joint(i).is_revolute()) v[static_cast<Eigen::Index>(i)] *= 180.0 / kPi;
  }
  return v;
}

std::string why_not_six_revolute(const RobotModel& model) {
  std::string names;
  bool all_revolute = true;
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Joint& j = model.active_joint(i);
    names += (names.empty() ? "" : ", ") + j.name + (j.type == JointType::kPrismatic ? " (prismatic)" : "");
    all_revolute = all_revolute && j.is_revolute();
  }
  if (model.dof() == 6 && all_revolute) return "";
  const std::string chain = model.links()[static_cast<std::size_t>(model.root_link())].name + " -> " + model.tip_name();
  if (model.dof() != 6) {
    return detail::concat("the chain ", chain, " has ", model.dof(), " moving joints", names.empty() ? "" : " (",
                          names, names.empty() ? "" : ")", "; GARRT plans for arms with 6 revolute joints in series");
  }
  return "the chain " + chain + " has a prismatic joint (" + names + "); GARRT plans for arms with 6 revolute joints";
}

}  // namespace garrt::robot
