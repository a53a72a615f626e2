// garrt-view — one self-contained HTML page showing a scene, a density, a graspability map,
// poses and planned runs in 3-D (docs/viewer.md).

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "garrt/density/density_json.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/units.hpp"
#include "garrt/grasp/object.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/view/view_data.hpp"
#include "tool_common.hpp"
#include "view_page.hpp"

namespace {

struct Options {
  std::string scene, object, joints, density, graspmap, results, poses, colour_by, units = "cm", title, output;
  std::size_t samples = 500;
  std::uint64_t seed = 1;
  double step = 2.0;
  bool allow_collision = false;
  bool quiet = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("scene", o.scene, "scene YAML (docs/scenes.md); without it the data are drawn in their own frame");
  app.add_option("--object", o.object, "object model YAML drawn at the origin when there is no scene (e.g. the mug)");
  app.add_option("--joints", o.joints, "configuration to draw, comma separated, degrees; default: the scene's start");
  auto* density =
      app.add_option("--density", o.density, "density JSON (object frame): samples as gripper glyphs, component ellipsoids");
  app.add_option("-n,--samples", o.samples, "with --density: density samples to draw")
      ->check(garrt::tools::range(0, 100000))
      ->capture_default_str()
      ->needs(density);
  app.add_option("--graspmap", o.graspmap, "graspability map CSV (object frame): grasps coloured by grade");
  auto* path = app.add_option("--path", o.results,
                               "garrt-plan results JSON of this scene: the runs of its first planner, animated (not its baselines)");
  auto* poses = app.add_option("--poses", o.poses, "pose CSV (object frame, e.g. final wrist poses) coloured by --colour-by");
  app.add_option("--colour-by", o.colour_by, "with --poses: the column giving the colour (default: its first extra column)")
      ->needs(poses);
  app.add_option("--units", o.units, "with --graspmap or --poses: their length unit (mm, cm, m, in)")->capture_default_str();
  app.add_option("--seed", o.seed, "with --density: seed of the samples; the same seed gives the same page")
      ->check(garrt::tools::kSeed)
      ->capture_default_str()
      ->needs(density);
  app.add_option("--step", o.step, "with --path: largest joint motion between exported frames of a run, degrees")
      ->check(garrt::tools::range(0.1, 30.0))
      ->capture_default_str()
      ->needs(path);
  app.add_option("--title", o.title, "page title (default: the scene's name and the files shown)");
  app.add_option("-o,--output", o.output, "HTML file to write")->required();
  app.add_flag("--allow-collision", o.allow_collision, "accept a start configuration in collision (drawn red)");
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-view data/scenes/env4.yaml --density data/objects/mug/density.json --path env4.json -o env4.html\n"
      "  garrt-view --object data/objects/mug/mug.yaml --graspmap data/objects/mug/graspmap.csv -o mug.html\n"
      "  garrt-view --poses controls.csv --colour-by target --density controls.json -o controls.html\n"
      "The page opens from disk in a browser with WebGL; nothing is fetched. Exit status: 0 success, 2 bad\n"
      "usage or bad input (the message names the file and field: a results file of another scene, a density\n"
      "of another object), 1 failure (e.g. the page cannot be written).");
}

std::string default_title(const Options& o, const garrt::scene::Scene* scene) {
  std::string t = scene ? scene->name : !o.object.empty() ? std::filesystem::path(o.object).stem().string() : "garrt-view";
  for (const std::string* f : {&o.density, &o.graspmap, &o.results, &o.poses}) {
    if (!f->empty()) t += " · " + std::filesystem::path(*f).filename().string();
  }
  return t;
}

double file_units(const std::string& units) {
  try {
    return garrt::geometry::metres_per_unit(units);
  } catch (const garrt::InvalidArgument& e) {
    throw garrt::InvalidArgument(std::string("--units: ") + e.what());
  }
}

std::string colour_column(const Options& o, const garrt::io::PoseTable& t) {
  if (!o.colour_by.empty()) return o.colour_by;
  if (!t.extra_names.empty()) return t.extra_names.front();
  if (t.has_quality()) return "quality";
  throw garrt::ParseError(o.poses + ": --colour-by: the file has no column besides x..qz to colour by");
}

void add_scene(nlohmann::json& data, const Options& o, const garrt::scene::Scene& scene, std::string& subtitle) {
  const Eigen::VectorXd q = o.joints.empty() ? scene.start
                                             : garrt::scene::parse_joint_values(o.joints, scene.robot, "--joints");
  garrt::scene::CollisionWorld world(scene);
  std::vector<std::string> highlight;
  for (const auto& c : world.contacts(q)) highlight.insert(highlight.end(), {c.first, c.second});
  data["scene"] = garrt::view::scene_json(scene, q, highlight);
  subtitle = scene.robot.name() + ", " + std::to_string(scene.obstacles.size()) + " obstacles" +
             (highlight.empty() ? "" : " — IN COLLISION");
}

void add_density(nlohmann::json& data, const Options& o, const garrt::scene::Scene* scene) {
  const auto doc = garrt::tools::read_input([&] { return garrt::density::read_density(o.density); });
  if (scene) garrt::view::check_density_for_object(doc, *scene, o.density);
  double scale = 1.0;
  try {
    scale = garrt::geometry::metres_per_unit(doc.mixture.units());
  } catch (const garrt::InvalidArgument& e) {
    throw garrt::ParseError(o.density + ": units: " + e.what());
  }
  data["density"] = garrt::view::density_json(doc, o.density, garrt::view::object_placement(scene, scale), o.samples, o.seed);
}

void add_tables(nlohmann::json& data, const Options& o, const garrt::scene::Scene* scene) {
  const auto place = garrt::view::object_placement(scene, file_units(o.units));
  if (!o.graspmap.empty()) {
    const auto map = garrt::tools::read_input([&] { return garrt::io::read_pose_csv(o.graspmap); });
    data["graspmap"] = garrt::view::graspmap_json(map, o.graspmap, place);
  }
  if (!o.poses.empty()) {
    const auto poses = garrt::tools::read_input([&] { return garrt::io::read_pose_csv(o.poses); });
    data["poses"] = garrt::view::poses_json(poses, o.poses, colour_column(o, poses), place);
  }
}

nlohmann::json page_data(const Options& o) {
  std::optional<garrt::scene::Scene> scene;
  if (!o.scene.empty()) {
    garrt::scene::SceneLoadOptions load;
    load.check_start = !o.allow_collision;
    scene = garrt::tools::read_input([&] { return garrt::scene::load_scene(o.scene, load); });
    garrt::tools::check_not_inputs({{"-o", o.output}}, garrt::scene::scene_files(*scene));
  }
  const garrt::scene::Scene* s = scene ? &*scene : nullptr;
  if (!s && (!o.results.empty() || !o.joints.empty())) throw garrt::InvalidArgument("--path and --joints need a scene");
  if (s && !o.object.empty()) throw garrt::InvalidArgument("--object: the scene has its object; give one or the other");
  if (!s && o.object.empty() && o.density.empty() && o.graspmap.empty() && o.poses.empty()) {
    throw garrt::InvalidArgument("nothing to show: give a scene, --object, --density, --graspmap or --poses");
  }
  nlohmann::json data = {{"format", "garrt-view"}, {"version", 1}, {"units", "m"},
                         {"frame", s ? "world" : "object"}, {"title", o.title.empty() ? default_title(o, s) : o.title}};
  std::string subtitle = s ? "" : "no scene: the files' own frame, metres";
  if (s) add_scene(data, o, *s, subtitle);
  if (!o.object.empty()) {
    const auto object = garrt::tools::read_input([&] { return garrt::grasp::read_object(o.object); });
    garrt::tools::check_not_inputs({{"-o", o.output}}, garrt::grasp::object_files(object));
    data["scene"] = garrt::view::object_json(object, o.object);
  }
  if (!o.density.empty()) add_density(data, o, s);
  add_tables(data, o, s);
  if (!o.results.empty()) {
    const auto results = garrt::tools::read_input([&] { return garrt::view::read_json(o.results); });
    data["runs"] = garrt::view::runs_json(results, o.results, *s, o.step);
  }
  data["subtitle"] = subtitle;
  return data;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Write one self-contained HTML page showing a scene, densities, grasps and plans in 3-D.", "garrt-view"};
  add_options(app, opt);
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;
  return garrt::tools::run("garrt-view", [&] {
    if (app.count("--units") > 0 && opt.graspmap.empty() && opt.poses.empty())
      throw garrt::InvalidArgument("--units requires --graspmap or --poses (a density or scene carries its own units)");
    garrt::tools::check_outputs(app, {{"-o", opt.output}},
                                {{"input scene file", opt.scene}, {"--object file", opt.object}, {"--density file", opt.density},
                                 {"--graspmap file", opt.graspmap}, {"--path file", opt.results}, {"--poses file", opt.poses}});
    const nlohmann::json data = page_data(opt);
    garrt::tools::write_view_page(opt.output, data);
    if (!opt.quiet) std::cerr << "garrt-view: page -> " << opt.output << " (" << data["title"].get<std::string>() << ")\n";
    return garrt::tools::kExitOk;
  });
}
