// Mesh files: every format round-trips the same mesh through assimp, welding and repairs, units and
// frames, and the messages for bad meshes.

#include "garrt/shape/mesh_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "garrt/error.hpp"
#include "shape/mesh_test_util.hpp"

namespace garrt::shape {
namespace {

using ::testing::HasSubstr;

const MeshFormat kFormats[] = {MeshFormat::kStlAscii, MeshFormat::kStlBinary, MeshFormat::kObj, MeshFormat::kPly};
const char* kNames[] = {"m.stl", "mb.stl", "m.obj", "m.ply"};

using test::message_of;

TEST(MeshFile, EveryFormatReadsTheSameClosedMesh) {
  test::MeshDir dir;
  const TriangleMesh cyl = tessellate(Cylinder{0.03, 0.12}, 48);
  MeshReadOptions o;
  o.require_closed = true;
  TriangleMesh first;
  for (int f = 0; f < 4; ++f) {
    const LoadedMesh m = read_mesh_file(dir.write(kNames[f], {{"cyl", cyl}}, kFormats[f]), o);
    ASSERT_EQ(m.parts.size(), 1u) << kNames[f];
    const TriangleMesh& t = m.parts[0].mesh;
    EXPECT_EQ(t.triangles.size(), cyl.triangles.size()) << kNames[f];
    EXPECT_EQ(t.vertices.size(), cyl.vertices.size()) << kNames[f];  // welded back to shared vertices
    EXPECT_TRUE(t.is_closed()) << kNames[f];
    EXPECT_NEAR(t.volume(), cyl.volume(), 1e-9) << kNames[f];
    EXPECT_TRUE(m.repairs.empty()) << kNames[f];
    if (f == 0) {
      first = t;
      continue;
    }
    ASSERT_EQ(t.vertices.size(), first.vertices.size());
    for (std::size_t i = 0; i < t.vertices.size(); ++i) EXPECT_EQ(t.vertices[i], first.vertices[i]) << kNames[f] << " vertex " << i;
    EXPECT_EQ(t.triangles, first.triangles) << kNames[f];
  }
}

TEST(MeshFile, ObjKeepsNamedParts) {
  test::MeshDir dir;
  const auto path = dir.write("two.obj", {{"body", tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)})},
                                          {"handle", tessellate(Sphere{0.02}, 12)}}, MeshFormat::kObj);
  const LoadedMesh m = read_mesh_file(path);
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.parts[0].name, "body");
  EXPECT_EQ(m.parts[1].name, "handle");
  EXPECT_EQ(m.combined().triangles.size(), 12u + m.parts[1].mesh.triangles.size());
}

TEST(MeshFile, UnitsAndFrameAreApplied) {
  test::MeshDir dir;
  TriangleMesh box = tessellate(Box{Eigen::Vector3d(50, 70, 150)});  // mm
  const auto path = dir.write("box.stl", {{"box", box}}, MeshFormat::kStlBinary);
  MeshReadOptions o;
  o.scale = 0.001;
  o.units = "mm";
  o.frame_T_file.translation() = Eigen::Vector3d(0, 0, 0.075);  // origin at the bottom face
  const Eigen::AlignedBox3d b = read_mesh_file(path, o).combined().bounds();
  EXPECT_NEAR(b.min().x(), -0.025, 1e-9);
  EXPECT_NEAR(b.max().y(), 0.035, 1e-9);
  EXPECT_NEAR(b.min().z(), 0.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 0.15, 1e-9);
}

TEST(MeshFile, DegenerateTrianglesAreDroppedAndInsideOutIsTurned) {
  test::MeshDir dir;
  TriangleMesh box = tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)});
  box.triangles.push_back({0, 0, 1});  // repeated vertex
  for (auto& t : box.triangles) std::swap(t[1], t[2]);  // inward normals
  MeshReadOptions o;
  o.require_closed = true;
  const LoadedMesh m = read_mesh_file(dir.write("inside_out.obj", {{"box", box}}, MeshFormat::kObj), o);
  EXPECT_EQ(m.parts[0].mesh.triangles.size(), 12u);
  EXPECT_GT(m.parts[0].mesh.volume(), 0.0);
  ASSERT_EQ(m.repairs.size(), 2u);
  EXPECT_THAT(m.repairs[0], HasSubstr("dropped 1 degenerate triangles"));
  EXPECT_THAT(m.repairs[1], HasSubstr("inward normals: turned inside out"));
}

TEST(MeshFile, BadMeshesNameTheFileAndTheProblem) {
  test::MeshDir dir;
  const std::string missing = dir.path("missing.stl").string();
  EXPECT_THROW(read_mesh_file(missing), IoError);
  EXPECT_THAT(message_of([&] { read_mesh_file(missing); }), HasSubstr(missing + ": mesh file does not exist"));

  const auto empty = dir.text("empty.stl", "");
  EXPECT_THAT(message_of([&] { read_mesh_file(empty); }), HasSubstr(empty.string() + ": empty file"));

  const auto junk = dir.text("junk.obj", "this is not\na mesh at all\n\x01\x02\x03");
  const std::string junk_msg = message_of([&] { read_mesh_file(junk); });
  EXPECT_THAT(junk_msg, HasSubstr(junk.string() + ":"));
  EXPECT_THAT(junk_msg, ::testing::AnyOf(HasSubstr("not a readable mesh"), HasSubstr("no triangles")));

  const auto text = dir.text("notes.stl", "hello\n");
  EXPECT_THAT(message_of([&] { read_mesh_file(text); }), HasSubstr(text.string() + ":"));

  TriangleMesh flat;
  flat.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)};
  flat.triangles = {{0, 1, 2}};
  const auto degenerate = dir.write("flat.ply", {{"flat", flat}}, MeshFormat::kPly);
  EXPECT_THAT(message_of([&] { read_mesh_file(degenerate); }), HasSubstr("all 1 triangles are degenerate"));

  TriangleMesh open = tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)});
  open.triangles.pop_back();
  MeshReadOptions closed;
  closed.require_closed = true;
  const auto open_path = dir.write("open.stl", {{"lid", open}}, MeshFormat::kStlAscii);
  EXPECT_THAT(message_of([&] { read_mesh_file(open_path, closed); }),
              HasSubstr(open_path.string() + ": part 'lid' is not closed: 3 edges"));
  EXPECT_NO_THROW(read_mesh_file(open_path));  // an obstacle need not be closed

  // 150 mm written as 150 "m": absurd, and the message suggests the unit that fits.
  const auto huge = dir.write("huge.stl", {{"box", tessellate(Box{Eigen::Vector3d(50, 70, 150)})}}, MeshFormat::kStlBinary);
  const std::string huge_msg = message_of([&] { read_mesh_file(huge, closed); });
  EXPECT_THAT(huge_msg, HasSubstr(huge.string() + ": mesh is 150 m across in units 'm' (allowed 0.001 to 10 m)"));
  EXPECT_THAT(huge_msg, HasSubstr("are its units mm? (set units: mm)"));
}

// assimp cuts an OBJ object into one mesh per material (`usemtl`), named after the material from
// the second on: the object is still one closed part (it was refused as "not closed", 8 open edges).
TEST(MeshFile, AnObjObjectOfSeveralMaterialsIsOnePart) {
  test::MeshDir dir;
  std::string obj = "o box\n";
  const TriangleMesh box = tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)});
  for (const auto& v : box.vertices) obj += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (std::size_t t = 0; t < box.triangles.size(); ++t) {
    if (t % 4 == 0) obj += "usemtl m" + std::to_string(t / 4) + "\n";
    const auto& f = box.triangles[t];
    obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  }
  MeshReadOptions o;
  o.require_closed = true;
  const LoadedMesh m = read_mesh_file(dir.text("materials.obj", obj), o);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].name, "box");
  EXPECT_EQ(m.parts[0].mesh.triangles.size(), 12u);
  EXPECT_TRUE(m.parts[0].mesh.is_closed());
  EXPECT_NEAR(m.parts[0].mesh.volume(), 1e-3, 1e-9);  // assimp reads float32
}

// The size is checked before degenerate triangles are dropped (their threshold is relative to the
// extent): a stray vertex far away, or an absurd scale, was reported as "all 12 triangles are
// degenerate"; a frame far from the mesh as "not closed after dropping its degenerate triangles".
TEST(MeshFile, AbsurdSizesAndFarFramesAreReportedAsSuch) {
  test::MeshDir dir;
  TriangleMesh box = tessellate(Box{Eigen::Vector3d(50, 70, 150)});  // mm
  const auto path = dir.write("box.obj", {{"box", box}}, MeshFormat::kObj);
  box.vertices[0] = Eigen::Vector3d(1e15, -35, -75);
  const auto stray = dir.write("stray.obj", {{"box", box}}, MeshFormat::kObj);
  MeshReadOptions mm;
  mm.scale = 0.001;
  mm.units = "mm";
  mm.require_closed = true;
  EXPECT_THAT(message_of([&] { read_mesh_file(stray, mm); }), HasSubstr("mesh is 1e+12 m across in units 'mm'"));
  for (const double factor : {1e300, 1e-300}) {
    MeshReadOptions o = mm;
    o.scale = 0.001 * factor;
    o.factor = factor;
    EXPECT_THAT(message_of([&] { read_mesh_file(path, o); }), HasSubstr("m across in units 'mm' and scale")) << factor;
  }
  MeshReadOptions far = mm;
  far.frame_T_file.translation() = Eigen::Vector3d(0, 0, 1e17);
  EXPECT_THAT(message_of([&] { read_mesh_file(path, far); }),
              HasSubstr("the mesh lies 1e+17 m from the frame's origin, over 10^6 times its size of 0.15 m"));
  // An unused vertex does not count in the size (OBJ files can carry them).
  const auto unused = dir.text("unused.obj", "v 1e9 0 0\n" + [&] {
    std::string s;
    const TriangleMesh b = tessellate(Box{Eigen::Vector3d(50, 70, 150)});
    for (const auto& v : b.vertices) s += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    for (const auto& f : b.triangles) s += "f " + std::to_string(f[0] + 2) + " " + std::to_string(f[1] + 2) + " " + std::to_string(f[2] + 2) + "\n";
    return s;
  }());
  EXPECT_NEAR(read_mesh_file(unused, mm).combined().bounds().sizes().maxCoeff(), 0.15, 1e-12);
}

// A DAE that nobody here wrote, from Debian's assimp-testmodels (scripts/install-deps installs it;
// data/objects/duck needs it too, so its absence is a failure, not a skip).
TEST(MeshFile, DebianColladaCube) {
  const std::filesystem::path dae = "/usr/share/assimp/models/Collada/cube_triangulate.dae";
  ASSERT_TRUE(std::filesystem::exists(dae)) << dae << " missing: install the Debian package assimp-testmodels (scripts/install-deps)";
  MeshReadOptions o;
  o.require_closed = true;
  const LoadedMesh m = read_mesh_file(dae, o);
  const TriangleMesh t = m.combined();
  EXPECT_EQ(t.triangles.size(), 12u);
  EXPECT_EQ(t.vertices.size(), 8u);
  EXPECT_TRUE(t.is_closed());
  EXPECT_NEAR(t.volume(), 1.0, 1e-6);
  EXPECT_TRUE(t.bounds().sizes().isApprox(Eigen::Vector3d::Ones(), 1e-6));
}

// A COLLADA file is read in metres, its <unit> applied by assimp: a 50 mm cube declared in
// millimetres is 0.05 m across with the default units, and `units: mm` (which scaled it twice, to
// 50 µm, with a hint to set units: m) is refused for what it is. A size out of range suggests a scale.
TEST(MeshFile, ColladaIsReadInMetresAndRefusesOtherUnits) {
  garrt::test::MeshDir dir;
  const auto dae = dir.text("cube_mm.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="0.001" name="millimeter"/><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g" name="cube"><mesh>
<source id="p"><float_array id="pa" count="24">-25 -25 -25 25 -25 -25 25 25 -25 -25 25 -25 -25 -25 25 25 -25 25 25 25 25 -25 25 25</float_array>
<technique_common><accessor source="#pa" count="8" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>0 3 2 0 2 1 4 5 6 4 6 7 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 3 0 4 3 4 7</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n" name="cube"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)");
  MeshReadOptions o;
  o.require_closed = true;
  EXPECT_TRUE(read_mesh_file(dae, o).combined().bounds().sizes().isApprox(Eigen::Vector3d::Constant(0.05), 1e-6));
  MeshReadOptions mm = o;
  mm.units = "mm";
  mm.scale = length_unit_scale("mm");
  EXPECT_THAT(garrt::test::message_of([&] { read_mesh_file(dae, mm); }),
              HasSubstr("units 'mm': a COLLADA file is read in metres (its <unit> is applied), so units must be m"));
  // Debian's cube declares centimetres: 1 m across, over a 0.5 m limit; drawn in cm it is 1 cm.
  MeshReadOptions small = o;
  small.max_extent = 0.5;
  EXPECT_THAT(garrt::test::message_of([&] { read_mesh_file("/usr/share/assimp/models/Collada/cube_triangulate.dae", small); }),
              HasSubstr("mesh is 1 m across in units 'm' (allowed 0.001 to 0.5 m): is it drawn in cm? (set scale: 0.01)"));
}

// Files of Debian's assimp-testmodels that crashed the reader: RAW files (assimp hands back a null
// child node: segmentation fault) and invalid/OutOfMemory.off (16 GB and 25 s for the 3.5e11
// vertices its 309 bytes declare, then assimp's own assertion in its Triangulate step: abort).
// Now bad input with the file's name, like every other unreadable mesh.
TEST(MeshFile, AssimpScenesThatCrashedTheReaderAreRefused) {
  for (const char* file : {"/usr/share/assimp/models/RAW/WithColor.raw", "/usr/share/assimp/models/RAW/WithTexture.raw",
                           "/usr/share/assimp/models/invalid/OutOfMemory.off"}) {
    ASSERT_TRUE(std::filesystem::exists(file)) << file << " missing: install assimp-testmodels (scripts/install-deps)";
    MeshReadOptions o;
    o.require_closed = true;
    try {
      read_mesh_file(file, o);
      ADD_FAILURE() << file << ": no error";
    } catch (const ParseError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string(file) + ": ")) << file;
    }
  }
  EXPECT_THAT(message_of([] { read_mesh_file("/usr/share/assimp/models/invalid/OutOfMemory.off"); }),
              HasSubstr("declares 353535235358 vertices but is only 309 bytes long"));
  test::MeshDir dir;  // the same for a PLY header
  const auto ply = dir.text("lies.ply", "ply\nformat ascii 1.0\ncomment made up\nelement vertex 99999999999\n"
                                        "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n");
  EXPECT_THAT(message_of([&] { read_mesh_file(ply); }), HasSubstr("declares 99999999999 vertex elements but is only"));
}

// assimp's ValidateDataStructure step (tried first for the files above) also refused valid meshes:
// an STL with an empty solid beside the body, a light without a node. And a PLY comment's words
// are not element declarations.
TEST(MeshFile, EmptySolidsAndHeaderCommentsAreNoReasonToRefuse) {
  test::MeshDir dir;
  const auto cube = dir.write("cube.stl", {{"cube", tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)})}}, MeshFormat::kStlAscii);
  std::string text = test::slurp(cube) + "solid emptySolid\nendsolid emptySolid\n";
  MeshReadOptions o;
  o.require_closed = true;
  const LoadedMesh m = read_mesh_file(dir.text("cube_and_empty.stl", text), o);
  EXPECT_EQ(m.combined().triangles.size(), 12u);
  EXPECT_NO_THROW(read_mesh_file("/usr/share/assimp/models/STL/triangle_with_empty_solid.stl"));
  const auto ply = dir.write("cube.ply", {{"cube", tessellate(Box{Eigen::Vector3d(0.1, 0.1, 0.1)})}}, MeshFormat::kPly);
  std::string p = test::slurp(ply);
  p.insert(p.find('\n', p.find("format")) + 1, "comment element counts of the scan: element vertex 1000000\n");
  EXPECT_EQ(read_mesh_file(dir.text("commented.ply", p), o).combined().triangles.size(), 12u);
}

// A NaN or infinite coordinate was reported as "all 12 triangles are degenerate" or "not closed".
TEST(MeshFile, ANonFiniteVertexIsRefusedWithItsCoordinates) {
  test::MeshDir dir;
  std::string box = "v -25 -35 0\nv 25 -35 0\nv 25 35 0\nv -25 35 0\nv -25 -35 150\nv 25 -35 150\nv 25 35 150\n"
                    "v -25 35 150\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\n"
                    "f 3 8 7\nf 4 1 5\nf 4 5 8\n";
  MeshReadOptions mm;
  mm.scale = 0.001;
  mm.units = "mm";
  mm.require_closed = true;
  EXPECT_NO_THROW(read_mesh_file(dir.text("box.obj", box), mm));
  for (const char* bad : {"nan nan nan", "25 inf 150"}) {
    std::string text = box;
    text.replace(text.find("25 35 150"), 9, bad);
    const auto path = dir.text("bad.obj", text);
    const std::string msg = message_of([&] { read_mesh_file(path, mm); });
    // No number: assimp's vertex index is not the file's (an OBJ's 4th vertex was "vertex 6").
    EXPECT_THAT(msg, HasSubstr(path.string() + ": part 'bad': a vertex is not finite (")) << bad;
  }
}

// A closed box whose bottom has a T-junction sealed by a zero-area sliver: dropping the sliver opens
// the surface, and the message says that dropping is why.
TEST(MeshFile, NotClosedAfterDroppingDegenerateTrianglesSaysSo) {
  test::MeshDir dir;
  const auto path = dir.text("tjunction.obj",
                             "v -25 -35 0\nv 25 -35 0\nv 25 35 0\nv -25 35 0\nv -25 -35 150\nv 25 -35 150\nv 25 35 150\n"
                             "v -25 35 150\nv 0 -35 0\nf 1 3 9\nf 9 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                             "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\nf 1 9 2\n");
  MeshReadOptions mm;
  mm.scale = 0.001;
  mm.units = "mm";
  mm.require_closed = true;
  EXPECT_THAT(message_of([&] { read_mesh_file(path, mm); }),
              HasSubstr("is not closed after dropping its 1 degenerate triangles"));
}

// One part of several closed shells (a CAD export's solid): each box given by its centre, its
// sides and whether its triangles are reversed (inward normals).
struct ShellSpec {
  Eigen::Vector3d centre;
  double side;
  bool reversed;
};

TriangleMesh shells(const std::vector<ShellSpec>& specs) {
  TriangleMesh part;
  for (const auto& s : specs) {
    TriangleMesh box = tessellate(Box{Eigen::Vector3d::Constant(s.side)});
    if (s.reversed) {
      for (auto& t : box.triangles) std::swap(t[1], t[2]);
    }
    part.append(box, Eigen::Isometry3d(Eigen::Translation3d(s.centre)));
  }
  return part;
}

// The signed volume of triangles [12 k, 12 k + 12): shell k of shells(), whose triangles reading
// keeps in order.
double shell_volume(const TriangleMesh& m, std::size_t k) {
  TriangleMesh one;
  one.vertices = m.vertices;
  one.triangles.assign(m.triangles.begin() + static_cast<std::ptrdiff_t>(12 * k),
                       m.triangles.begin() + static_cast<std::ptrdiff_t>(12 * k + 12));
  return one.volume();
}

// Reads `part` as the one solid 'box' of an ASCII STL, closedness required.
LoadedMesh read_part(const test::MeshDir& dir, const TriangleMesh& part) {
  MeshReadOptions o;
  o.require_closed = true;
  return read_mesh_file(dir.write("shells.stl", {{"box", part}}, MeshFormat::kStlAscii), o);
}

// The sign of the whole part's volume decided its orientation: a small inverted box beside a
// larger good one was left inverted, silently (garrt-graspmap found no grasps on it).
TEST(MeshFile, ASmallerInvertedShellBesideAGoodOneIsTurned) {
  test::MeshDir dir;
  const LoadedMesh m = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.2, 0, 0}, 0.05, true}}));
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 1), 1.25e-4, 1e-9);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0], "part 'box': 1 of 2 shells had inward normals: turned inside out");
}

// And the larger inverted box turned the whole part, the good small box with it.
TEST(MeshFile, ALargerInvertedShellIsTurnedAlone) {
  test::MeshDir dir;
  const LoadedMesh m = read_part(dir, shells({{{0, 0, 0}, 0.1, true}, {{0.2, 0, 0}, 0.05, false}}));
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 1), 1.25e-4, 1e-9);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0], "part 'box': 1 of 2 shells had inward normals: turned inside out");
}

TEST(MeshFile, GoodShellsAreLeftAlone) {
  test::MeshDir dir;
  const LoadedMesh m = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.2, 0, 0}, 0.05, false}}));
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(m.parts[0].mesh, 1), 1.25e-4, 1e-9);
  EXPECT_TRUE(m.repairs.empty());
  // Every shell inverted: each is turned, and the message counts them.
  const LoadedMesh all = read_part(dir, shells({{{0, 0, 0}, 0.1, true}, {{0.2, 0, 0}, 0.05, true}}));
  EXPECT_NEAR(all.parts[0].mesh.volume(), 1.125e-3, 1e-9);
  ASSERT_EQ(all.repairs.size(), 1u);
  EXPECT_EQ(all.repairs[0], "part 'box': 2 of 2 shells had inward normals: turned inside out");
}

// A hollow box: the cavity's shell lies inside the outer one, and its normals point into the
// cavity (out of the material), so its own volume is negative by design.
TEST(MeshFile, AHollowBoxsCavityIsOrientedTheOtherWay) {
  test::MeshDir dir;
  const LoadedMesh good = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.01, 0, 0}, 0.05, true}}));
  EXPECT_NEAR(shell_volume(good.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(good.parts[0].mesh, 1), -1.25e-4, 1e-9);
  EXPECT_TRUE(good.repairs.empty());

  const LoadedMesh cavity = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.01, 0, 0}, 0.05, false}}));
  EXPECT_NEAR(shell_volume(cavity.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(cavity.parts[0].mesh, 1), -1.25e-4, 1e-9);
  ASSERT_EQ(cavity.repairs.size(), 1u);
  EXPECT_EQ(cavity.repairs[0], "part 'box': 1 of 2 shells had inward normals: turned inside out");

  // The whole hollow box inside out: both shells turned, the enclosed volume positive again.
  const LoadedMesh inverted = read_part(dir, shells({{{0, 0, 0}, 0.1, true}, {{0.01, 0, 0}, 0.05, false}}));
  EXPECT_NEAR(inverted.parts[0].mesh.volume(), 1e-3 - 1.25e-4, 1e-9);
  ASSERT_EQ(inverted.repairs.size(), 1u);
  EXPECT_EQ(inverted.repairs[0], "part 'box': 2 of 2 shells had inward normals: turned inside out");
}

// A solid inside a cavity (a die in a hollow box, nesting depth 2) points outwards again, and
// shells sharing only a corner vertex (welded into one) are still separate shells.
TEST(MeshFile, ASolidInACavityAndShellsTouchingAtACornerAreJudgedEachByItsOwn) {
  test::MeshDir dir;
  const LoadedMesh nested =
      read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0, 0, 0}, 0.06, true}, {{0, 0, 0}, 0.02, true}}));
  EXPECT_NEAR(shell_volume(nested.parts[0].mesh, 1), -2.16e-4, 1e-9);
  EXPECT_NEAR(shell_volume(nested.parts[0].mesh, 2), 8e-6, 1e-9);
  ASSERT_EQ(nested.repairs.size(), 1u);
  EXPECT_EQ(nested.repairs[0], "part 'box': 1 of 3 shells had inward normals: turned inside out");

  const LoadedMesh corner = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.1, 0.1, 0.1}, 0.1, true}}));
  EXPECT_NEAR(shell_volume(corner.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(corner.parts[0].mesh, 1), 1e-3, 1e-9);
  ASSERT_EQ(corner.repairs.size(), 1u);
  EXPECT_EQ(corner.repairs[0], "part 'box': 1 of 2 shells had inward normals: turned inside out");
}

// A body standing on another (a CAD assembly's stacked bodies): the upper box's bottom corners lie
// on the lower box's top face, where a winding number is 0 or 1 by the rounding, so they do not
// decide whether it is inside.
TEST(MeshFile, ABodyStandingOnAnotherIsNotACavity) {
  test::MeshDir dir;
  const LoadedMesh good = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.01, 0.01, 0.07}, 0.04, false}}));
  EXPECT_NEAR(shell_volume(good.parts[0].mesh, 1), 6.4e-5, 1e-9);
  EXPECT_TRUE(good.repairs.empty());
  const LoadedMesh inverted = read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0.01, 0.01, 0.07}, 0.04, true}}));
  EXPECT_NEAR(shell_volume(inverted.parts[0].mesh, 0), 1e-3, 1e-9);
  EXPECT_NEAR(shell_volume(inverted.parts[0].mesh, 1), 6.4e-5, 1e-9);
  ASSERT_EQ(inverted.repairs.size(), 1u);
  EXPECT_EQ(inverted.repairs[0], "part 'box': 1 of 2 shells had inward normals: turned inside out");
  // And the lower one on the upper: the lower box's top face holds none of the upper box's vertices.
  const LoadedMesh under = read_part(dir, shells({{{0.01, 0.01, 0.07}, 0.04, false}, {{0, 0, 0}, 0.1, true}}));
  EXPECT_NEAR(shell_volume(under.parts[0].mesh, 1), 1e-3, 1e-9);
  ASSERT_EQ(under.repairs.size(), 1u);
  // A die resting on a cavity's floor is inside the cavity all the same (nesting depth 2).
  const LoadedMesh die =
      read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0, 0, 0}, 0.06, true}, {{0, 0, -0.02}, 0.02, true}}));
  EXPECT_NEAR(shell_volume(die.parts[0].mesh, 1), -2.16e-4, 1e-9);
  EXPECT_NEAR(shell_volume(die.parts[0].mesh, 2), 8e-6, 1e-9);
  ASSERT_EQ(die.repairs.size(), 1u);
  EXPECT_EQ(die.repairs[0], "part 'box': 1 of 3 shells had inward normals: turned inside out");
}

// A die resting on a cavity's floor, a hair below or above it as a float32 STL's noise leaves it:
// still a body inside the cavity. Judged at its first vertex off the cavity's surface (a bottom
// corner, just outside the cavity) after an exact bounds test, it was turned inside out.
TEST(MeshFile, ADieOnACavityFloorWithFloatNoiseStaysABodyInTheCavity) {
  test::MeshDir dir;
  for (const double offset_mm : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) {
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.011, -0.007)}) {
      for (const bool reversed : {false, true}) {
        SCOPED_TRACE(testing::Message() << "offset " << offset_mm << " mm at " << xy.transpose() << (reversed ? " reversed" : ""));
        // Outer half-size 50 mm, cavity 30 mm, a 5 mm die whose bottom is offset from the floor.
        const Eigen::Vector3d die(xy.x(), xy.y(), -0.03 + 0.0025 + offset_mm * 1e-3);
        const LoadedMesh m =
            read_part(dir, shells({{{0, 0, 0}, 0.1, false}, {{0, 0, 0}, 0.06, true}, {die, 0.005, reversed}}));
        EXPECT_NEAR(shell_volume(m.parts[0].mesh, 0), 1e-3, 1e-9);
        EXPECT_NEAR(shell_volume(m.parts[0].mesh, 1), -2.16e-4, 1e-9);
        EXPECT_NEAR(shell_volume(m.parts[0].mesh, 2), 1.25e-7, 1e-10);
        EXPECT_EQ(m.repairs.size(), reversed ? 1u : 0u);
      }
    }
  }
}

// A cube of side `side` about the origin, each face split into n x n squares of two triangles,
// outward normals: an outer shell of many triangles, whose edges rays from a lattice can graze.
TriangleMesh split_cube(double side, int n) {
  TriangleMesh m;
  const double h = side / 2, step = side / n;
  for (int a = 0; a < 3; ++a) {
    for (const double s : {1.0, -1.0}) {
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[a] = s * h;
          p[(a + 1) % 3] = -h + i * step;
          p[(a + 2) % 3] = -h + j * step;
          m.vertices.push_back(p);
        }
      }
      auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * (n + 1) + j); };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          std::array<std::array<std::uint32_t, 3>, 2> t{{{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                                                        {at(i, j), at(i + 1, j + 1), at(i, j + 1)}}};
          for (auto& f : t) {
            if (s < 0) std::swap(f[1], f[2]);
            m.triangles.push_back(f);
          }
        }
      }
    }
  }
  return m;
}

// The signed volume of `count` triangles from `first`.
double range_volume(const TriangleMesh& m, std::size_t first, std::size_t count) {
  TriangleMesh one;
  one.vertices = m.vertices;
  one.triangles.assign(m.triangles.begin() + static_cast<std::ptrdiff_t>(first),
                       m.triangles.begin() + static_cast<std::ptrdiff_t>(first + count));
  return one.volume();
}

// Many cavities in one finely split body, a few of them inverted: exactly those are turned. The
// last cavity's corners lie on the outer faces' lattice, so every axis ray from them grazes an edge.
TEST(MeshFile, ManyCavitiesAreJudgedEachAndOnlyTheInvertedOnesTurned) {
  test::MeshDir dir;
  TriangleMesh part = split_cube(0.1, 20);
  const std::size_t outer = part.triangles.size();
  std::vector<ShellSpec> cavities;
  const double xs[] = {-0.03, -0.015, 0.0, 0.015, 0.03};
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d c(xs[k % 5], xs[(k / 5) % 5], -0.035 + 0.01 * (k / 25));
    cavities.push_back({c, 0.004, !(k == 0 || k == 77 || k == 199)});
  }
  cavities.push_back({{0.04, 0.04, 0.04}, 0.01, true});
  part.append(shells(cavities));
  const LoadedMesh m = read_part(dir, part);
  EXPECT_NEAR(range_volume(m.parts[0].mesh, 0, outer), 1e-3, 1e-9);
  for (std::size_t k = 0; k < cavities.size(); ++k) {
    const double side = cavities[k].side;
    EXPECT_NEAR(range_volume(m.parts[0].mesh, outer + 12 * k, 12), -side * side * side, 1e-12) << "cavity " << k;
  }
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0], "part 'box': 3 of 202 shells had inward normals: turned inside out");
}

TEST(MeshFile, FormatFromTheFileName) {
  EXPECT_EQ(mesh_format_for("a.STL"), MeshFormat::kStlAscii);
  EXPECT_EQ(mesh_format_for("a.stl", true), MeshFormat::kStlBinary);
  EXPECT_EQ(mesh_format_for("a.obj"), MeshFormat::kObj);
  EXPECT_EQ(mesh_format_for("a.ply"), MeshFormat::kPly);
  EXPECT_THROW(mesh_format_for("a.dae"), InvalidArgument);
  EXPECT_EQ(length_unit_scale("mm"), 0.001);
  EXPECT_EQ(length_unit_scale("inch"), 0.0);
}

}  // namespace
}  // namespace garrt::shape
