// garrt-graspmap — generate a graded graspability map for the mug and the gripper, or grade
// given poses (docs/graspmap.md).

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <array>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/grasp/graspmap.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/pose_csv.hpp"
#include "tool_common.hpp"

namespace {

struct Options {
  std::string object = "data/objects/mug/mug.yaml";
  std::string gripper = "data/robots/up6/gripper.yaml";
  std::string output;
  std::string grade;
  std::string around;
  std::vector<double> jitter = {0.3, 3.0};
  garrt::grasp::JitterOptions demo;
  std::vector<double> elevation = {-45.0, 45.0};
  std::vector<int> targets = {3, 6, 12};
  garrt::grasp::GraspMapOptions map;
  garrt::grasp::MeshGraspMapOptions mesh;
  double friction = 0.5;
  bool quiet = false;
};

void print_summary(std::ostream& os, const std::vector<garrt::grasp::GraspGrade>& grades) {
  const auto summary = garrt::grasp::summarise_graspmap(grades, 0.7);
  os << "garrt-graspmap: " << grades.size() << " grasps graded\n  type     count  quality>=0.7  mean quality\n";
  for (const auto& s : summary) {
    os << "  " << std::left << std::setw(7) << garrt::grasp::to_string(s.type) << std::right << std::setw(7) << s.count
       << std::setw(14) << s.good << std::setw(14) << std::fixed << std::setprecision(3) << s.mean_quality << '\n';
  }
}

// Mesh objects: count, good count and mean quality per surface region (the type column).
void print_region_summary(std::ostream& os, const std::vector<garrt::grasp::GraspGrade>& grades) {
  std::map<std::string, std::array<double, 3>> by_type;
  for (const auto& g : grades) {
    auto& s = by_type[garrt::grasp::type_text(g)];
    s[0] += 1.0;
    s[1] += g.quality >= 0.7;
    s[2] += g.quality;
  }
  os << "garrt-graspmap: " << grades.size() << " grasps graded\n  type (surface region)   count  quality>=0.7  mean quality\n";
  for (const auto& [type, s] : by_type) {
    os << "  " << std::left << std::setw(22) << type << std::right << std::setw(7) << static_cast<long>(s[0]) << std::setw(14)
       << static_cast<long>(s[1]) << std::setw(14) << std::fixed << std::setprecision(3) << s[2] / s[0] << '\n';
  }
}

// Text for a `#` comment line: control characters (a newline in an argument) as \xNN, so that
// the text cannot end the comment.
std::string one_line(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
      continue;
    }
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", u);
    out += buf;
  }
  return out;
}

// The command line without the output file, --threads and --quiet, so that the file is the same
// byte for byte whatever the thread count and wherever it is written.
std::string command_line(int argc, char** argv) {
  std::string out = "garrt-graspmap";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" || a == "--output" || a == "--threads") {
      ++i;
      continue;
    }
    if (a.rfind("--output=", 0) == 0 || a.rfind("--threads=", 0) == 0 || a == "-q" || a == "--quiet") continue;
    out += " " + a;
  }
  return one_line(out);
}

// Options of one way of making the map, refused when the map is made another way (they were
// silently ignored: `--samples 5` on the mug still gave its 6120 lattice rows).
void check_generator_options(const CLI::App& app, const Options& opt, bool mesh) {
  const std::vector<const char*> lattice = {"--targets", "--approaches", "--handle-approaches", "--rim-approaches",
                                            "--elevation", "--handle-cone", "--rim-cone", "--roll-span"};
  const std::vector<const char*> mesh_only = {"--samples", "--closing-directions", "--cone-fraction"};
  const std::vector<const char*> both = {"--rolls", "--standoffs"};
  const auto refuse = [&](const std::vector<const char*>& names, const std::string& why) {
    for (const char* name : names)
      if (app.count(name) > 0) throw garrt::InvalidArgument(std::string(name) + ": " + why);
  };
  if (!opt.grade.empty() || !opt.around.empty()) {
    const std::string why = std::string("applies to generated maps, not to ") + (opt.grade.empty() ? "--around" : "--grade");
    for (const auto* names : {&lattice, &mesh_only, &both}) refuse(*names, why);
  } else if (mesh) {
    refuse(lattice, "applies to the mug's lattice (type: mug objects), not to the mesh object " + opt.object);
  } else {
    refuse(mesh_only, "applies to mesh objects (type: mesh), not to the mug's lattice (" + opt.object + ")");
  }
}

// Runs f, renaming the library's option fields in its InvalidArgument to this tool's options
// ("garrt::grasp::graspmap_candidates: handle_cone_deg: must be in (0, 180]" was printed as is).
template <class F>
auto with_option_names(F&& f) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"body_heights, handle_points, rim_points", "--targets"}, {"targets", "--targets"},
      {"approaches, handle_approaches, rim_approaches", "--approaches, --handle-approaches, --rim-approaches"},
      {"rolls", "--rolls"}, {"standoffs", "--standoffs"}, {"elevation", "--elevation"},
      {"handle_cone_deg", "--handle-cone"}, {"rim_cone_deg", "--rim-cone"}, {"roll_span_deg", "--roll-span"},
      {"surface_samples", "--samples"}, {"closing_directions", "--closing-directions"},
      {"cone_fraction", "--cone-fraction"}, {"per_pose", "--per-pose"}, {"position_sigma", "--jitter"},
      {"angle_sigma_deg", "--jitter"}};
  try {
    return f();
  } catch (const garrt::InvalidArgument& e) {
    const std::string what = e.what();
    for (const auto& [field, option] : kNames) {
      const std::string key = std::string(": ") + field + ": ";
      const auto at = what.find(key);
      if (what.rfind("garrt::grasp::", 0) == 0 && at != std::string::npos && what.find(": ") == at)
        throw garrt::InvalidArgument(std::string(option) + ": " + what.substr(at + key.size()));
    }
    throw;
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Generate a graded graspability map (TCP poses in the object frame, cm) or grade given poses.",
               "garrt-graspmap"};
  app.add_option("--object", opt.object, "object model YAML (garrt-object: type mug, or type mesh with an STL/OBJ/PLY/DAE file)")
      ->capture_default_str();
  app.add_option("--gripper", opt.gripper, "gripper YAML (garrt-gripper)")->capture_default_str();
  app.add_option("-o,--output", opt.output, "output pose CSV with quality and type columns")->required();
  auto* grade = app.add_option("--grade", opt.grade, "grade the poses of this pose CSV (cm, object frame) instead of generating");
  auto* around = app.add_option("--around", opt.around,
                 "demonstrations: jittered copies of the canonical grasps in this pose CSV (cm, object frame; "
                 "its other columns, e.g. name, are carried to every copy)")
      ->excludes(grade);
  app.add_option("--per-pose", opt.demo.per_pose, "with --around: candidates per canonical grasp (itself first)")
      ->check(garrt::tools::range(1, 10000000))
      ->capture_default_str()
      ->needs(around);
  app.add_option("--jitter", opt.jitter, "with --around: POS_CM,ANGLE_DEG standard deviations per axis")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str()
      ->needs(around);
  app.add_option("--approaches", opt.map.approaches, "body: Fibonacci directions over the whole sphere, before the elevation band")
      ->check(garrt::tools::range(1, 1000000))
      ->capture_default_str();
  app.add_option("--handle-approaches", opt.map.handle_approaches, "directions in the handle's cone")
      ->check(garrt::tools::range(1, 1000000))
      ->capture_default_str();
  app.add_option("--rim-approaches", opt.map.rim_approaches, "directions in the rim's cone")
      ->check(garrt::tools::range(1, 1000000))
      ->capture_default_str();
  app.add_option("--elevation", opt.elevation, "MIN,MAX elevation (deg) of the gripper's side, body and handle; 90 = from above")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  app.add_option("--rolls", opt.map.rolls, "rolls about the approach axis (see --roll-span); mesh objects: approach directions about the closing axis over 360 deg (default 12)")
      ->check(garrt::tools::range(1, 3600))
      ->capture_default_str();
  app.add_option("--roll-span", opt.map.roll_span_deg, "deg: 180 = rolls over [0, 180); less = evenly over [-span/2, span/2]")
      ->check(garrt::tools::range(1e-9, 180.0))
      ->capture_default_str();
  app.add_option("--standoffs", opt.map.standoffs, "TCP back-offs along the approach axis, m (comma separated)")
      ->delimiter(',')
      ->check(garrt::tools::range(-1.0, 1.0))
      ->capture_default_str();
  app.add_option("--targets", opt.targets, "BODY,HANDLE,RIM: targets on the body axis, handle, rim")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  app.add_option("--handle-cone", opt.map.handle_cone_deg, "handle approaches within this angle (deg) of the arc normal")
      ->capture_default_str();
  app.add_option("--rim-cone", opt.map.rim_cone_deg, "rim approaches within this angle (deg) of straight down")
      ->capture_default_str();
  app.add_option("--samples", opt.mesh.surface_samples, "mesh objects: surface points of the antipodal sampling")
      ->check(garrt::tools::range(1, 100000000))
      ->capture_default_str();
  app.add_option("--closing-directions", opt.mesh.closing_directions,
                 "mesh objects: closing directions per surface point (the inward normal, then within the friction cone)")
      ->check(garrt::tools::range(1, 1000))
      ->capture_default_str();
  app.add_option("--cone-fraction", opt.mesh.cone_fraction, "mesh objects: share of the friction cone the closing directions spread over")
      ->check(garrt::tools::range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--friction", opt.friction, "friction coefficient at the pads")->check(garrt::tools::kPositive)->capture_default_str();
  app.add_option("--seed", opt.map.seed, "random seed (lattice rotation and roll offset per target)")->check(garrt::tools::kSeed)->capture_default_str();
  app.add_option("--threads", opt.map.threads, "grading threads (the output does not depend on it)")
      ->check(garrt::tools::range(1, 1024));
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-graspmap -o graspmap.csv --seed 1\n"
      "  garrt-graspmap --elevation -45,90 --approaches 120 --rolls 13 --roll-span 90 -o rich.csv\n"
      "  garrt-graspmap --around data/objects/mug/canonical_grasps.csv --per-pose 300 --jitter 0.3,3 -o map.csv\n"
      "  garrt-graspmap --grade poses.csv -o graded.csv\n"
      "  garrt-graspmap --object data/objects/box/box.yaml --samples 300 -o box_map.csv\n"
      "Prints the count, the count with quality >= 0.7 and the mean quality per grasp type.\n"
      "Exit status: 0 success, 2 bad usage or bad input, 1 failure (e.g. the output cannot be written).");
  opt.map.threads = garrt::tools::default_threads();
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-graspmap", [&] {
    garrt::tools::check_outputs(app, {{"-o", opt.output}},
                                {{"--object file", opt.object}, {"--gripper file", opt.gripper},
                                 {"--grade file", opt.grade}, {"--around file", opt.around}});
    const auto object = garrt::tools::read_input([&] { return garrt::grasp::read_object(opt.object); });
    garrt::tools::check_not_inputs({{"-o", opt.output}}, garrt::grasp::object_files(object));
    const auto gripper = garrt::tools::read_input([&] { return garrt::grasp::read_gripper(opt.gripper); });
    garrt::grasp::QualityOptions qo;
    qo.friction = opt.friction;
    // The measure's checks of the gripper (its pads against the ray grid) name the gripper file.
    const garrt::grasp::GraspQuality quality = [&] {
      try {
        return garrt::grasp::GraspQuality(object, gripper, qo);
      } catch (const garrt::InvalidArgument& e) {
        const std::string what = e.what(), prefix = "garrt::grasp::GraspQuality: ";
        throw garrt::InvalidArgument(opt.gripper + ": " + (what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what));
      }
    }();
    const bool mesh = !object.is_mug();
    check_generator_options(app, opt, mesh);
    if (mesh && !opt.quiet) {
      for (const auto& r : object.mesh_object().repairs) std::cerr << "garrt-graspmap: " << opt.object << ": repaired: " << r << '\n';
    }

    garrt::io::PoseTable table;
    std::vector<garrt::grasp::GraspGrade> grades;
    std::ostringstream header;
    header << "# " << (opt.grade.empty() ? "Graspability map" : "Graded poses") << ": TCP poses of the " << one_line(gripper.name())
           << " gripper on the " << one_line(object.name())
           << (mesh ? ", graded by garrt's grasp-quality measure on the mesh (docs/graspmap.md).\n"
                    : ", graded by garrt's analytic grasp-quality measure (docs/graspmap.md).\n")
           << (mesh ? "# units: cm; frame: the TCP pose in the object's frame (x,y,z; quaternion qw,qx,qy,qz); quality in [0, 1]; "
                      "type: the contacts' surface region (none for quality 0).\n"
                    : "# units: cm; frame: the TCP pose in the mug's object frame (x,y,z; quaternion qw,qx,qy,qz); "
                      "quality in [0, 1]; type none|handle|body|rim (none for quality 0).\n")
           << "# friction " << opt.friction << "; made by: " << command_line(argc, argv) << " (output file and threads omitted)\n";
    if (!opt.around.empty() && !(opt.jitter[0] >= 0.0 && opt.jitter[0] <= 1e6 && opt.jitter[1] >= 0.0 && opt.jitter[1] <= 1e6)) {
      // 1e300 cm gave "garrt::grasp::GraspQuality::grade: pose is not finite" after the work had begun
      throw garrt::InvalidArgument("--jitter: standard deviations must be >= 0 and at most 1e6 (cm, deg), got " +
                                   garrt::detail::concat(opt.jitter[0], ",", opt.jitter[1]));
    }
    if (opt.grade.empty() && opt.around.empty() && mesh) {
      opt.mesh.rolls = app.count("--rolls") > 0 ? opt.map.rolls : opt.mesh.rolls;
      if (app.count("--standoffs") > 0) opt.mesh.standoffs = opt.map.standoffs;
      opt.mesh.seed = opt.map.seed;
      opt.mesh.threads = opt.map.threads;
      const auto entries = with_option_names([&] { return garrt::grasp::generate_mesh_graspmap(quality, opt.mesh); });
      table = garrt::grasp::to_pose_table(entries);
      for (const auto& e : entries) grades.push_back(e.grade);
      if (entries.empty() && !opt.quiet) {  // written all the same (a header only), but said why
        std::cerr << "garrt-graspmap: warning: no candidate grasp on " << opt.object
                  << ": no antipodal pair of surface points (normals opposed within the friction cone) lies within "
                     "the gripper's usable opening ("
                  << std::setprecision(3) << 1000.0 * (quality.opening() - opt.mesh.width_margin)
                  << " mm) - is the object too large for the gripper, or are its units wrong?\n";
      }
    } else if (opt.grade.empty() && opt.around.empty()) {
      opt.map.elevation_min_deg = opt.elevation[0];
      opt.map.elevation_max_deg = opt.elevation[1];
      opt.map.body_heights = opt.targets[0];
      opt.map.handle_points = opt.targets[1];
      opt.map.rim_points = opt.targets[2];
      const auto entries = with_option_names([&] { return garrt::grasp::generate_graspmap(quality, opt.map); });
      table = garrt::grasp::to_pose_table(entries);
      for (const auto& e : entries) grades.push_back(e.grade);
    } else {
      if (!opt.around.empty()) {
        const auto canonical = garrt::tools::read_input([&] { return garrt::io::read_pose_csv(opt.around); });
        if (canonical.size() == 0) throw garrt::ParseError(opt.around + ": no canonical grasps");
        opt.demo.position_sigma = opt.jitter[0];
        opt.demo.angle_sigma_deg = opt.jitter[1];
        opt.demo.seed = opt.map.seed;
        table = with_option_names([&] { return garrt::grasp::jittered_table(canonical, opt.demo); });
      } else {
        table = garrt::tools::read_input([&] { return garrt::io::read_pose_csv(opt.grade); });
      }
      grades = garrt::grasp::grade_poses_cm(quality, table.poses, opt.map.threads);
      garrt::grasp::set_grades(table, grades);
      table.lines.clear();
    }
    garrt::io::AtomicFile out(opt.output);
    out.stream() << header.str();
    garrt::io::write_pose_csv(out.stream(), table);
    out.commit();
    if (!opt.quiet) mesh ? print_region_summary(std::cerr, grades) : print_summary(std::cerr, grades);
    return garrt::tools::kExitOk;
  });
}
