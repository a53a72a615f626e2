// garrt-mesh — write a triangle mesh file (STL ASCII or binary, OBJ, PLY): an object model's mesh
// (the mug's body and handle, or a mesh object's parts), or a box or a cylinder (docs/formats.md,
// "Mesh files"). Used to make the shipped meshes reproducible and to try the mesh pipeline.

#include <iostream>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/grasp/object.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "tool_common.hpp"

namespace {

struct Options {
  std::string object, output, format, units = "m";
  std::vector<double> box, cylinder;
  int segments = 64;
  bool binary = false, quiet = false;
};

std::vector<garrt::shape::MeshPart> parts_of(const Options& opt) {
  using namespace garrt;
  std::vector<shape::MeshPart> parts;
  if (!opt.object.empty()) {
    const grasp::ObjectModel object = tools::read_input([&] { return grasp::read_object(opt.object); });
    tools::check_not_inputs({{"-o", opt.output}}, grasp::object_files(object));
    if (object.is_mug()) {
      parts.push_back({"body", object.mug().body_mesh()});
      parts.push_back({"handle", object.mug().handle_mesh()});
    } else {
      const auto shapes = object.mesh_object().collision_shapes();
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        parts.push_back({object.mesh_object().part_names[i], std::get<shape::TriangleMesh>(shapes[i].geometry)});
      }
    }
  } else if (!opt.box.empty()) {
    const shape::Box b{Eigen::Vector3d(opt.box[0], opt.box[1], opt.box[2])};
    if (!shape::validate(b).empty()) throw InvalidArgument("--box: " + shape::validate(b));
    parts.push_back({"box", shape::tessellate(b)});
  } else {
    const shape::Cylinder c{opt.cylinder[0], opt.cylinder[1]};
    if (!shape::validate(c).empty()) throw InvalidArgument("--cylinder: " + shape::validate(c));
    parts.push_back({"cylinder", shape::tessellate(c, opt.segments)});
  }
  return parts;
}

/// --format, else the output's extension; --binary only for STL.
garrt::shape::MeshFormat output_format(const Options& opt) {
  garrt::shape::MeshFormat f;
  try {
    f = garrt::shape::mesh_format_for(opt.format.empty() ? opt.output : "mesh." + opt.format, opt.binary);
  } catch (const garrt::InvalidArgument& e) {
    throw garrt::InvalidArgument(std::string(e.what()) + "; or give --format");
  }
  if (opt.binary && f != garrt::shape::MeshFormat::kStlBinary) throw garrt::InvalidArgument("--binary: only STL output can be binary");
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"Write a triangle mesh file: an object model's mesh, a box or a cylinder (metres, or --units).", "garrt-mesh"};
  auto* object = app.add_option("--object", opt.object, "object model YAML (the mug: parts body and handle)");
  // Sides from a micrometre to a kilometre: 1e300 wrote "-inf" vertices, 1e-300 a flat box.
  auto* box = app.add_option("--box", opt.box, "X,Y,Z: a box centred on the origin (m)")
                  ->delimiter(',')
                  ->expected(3)
                  ->check(garrt::tools::range(1e-6, 1e3));
  auto* cyl = app.add_option("--cylinder", opt.cylinder, "R,L: a cylinder about z centred on the origin (m)")
                  ->delimiter(',')
                  ->expected(2)
                  ->check(garrt::tools::range(1e-6, 1e3));
  object->excludes(box)->excludes(cyl);
  box->excludes(cyl);
  app.add_option("--segments", opt.segments, "cylinder: sides of the prism")->check(garrt::tools::range(3, 4096))->capture_default_str();
  app.add_option("--units", opt.units, "units of the written coordinates: m, cm or mm")
      ->check(CLI::IsMember({"m", "cm", "mm"}))
      ->capture_default_str();
  app.add_flag("--binary", opt.binary, "binary STL (STL output only)");
  app.add_option("-o,--output", opt.output, "output mesh: .stl, .obj or .ply (or any name with --format)")->required();
  app.add_option("--format", opt.format, "stl, obj or ply: the output's format whatever its name (default: by its extension)")
      ->check(CLI::IsMember({"stl", "obj", "ply"}));
  app.add_flag("-q,--quiet", opt.quiet, "print nothing but errors");
  app.footer(
      "Examples:\n"
      "  garrt-mesh --object data/objects/mug/mug.yaml -o mug.obj\n"
      "  garrt-mesh --box 0.05,0.07,0.15 --units mm -o box.stl --binary\n"
      "  garrt-mesh --cylinder 0.03,0.12 --segments 64 -o cylinder.ply\n"
      "  garrt-mesh --box 0.1,0.1,0.1 --format obj -o /dev/stdout\n"
      "Exit status: 0 success, 2 bad usage or bad input, 1 failure (e.g. the output cannot be written).");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;
  return garrt::tools::run("garrt-mesh", [&] {
    garrt::tools::check_outputs(app, {{"-o", opt.output}}, {{"--object file", opt.object}});
    if (opt.object.empty() && opt.box.empty() && opt.cylinder.empty()) {
      throw garrt::InvalidArgument("one of --object, --box, --cylinder is required");
    }
    const garrt::shape::MeshFormat format = output_format(opt);
    std::vector<garrt::shape::MeshPart> parts = parts_of(opt);
    const double per_metre = 1.0 / garrt::shape::length_unit_scale(opt.units);
    std::size_t triangles = 0;
    for (auto& p : parts) {
      for (auto& v : p.mesh.vertices) v *= per_metre;
      triangles += p.mesh.triangles.size();
    }
    garrt::io::AtomicFile out(opt.output);
    garrt::shape::write_mesh(out.stream(), parts, format);
    out.commit();
    if (opt.quiet) return garrt::tools::kExitOk;
    const bool named = format == garrt::shape::MeshFormat::kStlAscii || format == garrt::shape::MeshFormat::kObj;
    if (named || parts.size() == 1) {
      std::cerr << "garrt-mesh: " << opt.output << ": " << parts.size() << (parts.size() == 1 ? " part, " : " parts, ")
                << triangles << " triangles\n";
    } else {
      std::cerr << "garrt-mesh: " << opt.output << ": one mesh of " << triangles << " triangles: warning: this format has no "
                << "part names, so the " << parts.size() << " parts are one part when read back (a graspability map's "
                << "types then come from the surface normals); OBJ and ASCII STL keep them\n";
    }
    return garrt::tools::kExitOk;
  });
}
