// Mesh objects: the object YAML, the measure on a closed box and a cylinder whose antipodal grasps
// are known analytically, antipodal sampling (the map contains those grasps, graded >= 0.9), grasps
// across a side wider than the opening graded 0, the same map from STL ASCII/binary, OBJ and PLY, and
// the same map whatever the thread count.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "garrt/error.hpp"
#include "garrt/grasp/graspmap.hpp"
#include "garrt/grasp/object.hpp"
#include "garrt/io/pose_csv.hpp"
#include "robot/robot_test_util.hpp"
#include "shape/mesh_test_util.hpp"

namespace garrt::grasp {
namespace {

using ::testing::HasSubstr;

const Gripper& gripper() {
  static const Gripper g = read_gripper(test::up6_gripper());
  return g;
}

// A TCP pose: closing axis y, approach a (both unit, orthogonal), at p.
Eigen::Isometry3d tcp(const Eigen::Vector3d& y, const Eigen::Vector3d& a, const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = y.cross(a);
  t.linear().col(1) = y;
  t.linear().col(2) = a;
  t.translation() = p;
  return t;
}

std::string object_yaml(const std::string& mesh, const std::string& extra = "") {
  return "format: garrt-object\nversion: 1\ntype: mesh\nname: test object\nmesh: " + mesh + "\n" + extra;
}

MeshObject box_object(const test::MeshDir& dir, shape::MeshFormat format = shape::MeshFormat::kStlBinary,
                      const std::string& file = "box.stl") {
  // 50 x 70 x 150 mm, written in mm.
  dir.write(file, {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)})}}, format);
  return read_object(dir.text(file + ".yaml", object_yaml(file, "units: mm\n"))).mesh_object();
}

TEST(MeshObject, ReadsUnitsFrameAndRegions) {
  test::MeshDir dir;
  dir.write("box.obj", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(5, 7, 15)})}}, shape::MeshFormat::kObj);
  const ObjectModel o = read_object(dir.text("o.yaml", object_yaml("box.obj", "units: cm\nframe: { xyz: [0, 0, -7.5], rpy: [0, 0, 90] }\n")));
  ASSERT_FALSE(o.is_mug());
  EXPECT_EQ(o.name(), "test object");
  EXPECT_EQ(o.type(), "mesh");
  const Eigen::AlignedBox3d b = o.bounds();  // the frame's origin at the bottom face, x along the file's y
  EXPECT_NEAR(b.min().z(), 0.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 0.15, 1e-9);
  EXPECT_NEAR(b.max().x(), 0.035, 1e-9);
  EXPECT_NEAR(b.max().y(), 0.025, 1e-9);
  const MeshObject& m = o.mesh_object();
  ASSERT_EQ(m.triangle_region.size(), 12u);
  std::set<std::string> regions;
  for (int r : m.triangle_region) regions.insert(m.region_names[static_cast<std::size_t>(r)]);
  EXPECT_EQ(regions, (std::set<std::string>{"+x", "-x", "+y", "-y", "+z", "-z"}));
  EXPECT_THROW(o.mug(), InvalidArgument);
  EXPECT_TRUE(read_object(test::mug_yaml()).is_mug());
}

TEST(MeshObject, ScaleMultipliesTheUnitsAndTheFrame) {
  test::MeshDir dir;
  dir.write("box.obj", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(1, 1.4, 3)})}}, shape::MeshFormat::kObj);
  // A model drawn 5 times too small in cm: 5 x 7 x 15 cm; the frame's xyz is in file coordinates.
  const ObjectModel o = read_object(dir.text("o.yaml", object_yaml("box.obj", "units: cm\nscale: 5\nframe: { xyz: [0, 0, -1.5] }\n")));
  const Eigen::AlignedBox3d b = o.bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 0.15, 1e-9);
  EXPECT_NEAR(b.max().x(), 0.025, 1e-9);
  EXPECT_NEAR(b.max().y(), 0.035, 1e-9);
}

using test::message_of;

TEST(MeshObject, BadScaleNamesTheFieldAndSizeMessagesNameTheScale) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)})}}, shape::MeshFormat::kStlAscii);
  for (const char* bad : {"0", "-2", ".nan", "big"}) {
    const auto y = dir.text("scale.yaml", object_yaml("box.stl", std::string("units: mm\nscale: ") + bad + "\n"));
    EXPECT_THAT(message_of([&] { read_object(y); }), HasSubstr(y.string() + ":7: scale: ")) << bad;
  }
  const auto y = dir.text("huge.yaml", object_yaml("box.stl", "units: mm\nscale: 100\n"));  // 15 m
  EXPECT_THAT(message_of([&] { read_object(y); }), HasSubstr("mesh is 15 m across in units 'mm' and scale 100 (allowed 0.005 to 2 m)"));
}

TEST(MeshObject, BadObjectFilesNameFileLineAndField) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)})}}, shape::MeshFormat::kStlAscii);
  const auto y1 = dir.text("units.yaml", object_yaml("box.stl", "units: inch\n"));
  EXPECT_THAT(message_of([&] { read_object(y1); }), HasSubstr(y1.string() + ":6: units: must be m, cm or mm, got 'inch'"));
  const auto y2 = dir.text("missing.yaml", object_yaml("nowhere.stl"));
  EXPECT_THAT(message_of([&] { read_object(y2); }), HasSubstr(y2.string() + ":5: mesh: "));
  EXPECT_THAT(message_of([&] { read_object(y2); }), HasSubstr("nowhere.stl: mesh file does not exist"));
  const auto y3 = dir.text("size.yaml", object_yaml("box.stl"));  // 150 "m"
  EXPECT_THAT(message_of([&] { read_object(y3); }), HasSubstr("box.stl: mesh is 150 m across in units 'm' (allowed 0.005 to 2 m): are its units mm? (set units: mm)"));
  const auto y4 = dir.text("type.yaml", "format: garrt-object\nversion: 1\ntype: teapot\n");
  EXPECT_THAT(message_of([&] { read_object(y4); }), HasSubstr(":3: type: unsupported object type 'teapot' (supported: mug, mesh)"));
  shape::TriangleMesh open = shape::tessellate(shape::Box{Eigen::Vector3d(0.05, 0.05, 0.05)});
  open.triangles.resize(10);
  dir.write("open.ply", {{"open", open}}, shape::MeshFormat::kPly);
  const auto y5 = dir.text("open.yaml", object_yaml("open.ply"));
  EXPECT_THAT(message_of([&] { read_object(y5); }), HasSubstr("is not closed"));
  const auto y6 = dir.text("key.yaml", object_yaml("box.stl", "colour: red\n"));
  EXPECT_THAT(message_of([&] { read_object(y6); }), HasSubstr(":6: colour: unknown field"));
}

// A name goes into the map's `#` comment line: a YAML block scalar (`name: |`) ends in a newline,
// which ended the comment, and the next header line was read as the CSV header.
TEST(MeshObject, ANameWithAControlCharacterIsRefused) {
  test::MeshDir dir;
  dir.write("box.stl", {{"box", shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)})}}, shape::MeshFormat::kStlAscii);
  const auto y = dir.text("n.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: box.stl\nunits: mm\nname: |\n  my box\n");
  EXPECT_THAT(message_of([&] { read_object(y); }), HasSubstr(y.string() + ":6: name: a name must be one line without control characters"));
  const auto ok = dir.text("ok.yaml", object_yaml("box.stl", "units: mm\n"));
  EXPECT_EQ(read_object(ok).name(), "test object");
}

// Region names are grasp types "a/b": a part named "none" (the type of quality 0) or with a '/'
// gets another region name, said in the repairs.
TEST(MeshObject, PartNamesThatClashWithGraspTypesAreRenamed) {
  test::MeshDir dir;
  shape::TriangleMesh far = shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)});
  for (auto& v : far.vertices) v.x() += 200;
  dir.write("p.obj", {{"none", shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)})}, {"a/b", far}}, shape::MeshFormat::kObj);
  const MeshObject m = read_object(dir.text("p.yaml", object_yaml("p.obj", "units: mm\n"))).mesh_object();
  EXPECT_EQ(m.part_names, (std::vector<std::string>{"none", "a/b"}));
  EXPECT_EQ(m.region_names, (std::vector<std::string>{"part", "a_b"}));
  ASSERT_EQ(m.repairs.size(), 2u);
  EXPECT_THAT(m.repairs[0], HasSubstr("part 'none' is grasp type region 'part'"));
  EXPECT_THAT(m.repairs[1], HasSubstr("part 'a/b' is grasp type region 'a_b'"));
}

// A map with no candidate (an object too large for the gripper) keeps the header of a map.
TEST(MeshGrasp, AnEmptyMapKeepsItsQualityColumn) {
  io::PoseTable t = to_pose_table({});
  std::ostringstream os;
  io::write_pose_csv(os, t);
  EXPECT_EQ(os.str(), "x,y,z,qw,qx,qy,qz,quality,type\n");
  const io::PoseTable back = io::parse_pose_csv(os.str(), "m.csv");
  EXPECT_TRUE(back.quality_column);
  std::ostringstream again;
  io::write_pose_csv(again, back);
  EXPECT_EQ(again.str(), os.str());
}

TEST(MeshGrasp, BoxAnalyticGraspsGradeHighAndTheLongSideZero) {
  test::MeshDir dir;
  const GraspQuality q(box_object(dir), gripper());
  // Across x (50 mm) from +y, across y (70 mm) from +x: antipodal face pairs, centred on the TCP.
  const GraspGrade gx = q.grade(tcp(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero()));
  EXPECT_GE(gx.quality, 0.9) << gx.reason;
  EXPECT_NEAR(gx.antipodal, 1.0, 1e-12);
  EXPECT_NEAR(gx.closed_opening, 0.05, 1e-6);
  EXPECT_EQ(type_text(gx), "+x/-x");
  const GraspGrade gy = q.grade(tcp(Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()));
  EXPECT_GE(gy.quality, 0.9) << gy.reason;
  EXPECT_NEAR(gy.closed_opening, 0.07, 1e-6);
  EXPECT_EQ(type_text(gy), "+y/-y");
  // Across z (150 mm > the 100 mm opening): the open fingers are inside the box.
  const GraspGrade gz = q.grade(tcp(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()));
  EXPECT_EQ(gz.quality, 0.0);
  EXPECT_EQ(gz.reason, "open gripper collides with the object (finger)");
  // Far from the box: both jaws miss.
  EXPECT_EQ(q.grade(tcp(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d(0.5, 0, 0))).reason,
            "both jaws miss the object");
  // Closing 30 degrees off the face normal: outside the friction cone (atan 0.5 = 26.6 deg).
  const Eigen::Vector3d tilted(std::cos(0.5236), 0.0, std::sin(0.5236));
  EXPECT_EQ(q.grade(tcp(tilted, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero())).quality, 0.0);
}

// One STL solid of two bodies, the smaller (40 mm cube, 150 mm along x) written inside out: the
// whole solid's volume is positive, so it was left inside out and every grasp on it graded 0.
TEST(MeshGrasp, AnInvertedBodyBesideAGoodOneInOneSolidIsGraspable) {
  test::MeshDir dir;
  shape::TriangleMesh cube = shape::tessellate(shape::Box{Eigen::Vector3d(40, 40, 40)});
  for (auto& t : cube.triangles) std::swap(t[1], t[2]);
  shape::TriangleMesh solid = shape::tessellate(shape::Box{Eigen::Vector3d(50, 70, 150)});
  solid.append(cube, Eigen::Isometry3d(Eigen::Translation3d(150, 0, 0)));
  dir.write("two.stl", {{"box", solid}}, shape::MeshFormat::kStlAscii);
  const GraspQuality q(read_object(dir.text("two.yaml", object_yaml("two.stl", "units: mm\n"))).mesh_object(), gripper());
  const GraspGrade top = q.grade(tcp(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.15, 0, 0)));
  EXPECT_GE(top.quality, 0.9) << top.reason;
  EXPECT_NEAR(top.closed_opening, 0.04, 1e-6);
}

int closing_axis_count(const std::vector<GraspMapEntry>& map, const Eigen::Vector3d& axis, double min_quality) {
  int n = 0;
  for (const auto& e : map) {
    const double c = std::abs(e.object_T_tcp.linear().col(1).dot(axis));
    n += c > std::cos(2.0 * kPi / 180.0) && e.grade.quality >= min_quality;
  }
  return n;
}

TEST(MeshGrasp, BoxMapContainsTheFaceToFaceGrasps) {
  test::MeshDir dir;
  const GraspQuality q(box_object(dir), gripper());
  MeshGraspMapOptions o;
  o.surface_samples = 400;
  o.threads = 2;
  const auto map = generate_mesh_graspmap(q, o);
  ASSERT_GT(map.size(), 1000u);
  // Face pairs across x and y are in the map, graded >= 0.9; nothing closes across the 150 mm side.
  EXPECT_GT(closing_axis_count(map, Eigen::Vector3d::UnitX(), 0.9), 20);
  EXPECT_GT(closing_axis_count(map, Eigen::Vector3d::UnitY(), 0.9), 20);
  EXPECT_EQ(closing_axis_count(map, Eigen::Vector3d::UnitZ(), 0.0), 0);
  // Every candidate closes on two contacts inside the friction cone (the sampler's antipodal test),
  // and the good ones are named by the two faces.
  std::set<std::string> good_types;
  for (const auto& e : map) {
    if (e.grade.quality >= 0.9) good_types.insert(type_text(e.grade));
  }
  EXPECT_EQ(good_types, (std::set<std::string>{"+x/-x", "+y/-y"}));
}

TEST(MeshGrasp, CylinderAnalyticGraspsAcrossTheDiameter) {
  test::MeshDir dir;
  dir.write("cyl.ply", {{"cylinder", shape::tessellate(shape::Cylinder{0.03, 0.12}, 64)}}, shape::MeshFormat::kPly);
  const GraspQuality q(read_object(dir.text("c.yaml", object_yaml("cyl.ply"))), gripper());
  // Across a diameter, approaching radially at mid-height: quality >= 0.9 at every azimuth.
  for (int k = 0; k < 12; ++k) {
    const double phi = 2.0 * kPi * k / 12.0;
    const Eigen::Vector3d y(std::cos(phi), std::sin(phi), 0.0), a(-std::sin(phi), std::cos(phi), 0.0);
    const GraspGrade g = q.grade(tcp(y, a, Eigen::Vector3d::Zero()));
    EXPECT_GE(g.quality, 0.9) << "azimuth " << phi << ": " << g.reason;
    EXPECT_NEAR(g.closed_opening, 0.06, 0.0005);
  }
  // Along the axis (120 mm > the opening): 0.
  EXPECT_EQ(q.grade(tcp(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero())).quality, 0.0);
  MeshGraspMapOptions o;
  o.surface_samples = 300;
  const auto map = generate_mesh_graspmap(q, o);
  int across = 0;
  for (const auto& e : map) {
    const Eigen::Vector3d y = e.object_T_tcp.linear().col(1), p = e.object_T_tcp.translation();
    const bool diameter = std::abs(y.z()) < std::sin(2.0 * kPi / 180.0) && p.head<2>().norm() < 0.002;
    across += diameter && e.grade.quality >= 0.9;
    EXPECT_LT(std::abs(y.z()), 0.99) << "a pair along the axis";
  }
  EXPECT_GT(across, 20);
}

std::string map_csv(const GraspQuality& q, int threads) {
  MeshGraspMapOptions o;
  o.surface_samples = 150;
  o.rolls = 6;
  o.threads = threads;
  std::ostringstream os;
  io::write_pose_csv(os, to_pose_table(generate_mesh_graspmap(q, o)));
  return os.str();
}

TEST(MeshGrasp, SameMapFromEveryFormatAndThreadCount) {
  test::MeshDir dir;
  const std::string reference = map_csv(GraspQuality(box_object(dir, shape::MeshFormat::kStlAscii, "a.stl"), gripper()), 1);
  EXPECT_GT(std::count(reference.begin(), reference.end(), '\n'), 500);
  EXPECT_EQ(map_csv(GraspQuality(box_object(dir, shape::MeshFormat::kStlBinary, "b.stl"), gripper()), 1), reference);
  EXPECT_EQ(map_csv(GraspQuality(box_object(dir, shape::MeshFormat::kObj, "c.obj"), gripper()), 1), reference);
  EXPECT_EQ(map_csv(GraspQuality(box_object(dir, shape::MeshFormat::kPly, "d.ply"), gripper()), 1), reference);
  EXPECT_EQ(map_csv(GraspQuality(box_object(dir, shape::MeshFormat::kPly, "d.ply"), gripper()), 3), reference);
}

TEST(MeshGrasp, TheShippedMugMeshHasBodyAndHandle) {
  const ObjectModel o = read_object(std::string(GARRT_DATA_DIR) + "/objects/mug/mug_mesh.yaml");
  const MeshObject& m = o.mesh_object();
  EXPECT_EQ(m.part_names, (std::vector<std::string>{"body", "handle"}));
  const Mug mug = read_mug(test::mug_yaml());
  EXPECT_NEAR(shape::volume(m.collision_shapes()[0].geometry), mug.body_mesh_volume_expected(), 1e-7);
  // The mug's handle grasp from the mesh: both contacts on the handle.
  const GraspQuality q(o, gripper());
  const Eigen::Vector3d h = mug.handle_point(0.0);
  const GraspGrade g = q.grade(tcp(Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX(), h));
  EXPECT_GT(g.quality, 0.5) << g.reason;
  EXPECT_EQ(type_text(g), "handle");
}

}  // namespace
}  // namespace garrt::grasp
