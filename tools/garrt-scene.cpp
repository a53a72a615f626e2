// garrt-scene — check a scene file and draw it with the robot at a configuration.

#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/io/atomic_file.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/render.hpp"
#include "garrt/scene/scene.hpp"
#include "tool_common.hpp"

namespace {

struct Options {
  std::string scene;
  std::string joints;
  std::string svg;
  std::string obj;
  double scale = 260.0;
  bool allow_collision = false;
  bool quiet = false;
};

std::string degrees_text(const garrt::robot::RobotModel& model, const Eigen::VectorXd& q) {
  const Eigen::VectorXd v = garrt::robot::to_file_units(model, q);
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i] + 0.0;
  os << ']';
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Check a scene file and draw it: three orthographic views (SVG) and/or an OBJ mesh.", "garrt-scene"};
  app.add_option("scene", opt.scene, "scene YAML (docs/scenes.md)")->required();
  app.add_option("--joints", opt.joints,
                 "configuration to draw, comma separated, degrees (metres for prismatic joints); default: the "
                 "scene's start");
  app.add_option("-o,--output", opt.svg, "SVG file to write");
  app.add_option("--obj", opt.obj, "OBJ file to write (world frame, metres)");
  app.add_option("--scale", opt.scale, "SVG pixels per metre")->check(CLI::Range(10.0, 5000.0));
  app.add_flag("--allow-collision", opt.allow_collision,
               "accept a start configuration in collision (colliding bodies are drawn red)");
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-scene data/scenes/env3.yaml -o env3.svg\n"
      "  garrt-scene data/scenes/env1.yaml --joints 0,30,10,0,-60,0 -o pose.svg --obj pose.obj\n"
      "Prints the configuration's collision status and clearance. Exit status: 0 success, 2 bad usage or\n"
      "bad input (an invalid scene, a start in collision, joint values outside the limits), 1 failure\n"
      "(e.g. the output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-scene", [&] {
    garrt::scene::SceneLoadOptions load;
    load.check_start = !opt.allow_collision;
    const auto scene = garrt::tools::read_input([&] { return garrt::scene::load_scene(opt.scene, load); });
    const Eigen::VectorXd q =
        opt.joints.empty() ? scene.start : garrt::scene::parse_joint_values(opt.joints, scene.robot, "--joints");

    garrt::scene::CollisionWorld world(scene);
    const auto contacts = world.contacts(q);
    std::vector<std::string> highlight;
    for (const auto& c : contacts) highlight.insert(highlight.end(), {c.first, c.second});
    const auto items = garrt::scene::render_items(scene, q, highlight);

    if (!opt.svg.empty()) {
      garrt::scene::SvgOptions so;
      so.pixels_per_metre = opt.scale;
      so.title = scene.name + " (" + scene.source.filename().string() + ")";
      so.subtitle = "joints (deg) " + degrees_text(scene.robot, q) +
                    (contacts.empty() ? std::string() : "  -  IN COLLISION");
      garrt::io::AtomicFile out(opt.svg);
      garrt::scene::write_svg(out.stream(), items, so);
      out.commit();
    }
    if (!opt.obj.empty()) {
      garrt::io::AtomicFile out(opt.obj);
      garrt::scene::write_obj(out.stream(), items);
      out.commit();
    }
    if (!opt.quiet) {
      std::cerr << "garrt-scene: " << scene.name << ": " << scene.robot.name() << " (" << scene.robot.dof()
                << " joints), " << scene.obstacles.size() << " obstacles" << (scene.object ? ", object " + scene.object->name : "")
                << "\n  configuration " << degrees_text(scene.robot, q) << " deg: ";
      if (contacts.empty()) {
        const auto p = world.closest(q);
        std::cerr << "collision-free, clearance " << std::fixed << std::setprecision(4) << p.distance << " m ("
                  << p.first << " - " << p.second << ")\n";
      } else {
        std::cerr << "IN COLLISION:";
        for (const auto& c : contacts) std::cerr << ' ' << c.first << '/' << c.second;
        std::cerr << '\n';
      }
    }
    return garrt::tools::kExitOk;
  });
}
