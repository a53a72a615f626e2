// garrt-scene — check a scene file and draw it with the robot at a configuration.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/robot/inverse_kinematics.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/render.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/scene/scene_file.hpp"
#include "tool_common.hpp"
#ifdef GARRT_HAVE_VIEW
#include "garrt/view/view_data.hpp"
#include "view_page.hpp"
#endif

namespace {

struct Options {
  std::string scene;
  std::string joints;
  std::string svg;
  std::string obj;
  std::string results;
  std::string html;
  int run = -1;
  double scale = 260.0;
  bool allow_collision = false;
  bool quiet = false;
};

/// Which inverse kinematics the planner uses for this arm, and for an analytic one its OPW
/// parameters (and, refined, why the arm is not exactly OPW), for a numerical one why the analytic
/// solver does not apply.
std::string ik_text(const garrt::robot::RobotModel& model) {
  const garrt::robot::InverseKinematics ik(model);
  std::ostringstream os;
  os << ik.method();
  if (ik.analytic()) {
    const auto& p = ik.opw()->parameters();
    // To the micrometre: rounding noise of a rotated frame (2.1e-17) and -0 print as 0.
    const auto um = [](double v) { return std::round(v * 1e6) / 1e6 + 0.0; };
    os << std::setprecision(6) << ": a1 " << um(p.a1) << ", a2 " << um(p.a2) << ", b " << um(p.b) << ", c1 " << um(p.c1)
       << ", c2 " << um(p.c2) << ", c3 " << um(p.c3) << ", c4 " << um(p.c4) << " m";
    if (ik.refined()) os << " (not exactly OPW: " << ik.why_refined() << ")";
  } else {
    os << ": not OPW: " << ik.why_not_analytic();
  }
  return os.str();
}

std::string degrees_text(const garrt::robot::RobotModel& model, const Eigen::VectorXd& q) {
  const Eigen::VectorXd v = garrt::robot::to_file_units(model, q);
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i] + 0.0;
  os << ']';
  return os.str();
}

std::vector<Eigen::Vector3d> tip_trace(const garrt::scene::Scene& scene, const std::vector<Eigen::VectorXd>& path) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double span = (path[i + 1] - path[i]).cwiseAbs().maxCoeff();
    const int steps = std::max(1, static_cast<int>(std::ceil(span * 180.0 / garrt::kPi)));
    for (int k = 0; k < steps; ++k) {
      const Eigen::VectorXd q = path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k) / steps);
      out.push_back(scene.world_T_base * scene.robot.tip_pose(q).translation());
    }
  }
  out.push_back(scene.world_T_base * scene.robot.tip_pose(path.back()).translation());
  return out;
}

/// The 3-D page (garrt-view's viewer): the scene at q and, with --path, every run of the results file.
void write_html_page(const Options& opt, const garrt::scene::Scene& scene, const Eigen::VectorXd& q,
                     const std::vector<std::string>& highlight) {
#ifdef GARRT_HAVE_VIEW
  nlohmann::json data = {{"format", "garrt-view"}, {"version", 1}, {"units", "m"}, {"frame", "world"},
                         {"title", scene.name + " (" + scene.source.filename().string() + ")"},
                         {"subtitle", "joints (deg) " + degrees_text(scene.robot, q) +
                                          (highlight.empty() ? std::string() : "  -  IN COLLISION")}};
  data["scene"] = garrt::view::scene_json(scene, q, highlight);
  if (!opt.results.empty()) {
    const auto results = garrt::tools::read_input([&] { return garrt::view::read_json(opt.results); });
    data["runs"] = garrt::view::runs_json(results, opt.results, scene);
  }
  garrt::tools::write_view_page(opt.html, data);
#else
  (void)opt, (void)scene, (void)q, (void)highlight;
  throw garrt::InvalidArgument("--html: this garrt-scene was built without the 3-D viewer (GARRT_BUILD_VIEW off: node/npm missing)");
#endif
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
  app.add_option("--html", opt.html, "3-D HTML page to write (docs/viewer.md; with --path: every run, animated)");
  auto* path_option = app.add_option("--path", opt.results,
                                      "garrt-plan results JSON: draw the robot at the end of a run's path and the "
                                      "TCP's trace along it (-o, --obj: a run with a path is needed; --html alone: "
                                      "every run, the robot at the start when none succeeded)");
  app.add_option("--run", opt.run, "which run of --path to draw (0-based; default: the first successful one)")
      ->check(garrt::tools::kNonNegative)
      ->needs(path_option);
  app.add_option("--scale", opt.scale, "SVG pixels per metre")->check(garrt::tools::range(10.0, 5000.0))->capture_default_str();
  app.add_flag("--allow-collision", opt.allow_collision,
               "accept a start configuration in collision (colliding bodies are drawn red)");
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-scene data/scenes/env3.yaml -o env3.svg\n"
      "  garrt-scene data/scenes/env1.yaml --joints 0,30,10,0,-60,0 -o pose.svg --obj pose.obj\n"
      "  garrt-scene data/scenes/env4.yaml --path results.json --run 3 -o plan.svg\n"
      "  garrt-scene data/scenes/env4.yaml --path results.json --html plan.html\n"
      "Prints the configuration's collision status and clearance. Exit status: 0 success, 2 bad usage or\n"
      "bad input (an invalid scene, a start in collision, joint values outside the limits), 1 failure\n"
      "(e.g. the output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-scene", [&] {
    garrt::tools::check_outputs(app, {{"-o", opt.svg}, {"--obj", opt.obj}, {"--html", opt.html}},
                                {{"input scene file", opt.scene}, {"--path file", opt.results}});
    garrt::scene::SceneLoadOptions load;
    load.check_start = !opt.allow_collision;
    const auto scene = garrt::tools::read_input([&] { return garrt::scene::load_scene(opt.scene, load); });
    garrt::tools::check_not_inputs({{"-o", opt.svg}, {"--obj", opt.obj}, {"--html", opt.html}}, garrt::scene::scene_files(scene));
    if (!opt.results.empty() && !opt.joints.empty()) throw garrt::InvalidArgument("--path and --joints exclude each other");
    std::vector<Eigen::VectorXd> path;
    int run = -1;
    if (!opt.results.empty()) {
      // The SVG and the OBJ draw the robot at the end of a run; the page shows every run (and the
      // start when none succeeded).
      const bool need_run = !opt.svg.empty() || !opt.obj.empty();
      path = garrt::tools::read_input([&] {
        return garrt::scene::parse_plan_path(garrt::io::read_text_file(opt.results), opt.results, opt.run, scene, run, need_run);
      });
    }
    const Eigen::VectorXd q = !path.empty() ? path.back()
                              : opt.joints.empty() ? scene.start
                                                   : garrt::scene::parse_joint_values(opt.joints, scene.robot, "--joints");

    garrt::scene::CollisionWorld world(scene);
    const auto contacts = world.contacts(q);
    std::vector<std::string> highlight;
    for (const auto& c : contacts) highlight.insert(highlight.end(), {c.first, c.second});
    const auto items = garrt::scene::render_items(scene, q, highlight);

    if (!opt.svg.empty()) {
      garrt::scene::SvgOptions so;
      so.pixels_per_metre = opt.scale;
      so.title = scene.name + " (" + scene.source.filename().string() + ")";
      if (!path.empty()) {
        so.polylines.push_back({tip_trace(scene, path), "#d95f02", "TCP path (run " + std::to_string(run) + ")"});
      }
      so.subtitle = "joints (deg) " + degrees_text(scene.robot, q) +
                    (contacts.empty() ? std::string() : "  -  IN COLLISION");
      garrt::io::AtomicFile out(opt.svg);
      garrt::scene::write_svg(out.stream(), items, so);
      out.commit();
    }
    if (!opt.html.empty()) write_html_page(opt, scene, q, highlight);
    if (!opt.obj.empty()) {
      garrt::io::AtomicFile out(opt.obj);
      garrt::scene::write_obj(out.stream(), items);
      out.commit();
    }
    if (!opt.quiet) {
      std::cerr << "garrt-scene: " << scene.name << ": " << scene.robot.name() << " (" << scene.robot.dof()
                << " joints), " << scene.obstacles.size() << " obstacles" << (scene.object ? ", object " + scene.object->name : "")
                << "\n  inverse kinematics: " << ik_text(scene.robot)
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
