// Scene files: parsing, validation and the start-configuration checks.

#include "garrt/scene/scene.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/sha256.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "yaml/yaml_reader.hpp"

namespace garrt::scene {

namespace {


/// "<file>: <message>" with the file of the referenced document, under the scene's field.
[[noreturn]] void fail_referenced(const detail::YamlReader& r, const YAML::Node& at, const std::string& field,
                                  const std::exception& e) {
  r.fail(at, field, e.what());
}

std::filesystem::path resolve(const std::filesystem::path& scene, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p;
  return scene.parent_path() / p;
}

std::string joint_value_text(const robot::Joint& j, double v, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  if (j.is_revolute()) {
    os << v * (180.0 / kPi) << " deg";  // not v * 180 / π: 1.7e306 rad came out as inf deg
  } else {
    os << v << " m";
  }
  return os.str();
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// "<joint> = <value> is outside its limits [<lower>, <upper>]", with as many digits as it takes for
// the value to differ from the limit it passes (400.0000001 deg was "400 deg is outside its limits
// [-400 deg, 400 deg]").
std::string outside_limits_text(const robot::Joint& j, double v) {
  const double limit = v > j.upper ? j.upper : j.lower;
  int p = 6;
  while (p < 17 && joint_value_text(j, v, p) == joint_value_text(j, limit, p)) ++p;
  return j.name + " = " + joint_value_text(j, v, p) + " is outside its limits [" + joint_value_text(j, j.lower, p) + ", " +
         joint_value_text(j, j.upper, p) + "]";
}

// A mesh obstacle: the file's triangles (all parts) scaled by `units` and `scale`, in the obstacle's frame.
shape::TriangleMesh read_obstacle_mesh(const detail::YamlReader& r, const YAML::Node& o, const std::string& field) {
  const YAML::Node file = o["mesh"];
  shape::MeshReadOptions mo;
  mo.min_extent = 0.001;
  mo.max_extent = 50.0;
  mo.scale = r.mesh_scale(o, field, shape::length_unit_scale, mo.units, mo.factor);
  try {
    return shape::read_mesh_file(resolve(std::filesystem::path(r.source()), r.string(file, field + ".mesh")), mo).combined();
  } catch (const ParseError& e) {
    r.fail(file, field + ".mesh", e.what());
  } catch (const IoError& e) {
    r.fail(file, field + ".mesh", e.what());
  }
}

shape::Shape read_obstacle_shape(const detail::YamlReader& r, const YAML::Node& o, const std::string& field) {
  int kinds = 0;
  shape::Shape s;
  if (r.has(o, "box")) {
    ++kinds;
    s.geometry = shape::Box{r.positive3(o["box"], field + ".box")};
  }
  if (r.has(o, "cylinder")) {
    ++kinds;
    const YAML::Node c = o["cylinder"];
    r.check_keys(c, field + ".cylinder", {"radius", "length"});
    s.geometry = shape::Cylinder{r.positive(r.require(c, field + ".cylinder", "radius"), field + ".cylinder.radius"),
                          r.positive(r.require(c, field + ".cylinder", "length"), field + ".cylinder.length")};
  }
  if (r.has(o, "sphere")) {
    ++kinds;
    const YAML::Node c = o["sphere"];
    r.check_keys(c, field + ".sphere", {"radius"});
    s.geometry = shape::Sphere{r.positive(r.require(c, field + ".sphere", "radius"), field + ".sphere.radius")};
  }
  if (r.has(o, "mesh")) {
    ++kinds;
    s.geometry = read_obstacle_mesh(r, o, field);
  } else {
    for (const char* key : {"units", "scale"}) {
      if (r.has(o, key)) {
        r.fail(o[key], field + "." + key, std::string("only a mesh obstacle has ") + key +
                                              " (box, cylinder and sphere are in metres)");
      }
    }
  }
  if (kinds != 1) r.fail(o, field, "needs exactly one of box, cylinder, sphere, mesh");
  s.pose = r.has(o, "pose") ? r.pose(o["pose"], field + ".pose") : Eigen::Isometry3d::Identity();
  return s;
}

std::string pair_list(const std::vector<Contact>& contacts) {
  std::string out;
  for (std::size_t i = 0; i < contacts.size() && i < 4; ++i) {
    out += (i ? ", " : "") + contacts[i].first + " with " + contacts[i].second;
  }
  if (contacts.size() > 4) out += ", ... (" + std::to_string(contacts.size()) + " pairs)";
  return out;
}

/// The gripper's file (gripper.model): scene.gripper and scene.gripper_path.
void read_gripper_file(const detail::YamlReader& r, const YAML::Node& g, const std::filesystem::path& source, Scene& scene) {
  r.check_keys(g, "gripper", {"model", "opening"});
  const YAML::Node model = r.require(g, "gripper", "model");
  scene.gripper_path = resolve(source, r.string(model, "gripper.model"));
  try {
    scene.gripper = grasp::read_gripper(scene.gripper_path);
  } catch (const ParseError& e) {
    fail_referenced(r, model, "gripper.model", e);
  } catch (const IoError& e) {
    fail_referenced(r, model, "gripper.model", e);
  }
}

/// `robot.packages`: folders (relative to the scene file) that hold the URDF's `package://` packages.
std::vector<std::filesystem::path> read_package_dirs(const detail::YamlReader& r, const YAML::Node& list,
                                                     const std::filesystem::path& source) {
  if (!list.IsSequence()) r.fail(list, "robot.packages", "expected a sequence of folders [dir, ...]");
  std::vector<std::filesystem::path> dirs;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "robot.packages[" + std::to_string(i) + "]";
    dirs.push_back(resolve(source, r.string(list[i], field)));
    std::error_code ec;
    if (!std::filesystem::is_directory(dirs.back(), ec)) r.fail(list[i], field, dirs.back().string() + ": not a folder");
  }
  return dirs;
}

/// The robot: its chain ends at robot.tip, which must be the gripper's tcp_link (the planner puts
/// the tip on the grasp's TCP pose), and by default at that link (without a gripper: the URDF's
/// default tip, RobotModelOptions::tip).
void read_robot(const detail::YamlReader& r, const YAML::Node& root, const std::filesystem::path& source,
                const SceneLoadOptions& options, Scene& scene) {
  const YAML::Node robot = r.require(root, "", "robot");
  r.check_keys(robot, "robot", {"urdf", "base", "tip", "packages"});
  const YAML::Node urdf = r.require(robot, "robot", "urdf");
  scene.urdf_path = resolve(source, r.string(urdf, "robot.urdf"));
  const bool explicit_tip = r.has(robot, "tip");
  robot::RobotModelOptions model_options;
  if (r.has(robot, "packages")) model_options.package_dirs = read_package_dirs(r, robot["packages"], source);
  if (explicit_tip) model_options.tip = r.string(robot["tip"], "robot.tip");
  const std::string tcp = scene.gripper ? scene.gripper->urdf().tcp_link : std::string();
  if (!explicit_tip) model_options.tip = tcp;
  try {
    scene.robot = robot::RobotModel::load(scene.urdf_path, model_options);
  } catch (const ParseError& e) {
    const std::string what = e.what();
    const auto at = what.find(": tip: ");
    if (explicit_tip && at != std::string::npos) r.fail(robot["tip"], "robot.tip", what.substr(at + 7));
    if (!tcp.empty() && at != std::string::npos) {
      r.fail(root["gripper"]["model"], "gripper.model", "does not match " + scene.urdf_path.string() + ": no tcp link '" + tcp + "'");
    }
    fail_referenced(r, urdf, "robot.urdf", e);
  } catch (const IoError& e) {
    fail_referenced(r, urdf, "robot.urdf", e);
  }
  if (explicit_tip && !tcp.empty() && model_options.tip != tcp) {
    r.fail(robot["tip"], "robot.tip", "'" + model_options.tip + "' is not the gripper's tcp_link '" + tcp + "' (" +
                                          scene.gripper_path.string() + "): the planner puts the tip on the grasp's TCP; "
                                          "set robot.tip to '" + tcp + "' or leave it out");
  }
  bool geometry = false;
  for (const auto& link : scene.robot.links()) geometry = geometry || !link.collision.empty();
  if (!geometry) {  // nothing would be checked: every plan "collision free", the pictures empty
    r.fail(urdf, "robot.urdf", scene.urdf_path.string() +
                                   ": no link has <collision> geometry (a URDF with <visual> elements only?): the planner "
                                   "checks collisions with the links' <collision> boxes, cylinders, spheres and meshes");
  }
  const std::string not_an_arm = robot::why_not_six_revolute(scene.robot);
  if (options.require_arm && !not_an_arm.empty()) r.fail(urdf, "robot.urdf", scene.urdf_path.string() + ": " + not_an_arm);
  if (r.has(robot, "base")) scene.world_T_base = r.pose(robot["base"], "robot.base");
}

/// `collision.allow`: pairs of bodies whose contact is not a collision — two links, or a link and
/// an obstacle or the object (a base standing on a floor obstacle). Each name must exist; two
/// environment bodies never collide with each other, so such a pair is refused as a mistake.
std::vector<std::pair<std::string, std::string>> read_allowed_contacts(const detail::YamlReader& r, const YAML::Node& list,
                                                                       const Scene& scene) {
  if (!list.IsSequence()) r.fail(list, "collision.allow", "expected a sequence of pairs [[a, b], ...]");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "collision.allow[" + std::to_string(i) + "]";
    const YAML::Node p = list[i];
    if (!p.IsSequence() || p.size() != 2) r.fail(p, field, "expected a pair [a, b] of link, obstacle or object names");
    const std::string a = r.string(p[0], field + "[0]"), b = r.string(p[1], field + "[1]");
    bool link[2] = {false, false};
    for (int k = 0; k < 2; ++k) {
      const std::string& name = k == 0 ? a : b;
      link[k] = scene.robot.find_link(name) >= 0;
      bool env = scene.object && scene.object->name == name;
      for (const Obstacle& o : scene.obstacles) env = env || o.name == name;
      if (!link[k] && !env) {
        r.fail(p[k], field + "[" + std::to_string(k) + "]",
               "'" + name + "' is not a link of " + scene.urdf_path.filename().string() + ", an obstacle or the object");
      }
    }
    if (a == b) r.fail(p, field, "a pair of two names, got '" + a + "' twice");
    if (!link[0] && !link[1]) r.fail(p, field, "'" + a + "' and '" + b + "' are both obstacles or the object, which never collide with each other");
    pairs.emplace_back(a, b);
  }
  return pairs;
}

/// The gripper against the URDF, its opening, and the model's fingers set to it.
void bind_gripper(const detail::YamlReader& r, const YAML::Node& g, Scene& scene) {
  const std::string mismatch = grasp::compare_with_model(*scene.gripper, scene.robot);
  if (!mismatch.empty()) {
    r.fail(g["model"], "gripper.model", "does not match " + scene.urdf_path.string() + ": " + mismatch);
  }
  scene.gripper_opening = scene.gripper->stroke();
  if (r.has(g, "opening")) {
    const YAML::Node o = g["opening"];
    scene.gripper_opening = r.number(o, "gripper.opening");
    if (scene.gripper_opening < 0.0 || scene.gripper_opening > scene.gripper->stroke() + 1e-12) {
      r.fail(o, "gripper.opening", "must be in [0, " + number_text(scene.gripper->stroke()) + "] m, got " +
                                       number_text(scene.gripper_opening));
    }
  }
  scene.gripper->apply_opening(scene.robot, scene.gripper_opening);
}

}  // namespace

std::vector<shape::Shape> Scene::object_world_shapes() const {
  std::vector<shape::Shape> out;
  if (!object) return out;
  for (auto s : object->model.collision_shapes()) {
    s.pose = object->world_T_object * s.pose;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> scene_files(const Scene& scene) {
  std::vector<std::pair<std::string, std::string>> out{{"scene file", scene.source.string()},
                                                       {"robot.urdf file", scene.urdf_path.string()}};
  if (scene.gripper) out.emplace_back("gripper.model file", scene.gripper_path.string());
  if (const auto& o = scene.object) {
    out.emplace_back("object.model file", o->model_path.string());
    if (!o->model.is_mug()) out.emplace_back("mesh file of object.model", o->model.mesh_object().source.string());
    if (!o->density_path.empty()) out.emplace_back("object.density file", o->density_path.string());
    if (!o->graspmap_path.empty()) out.emplace_back("object.graspmap file", o->graspmap_path.string());
  }
  for (const auto& ob : scene.obstacles)
    if (!ob.mesh_path.empty()) out.emplace_back("mesh file of obstacle '" + ob.name + "'", ob.mesh_path.string());
  for (const auto& m : scene.robot.mesh_files()) out.emplace_back("mesh file of robot.urdf", m.string());
  return out;
}

Scene load_scene(const std::filesystem::path& path, const SceneLoadOptions& options) {
  return parse_scene(io::read_text_file(path), path, options);
}

Scene parse_scene(std::string_view yaml, const std::filesystem::path& source, const SceneLoadOptions& options) {
  const detail::YamlReader r(source.string());
  const YAML::Node root = r.load(std::string(yaml));
  r.check_keys(root, "", {"format", "version", "name", "description", "robot", "gripper", "start", "object", "obstacles",
                          "collision"});
  if (r.has(root, "format") || r.has(root, "version")) r.check_format(root, "garrt-scene");

  Scene scene;
  scene.source = source;
  scene.sha256 = io::sha256_hex(yaml);
  scene.name = r.has(root, "name") ? r.name(root["name"], "name") : source.stem().string();

  // The gripper first: its tcp_link is the default tip of the chain.
  if (r.has(root, "gripper")) read_gripper_file(r, root["gripper"], source, scene);
  read_robot(r, root, source, options, scene);
  if (scene.gripper) bind_gripper(r, root["gripper"], scene);

  // Start configuration.
  const YAML::Node start = r.require(root, "", "start");
  scene.start_line = r.line(start);
  const std::vector<double> values = r.numbers(start, "start");
  const auto& model = scene.robot;
  if (values.size() != model.dof()) {
    std::string names;
    for (const auto& n : model.active_joint_names()) names += (names.empty() ? "" : ", ") + n;
    r.fail(start, "start", garrt::detail::concat("expected ", model.dof(), " joint values (", names, "), got ", values.size()));
  }
  scene.start = robot::from_file_units(model, Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
  const int bad = model.first_violated_limit(scene.start, 1e-12);
  if (bad >= 0) {
    const auto& j = model.active_joint(static_cast<std::size_t>(bad));
    r.fail(start[static_cast<std::size_t>(bad)], "start[" + std::to_string(bad) + "]",
           outside_limits_text(j, scene.start[bad]));
  }

  // Names must be unique across links, obstacles and the object (they name pairs in messages).
  std::set<std::string> names;
  for (const auto& l : model.links()) names.insert(l.name);

  // Object.
  if (r.has(root, "object")) {
    const YAML::Node o = root["object"];
    r.check_keys(o, "object", {"name", "model", "pose", "density", "graspmap"});
    SceneObject obj;
    obj.name = r.has(o, "name") ? r.name(o["name"], "object.name") : std::string("object");
    if (!names.insert(obj.name).second) r.fail(o, "object.name", "'" + obj.name + "' is already the name of a link");
    const YAML::Node m = r.require(o, "object", "model");
    obj.model_path = resolve(source, r.string(m, "object.model"));
    try {
      obj.model = grasp::read_object(obj.model_path);
    } catch (const ParseError& e) {
      fail_referenced(r, m, "object.model", e);
    } catch (const IoError& e) {
      fail_referenced(r, m, "object.model", e);
    }
    obj.world_T_object = r.has(o, "pose") ? r.pose(o["pose"], "object.pose") : Eigen::Isometry3d::Identity();
    if (r.has(o, "density")) obj.density_path = resolve(source, r.string(o["density"], "object.density"));
    if (r.has(o, "graspmap")) obj.graspmap_path = resolve(source, r.string(o["graspmap"], "object.graspmap"));
    scene.object = std::move(obj);
  }

  // Obstacles.
  if (r.has(root, "obstacles")) {
    const YAML::Node list = root["obstacles"];
    if (!list.IsSequence()) r.fail(list, "obstacles", "expected a sequence of obstacles");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node o = list[i];
      const std::string field = "obstacles[" + std::to_string(i) + "]";
      r.check_keys(o, field, {"name", "box", "cylinder", "sphere", "mesh", "units", "scale", "pose", "colour"});
      Obstacle ob;
      ob.name = r.name(r.require(o, field, "name"), field + ".name");
      if (ob.name.empty()) r.fail(o["name"], field + ".name", "must not be empty");
      if (!names.insert(ob.name).second) {
        r.fail(o["name"], field + ".name", "'" + ob.name + "' is already used (by a link, the object or an obstacle)");
      }
      ob.shape = read_obstacle_shape(r, o, field);
      if (r.has(o, "mesh")) ob.mesh_path = resolve(source, r.string(o["mesh"], field + ".mesh"));
      if (r.has(o, "colour")) {
        ob.colour = r.string(o["colour"], field + ".colour");
        const bool hex = ob.colour.size() == 7 && ob.colour[0] == '#' &&
                         ob.colour.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
        if (!hex) r.fail(o["colour"], field + ".colour", "expected \"#rrggbb\", got '" + ob.colour + "'");
      }
      ob.line = r.line(o);
      scene.obstacles.push_back(std::move(ob));
    }
  }

  if (r.has(root, "collision")) {
    const YAML::Node c = root["collision"];
    r.check_keys(c, "collision", {"padding", "allow"});
    if (r.has(c, "padding")) {
      scene.collision.padding = r.number(c["padding"], "collision.padding");
      if (scene.collision.padding < 0.0 || scene.collision.padding > 0.5) {
        r.fail(c["padding"], "collision.padding", "must be in [0, 0.5] m");
      }
      if (scene.collision.padding > 0.0 && !scene.robot.mesh_files().empty()) {
        r.fail(c["padding"], "collision.padding", "a padding needs primitive links, and " + scene.urdf_path.string() +
                                                      " has mesh collision geometry (" +
                                                      scene.robot.mesh_files().front().filename().string() +
                                                      "): meshes cannot be grown; leave padding out");
      }
    }
    if (r.has(c, "allow")) scene.allowed_contacts = read_allowed_contacts(r, c["allow"], scene);
  }

  if (options.check_start) {
    CollisionWorld world(scene);
    const std::vector<Contact> hits = world.contacts(scene.start);
    if (!hits.empty()) r.fail_line(scene.start_line, "start", "the start configuration is in collision: " + pair_list(hits));
  }
  return scene;
}

std::string limit_violation(const robot::RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  // First: first_violated_limit() answers 0 (the first joint) for a wrong size.
  check_arg(static_cast<std::size_t>(q.size()) == model.dof(), "garrt::scene::limit_violation", "q has ", q.size(),
            " values, the robot has ", model.dof(), " active joints");
  const int bad = model.first_violated_limit(q, 1e-12);
  if (bad < 0) return {};
  const auto& j = model.active_joint(static_cast<std::size_t>(bad));
  return outside_limits_text(j, q[bad]);
}

namespace {

// Whether comma-separated `text` has an empty value ("0,0,", ",0", "0,,0", "0, ,0").
bool has_empty_value(std::string_view text) {
  if (text.find(',') == std::string_view::npos) return false;
  std::size_t begin = 0;
  for (std::size_t end = 0; end <= text.size(); ++end) {
    if (end < text.size() && text[end] != ',') continue;
    const std::string_view field = text.substr(begin, end - begin);
    if (field.find_first_not_of(" \t") == std::string_view::npos) return true;
    begin = end + 1;
  }
  return false;
}

}  // namespace

Eigen::VectorXd parse_joint_values(std::string_view text, const robot::RobotModel& model, const std::string& what) {
  check_arg(!has_empty_value(text), what.c_str(), "an empty value in '", text, "' (a comma too many?)");
  std::string s(text);
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream is(s);
  std::vector<double> v;
  std::string token;
  while (is >> token) {
    // Decimal only, as the scene file reads numbers (std::stod took "0x10" as 16); an underflow is 0.
    const char* first = token.c_str() + (token[0] == '+' ? 1 : 0);
    const char* last = token.c_str() + token.size();
    double x = 0.0;
    const auto r = std::from_chars(first, last, x, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range) x = std::strtod(first, nullptr);  // ±HUGE_VAL or ~0
    const bool signed_twice = token[0] == '+' && first != last && *first == '-';  // "+-1"
    const bool number = first != last && !signed_twice && r.ptr == last &&
                        (r.ec == std::errc() || r.ec == std::errc::result_out_of_range);
    // The joint the value is for, when there is one (a value too many is left to the count).
    const std::string joint = v.size() < model.dof() ? model.active_joint(v.size()).name + ": " : "";
    check_arg(number && std::isfinite(x), what.c_str(), joint, "not a number: '", token, "'");
    v.push_back(x);
  }
  check_arg(v.size() == model.dof(), what.c_str(), "expected ", model.dof(), " joint values, got ", v.size());
  const Eigen::VectorXd q = robot::from_file_units(model, Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  const std::string outside = limit_violation(model, q);
  if (!outside.empty()) throw InvalidArgument(what + ": " + outside);
  return q;
}

}  // namespace garrt::scene
