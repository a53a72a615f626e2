// The parallel-jaw gripper: boxes, finger pads, its YAML file and its binding to a URDF model.

#include "garrt/grasp/gripper.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <variant>

#include "yaml/yaml_reader.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/robot/robot_model.hpp"

namespace garrt::grasp {

Gripper::Gripper(std::string name, const Eigen::Vector3d& palm, const Eigen::Vector3d& finger, double stroke, double tcp,
                 GripperUrdfBinding urdf)
    : name_(std::move(name)), palm_(palm), finger_(finger), stroke_(stroke), tcp_(tcp), urdf_(std::move(urdf)) {
  const char* where = "garrt::grasp::Gripper";
  check_arg(palm.allFinite() && (palm.array() > 0.0).all(), where, "palm: sizes must be finite and > 0");
  check_arg(finger.allFinite() && (finger.array() > 0.0).all(), where, "finger: sizes must be finite and > 0");
  check_positive(stroke, where, "stroke");
  check_arg(std::isfinite(tcp), where, "tcp: not finite");
}

Eigen::Isometry3d Gripper::mount_T_tcp() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation().z() = tcp_;
  return t;
}

void Gripper::check_opening(double opening, const char* where) const {
  check_arg(std::isfinite(opening) && opening >= 0.0 && opening <= stroke_ + 1e-12, where, "opening ", opening,
            " m is outside [0, ", stroke_, "]");
}

std::vector<shape::Shape> Gripper::shapes(double opening, bool in_mount_frame) const {
  check_opening(opening, "garrt::grasp::Gripper::shapes");
  const double shift = in_mount_frame ? 0.0 : -tcp_;
  std::vector<shape::Shape> out(3);
  out[0].geometry = shape::Box{palm_};
  out[0].pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * palm_.z() + shift);
  const double y = 0.5 * opening + 0.5 * finger_.y();
  const double z = palm_.z() + 0.5 * finger_.z() + shift;
  out[1].geometry = shape::Box{finger_};
  out[1].pose.translation() = Eigen::Vector3d(0.0, y, z);
  out[2].geometry = shape::Box{finger_};
  out[2].pose.translation() = Eigen::Vector3d(0.0, -y, z);
  return out;
}

FingerPad Gripper::pad(FingerSide side, double opening) const {
  check_opening(opening, "garrt::grasp::Gripper::pad");
  const double s = side == FingerSide::kLeft ? 1.0 : -1.0;
  FingerPad p;
  p.centre = Eigen::Vector3d(0.0, s * 0.5 * opening, palm_.z() + 0.5 * finger_.z() - tcp_);
  p.normal = Eigen::Vector3d(0.0, -s, 0.0);
  p.width = finger_.x();
  p.length = finger_.z();
  return p;
}

void Gripper::apply_opening(robot::RobotModel& model, double opening) const {
  check_opening(opening, "garrt::grasp::Gripper::apply_opening");
  for (const auto& name : urdf_.finger_joints) {
    const int ji = model.find_joint(name);
    check_arg(ji >= 0, "garrt::grasp::Gripper::apply_opening", "the model has no finger joint '", name, "'");
    if (!model.joints()[static_cast<std::size_t>(ji)].mimic.empty()) continue;
    model.set_passive_position(name, 0.5 * opening);
  }
}

namespace {

/// A gripper's sizes are at most this (m): a finger of 1e6 m made garrt-graspmap build a ray grid
/// until memory ran out, one of 100 m failed with "ray_spacing: too fine" naming no file.
constexpr double kMaxGripperSize = 2.0;

void check_size(const garrt::detail::YamlReader& r, const YAML::Node& node, const std::string& field, double value) {
  if (std::abs(value) > kMaxGripperSize)
    r.fail(node, field, garrt::detail::concat(value, " m: a gripper's sizes are at most ", kMaxGripperSize, " m (units are m)"));
}

Eigen::Vector3d gripper_box(const garrt::detail::YamlReader& r, const YAML::Node& root, const char* field) {
  const YAML::Node node = r.require(root, "", field);
  const Eigen::Vector3d v = r.positive3(node, field);
  for (int i = 0; i < 3; ++i) check_size(r, node[static_cast<std::size_t>(i)], std::string(field) + "[" + std::to_string(i) + "]", v[i]);
  return v;
}

}  // namespace

Gripper read_gripper(const std::filesystem::path& path) {
  const garrt::detail::YamlReader r(path.string());
  const YAML::Node root = r.load(io::read_text_file(path));
  r.check_keys(root, "", {"format", "version", "name", "units", "palm", "finger", "stroke", "tcp", "urdf"});
  r.check_format(root, "garrt-gripper");
  if (r.has(root, "units") && r.string(root["units"], "units") != "m") r.fail(root["units"], "units", "must be 'm'");
  const std::string name = r.has(root, "name") ? r.name(root["name"], "name") : std::string("gripper");
  const Eigen::Vector3d palm = gripper_box(r, root, "palm");
  const Eigen::Vector3d finger = gripper_box(r, root, "finger");
  const double stroke = r.positive(r.require(root, "", "stroke"), "stroke");
  check_size(r, root["stroke"], "stroke", stroke);
  const double tcp = r.number(r.require(root, "", "tcp"), "tcp");
  check_size(r, root["tcp"], "tcp", tcp);
  GripperUrdfBinding b;
  if (r.has(root, "urdf")) {
    const YAML::Node u = root["urdf"];
    r.check_keys(u, "urdf", {"mount_link", "palm_link", "tcp_link", "finger_joints"});
    if (r.has(u, "mount_link")) b.mount_link = r.string(u["mount_link"], "urdf.mount_link");
    if (r.has(u, "palm_link")) b.palm_link = r.string(u["palm_link"], "urdf.palm_link");
    if (r.has(u, "tcp_link")) b.tcp_link = r.string(u["tcp_link"], "urdf.tcp_link");
    if (r.has(u, "finger_joints")) {
      const YAML::Node f = u["finger_joints"];
      if (!f.IsSequence()) r.fail(f, "urdf.finger_joints", "expected a sequence of joint names");
      for (std::size_t i = 0; i < f.size(); ++i) {
        b.finger_joints.push_back(r.string(f[i], "urdf.finger_joints[" + std::to_string(i) + "]"));
      }
    }
  }
  return Gripper(name, palm, finger, stroke, tcp, b);
}

namespace {

std::optional<shape::Shape> only_box(const robot::RobotModel& model, int link) {
  const auto& c = model.links()[static_cast<std::size_t>(link)].collision;
  if (c.size() != 1 || !std::holds_alternative<shape::Box>(c[0].geometry)) return std::nullopt;
  return c[0];
}

/// The finger joints' type, limits and boxes; "" or what differs.
std::string check_finger_joints(const Gripper& g, const robot::RobotModel& model) {
  for (const auto& jn : g.urdf().finger_joints) {
    const int ji = model.find_joint(jn);
    if (ji < 0) return "no finger joint '" + jn + "'";
    const auto& j = model.joints()[static_cast<std::size_t>(ji)];
    if (j.type != robot::JointType::kPrismatic) return "finger joint '" + jn + "' is not prismatic";
    if (j.passive_index < 0) return "finger joint '" + jn + "' is on the kinematic chain";
    if (std::abs(j.upper - 0.5 * g.stroke()) > 1e-9 || std::abs(j.lower) > 1e-9) {
      return "finger joint '" + jn + "' limits are not [0, stroke/2]";
    }
    const auto finger_box = only_box(model, j.child_link);
    if (!finger_box) return "finger link of '" + jn + "' must have exactly one box collision";
    if (!std::get<shape::Box>(finger_box->geometry).size.isApprox(g.finger_size(), 1e-9)) {
      return "finger box of '" + jn + "' differs from the gripper's finger";
    }
  }
  return {};
}

/// With the model's fingers set to `opening` (mimic joints follow their source), each finger box
/// where the gripper puts it, one on each side; "" or which is not.
std::string check_fingers_at(const Gripper& g, robot::RobotModel& model, int mount, double opening) {
  g.apply_opening(model, opening);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
  const Eigen::Isometry3d base_T_mount = model.link_pose(zero, mount);
  const auto expected = g.shapes(opening, true);
  bool side_taken[2] = {false, false};
  for (const auto& jn : g.urdf().finger_joints) {
    const int link = model.joints()[static_cast<std::size_t>(model.find_joint(jn))].child_link;
    const Eigen::Isometry3d mount_T_finger = base_T_mount.inverse() * model.link_pose(zero, link) * only_box(model, link)->pose;
    const int side = mount_T_finger.translation().y() > 0.0 ? 0 : 1;
    if (!mount_T_finger.isApprox(expected[static_cast<std::size_t>(1 + side)].pose, 1e-9) || side_taken[side]) {
      std::ostringstream os;
      os << "finger box of '" << jn << "' is not where the gripper puts it at opening " << opening << " m";
      return os.str();
    }
    side_taken[side] = g.urdf().finger_joints.size() == 2;
  }
  return {};
}

}  // namespace

std::string compare_with_model(const Gripper& g, const robot::RobotModel& model) {
  const auto& b = g.urdf();
  const int mount = model.find_link(b.mount_link), palm = model.find_link(b.palm_link), tcp = model.find_link(b.tcp_link);
  if (mount < 0) return "no mount link '" + b.mount_link + "'";
  if (palm < 0) return "no palm link '" + b.palm_link + "'";
  if (tcp < 0) return "no tcp link '" + b.tcp_link + "'";
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
  const Eigen::Isometry3d mount_pose = model.link_pose(zero, mount);
  const Eigen::Isometry3d mount_T_tcp = mount_pose.inverse() * model.link_pose(zero, tcp);
  if (!mount_T_tcp.isApprox(g.mount_T_tcp(), 1e-9)) return "the tcp link is not at the gripper's tcp offset from the mount link";
  const auto palm_box = only_box(model, palm);
  if (!palm_box) return "palm link '" + b.palm_link + "' must have exactly one box collision";
  const Eigen::Isometry3d mount_T_palm = mount_pose.inverse() * model.link_pose(zero, palm) * palm_box->pose;
  if (!std::get<shape::Box>(palm_box->geometry).size.isApprox(g.palm_size(), 1e-9) ||
      !mount_T_palm.isApprox(g.shapes(0.0, true)[0].pose, 1e-9)) {
    return "palm box differs from the gripper's palm";
  }
  std::string why = check_finger_joints(g, model);
  // The fingers closed, half open and fully open: a mimic joint's multiplier or offset shows only
  // when the fingers move.
  robot::RobotModel moved = model;
  for (const double opening : {0.0, 0.5 * g.stroke(), g.stroke()}) {
    if (why.empty()) why = check_fingers_at(g, moved, mount, opening);
  }
  return why;
}

}  // namespace garrt::grasp
