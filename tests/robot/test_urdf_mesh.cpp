// URDF <mesh> collision geometry: file names (relative, file://, package://), scale, and the
// messages for a mesh that cannot be found or has an absurd size.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "garrt/error.hpp"
#include "garrt/robot/robot_model.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::robot {
namespace {

/// Writes a box mesh of full edges `size` (in the file's units) as binary STL at `path`.
void write_box_stl(const std::filesystem::path& path, const Eigen::Vector3d& size) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  shape::write_mesh(out, {{"box", shape::tessellate(shape::Box{size})}}, shape::MeshFormat::kStlBinary);
}

/// Two links on a revolute joint; link `b` has the given collision geometry (twice with `twice`).
std::string two_links(const std::string& geometry, bool twice = false) {
  const std::string c = "<collision><origin xyz=\"0 0 0.5\"/><geometry>" + geometry + "</geometry></collision>";
  return R"(<robot name="r">
  <link name="a"/>
  <link name="b">
    )" + c + (twice ? c : "") + R"(
  </link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>
)";
}

const shape::TriangleMesh& mesh_of(const RobotModel& m, std::size_t k = 0) {
  return std::get<shape::TriangleMesh>(m.links()[static_cast<std::size_t>(m.link_index("b"))].collision.at(k).geometry);
}

std::string load_error(const std::filesystem::path& urdf, const RobotModelOptions& o = {}) {
  try {
    RobotModel::load(urdf, o);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(UrdfMesh, ARelativeFileIsReadBesideTheUrdfWithItsScaleOnce) {
  const test::TempDir dir("urdf_mesh_rel");
  write_box_stl(dir.path() / "meshes" / "b.stl", Eigen::Vector3d(100, 200, 300));  // millimetres
  const std::string urdf = dir.write("r.urdf", two_links(R"(<mesh filename="meshes/b.stl" scale="0.001 0.002 0.001"/>)", true));
  const RobotModel m = RobotModel::load(urdf);
  const Eigen::AlignedBox3d b = mesh_of(m).bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(-0.05, -0.2, -0.15), 1e-6)) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(0.05, 0.2, 0.15), 1e-6)) << b.max().transpose();
  EXPECT_NEAR(mesh_of(m).volume(), 0.1 * 0.4 * 0.3, 1e-9);
  EXPECT_EQ(mesh_of(m, 1).triangles.size(), 12u);
  // The collision origin still places it.
  EXPECT_NEAR(m.links()[static_cast<std::size_t>(m.link_index("b"))].collision[0].pose.translation().z(), 0.5, 1e-15);
  ASSERT_EQ(m.mesh_files().size(), 1u);  // two <collision> elements, one file
  EXPECT_EQ(m.mesh_files()[0], std::filesystem::path(dir.path()) / "meshes/b.stl");
}

TEST(UrdfMesh, AMirroringScaleKeepsTheTrianglesOutward) {
  const test::TempDir dir("urdf_mesh_mirror");
  write_box_stl(dir.path() / "b.stl", Eigen::Vector3d(0.1, 0.2, 0.3));
  const RobotModel m = RobotModel::load(dir.write("r.urdf", two_links(R"(<mesh filename="b.stl" scale="1 -1 1"/>)")));
  EXPECT_NEAR(mesh_of(m).volume(), 0.006, 1e-9);  // positive: outward normals (float32 STL)
  EXPECT_TRUE(mesh_of(m).is_closed());
}

TEST(UrdfMesh, PackageUrisAreFoundAboveTheUrdfInTheOptionsAndInRosPackagePath) {
  const test::TempDir dir("urdf_mesh_pkg");
  // A ROS-style package: my_arm/urdf/arm.urdf names package://my_arm/meshes/b.stl.
  write_box_stl(dir.path() / "ws" / "my_arm" / "meshes" / "b.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  std::filesystem::create_directories(dir.path() / "ws" / "my_arm" / "urdf");
  const std::string text = two_links(R"(<mesh filename="package://my_arm/meshes/b.stl"/>)");
  const std::string in_package = dir.write("ws/my_arm/urdf/arm.urdf", text);
  EXPECT_EQ(RobotModel::load(in_package).mesh_files().at(0), dir.path() / "ws/my_arm/meshes/b.stl");

  // Elsewhere: not found, and the message says where it looked and what to do.
  const std::string elsewhere = dir.write("arm.urdf", text);
  ::unsetenv("ROS_PACKAGE_PATH");
  const std::string e = load_error(elsewhere);
  EXPECT_NE(e.find("arm.urdf:4: link 'b': collision: mesh: filename 'package://my_arm/meshes/b.stl': package 'my_arm' not "
                   "found (looked in and below: "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("robot.packages"), std::string::npos) << e;
  // Found through the options: a folder holding the package, or the package's own folder.
  RobotModelOptions o;
  o.package_dirs = {dir.path() / "ws"};
  EXPECT_EQ(RobotModel::load(elsewhere, o).mesh_files().at(0), dir.path() / "ws/my_arm/meshes/b.stl");
  o.package_dirs = {dir.path() / "ws" / "my_arm"};
  EXPECT_EQ(RobotModel::load(elsewhere, o).mesh_files().at(0), dir.path() / "ws/my_arm/meshes/b.stl");
  // And through ROS_PACKAGE_PATH.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir.path() / "ws").string()).c_str(), 1);
  EXPECT_EQ(RobotModel::load(elsewhere).mesh_files().at(0), dir.path() / "ws/my_arm/meshes/b.stl");
  ::unsetenv("ROS_PACKAGE_PATH");
}

TEST(UrdfMesh, PackagesAreFoundByTheirPackageXmlNameAndBelowTheFoldersGiven) {
  const test::TempDir dir("urdf_mesh_ros");
  // A repository folder holding packages (ws/src/vendor_repo/arm_meshes), the package's folder not
  // named after it: found by its package.xml, from ws/src, with or without a trailing slash.
  const std::filesystem::path pkg = dir.path() / "ws" / "src" / "vendor_repo" / "arm_meshes-main";
  write_box_stl(pkg / "meshes" / "b.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  dir.write("ws/src/vendor_repo/arm_meshes-main/package.xml", "<package format=\"2\">\n  <name> arm_meshes </name>\n</package>\n");
  const std::string urdf = dir.write("arm.urdf", two_links(R"(<mesh filename="package://arm_meshes/meshes/b.stl"/>)"));
  ::unsetenv("ROS_PACKAGE_PATH");
  for (const std::string folder : {"ws/src", "ws/src/", "ws/src/vendor_repo/arm_meshes-main/."}) {
    RobotModelOptions o;
    o.package_dirs = {dir.path() / folder};
    EXPECT_EQ(RobotModel::load(urdf, o).mesh_files().at(0), pkg / "meshes/b.stl") << folder;
  }
  // A FIFO named package.xml is not read (the search blocked on it), and a search from / ends.
  std::filesystem::create_directories(dir.path() / "ws2" / "other");
  ASSERT_EQ(::mkfifo((dir.path() / "ws2" / "other" / "package.xml").c_str(), 0600), 0);
  ::setenv("ROS_PACKAGE_PATH", "/", 1);
  RobotModelOptions fifo;
  fifo.package_dirs = {dir.path() / "ws2"};
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(load_error(urdf, fifo).find("package 'arm_meshes' not found"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  ::unsetenv("ROS_PACKAGE_PATH");
  // The package found, the file not: the message says where the package is.
  RobotModelOptions o;
  o.package_dirs = {dir.path() / "ws"};
  const std::string typo = dir.write("typo.urdf", two_links(R"(<mesh filename="package://arm_meshes/mesh/b.stl"/>)"));
  const std::string e = load_error(typo, o);
  EXPECT_NE(e.find((pkg / "mesh/b.stl").string() + ": does not exist (package 'arm_meshes' found at " + pkg.string() + ")"),
            std::string::npos)
      << e;
}

TEST(UrdfMesh, OneFileAtTwoScalesIsTwoMeshes) {
  const test::TempDir dir("urdf_mesh_scales");
  write_box_stl(dir.path() / "b.stl", Eigen::Vector3d(1e5, 1e5, 1e5));
  std::string text = two_links(R"(<mesh filename="b.stl" scale="1e-6 1e-6 1e-6"/>)", true);
  text.replace(text.rfind("1e-6 1e-6 1e-6"), 14, "1.4e-6 1e-6 1e-6");
  const RobotModel m = RobotModel::load(dir.write("r.urdf", text));
  EXPECT_NEAR(mesh_of(m, 0).bounds().sizes().x(), 0.1, 1e-9);
  EXPECT_NEAR(mesh_of(m, 1).bounds().sizes().x(), 0.14, 1e-9);
  EXPECT_EQ(m.mesh_files().size(), 1u);
}

TEST(UrdfMesh, FileUrisAreAbsolutePaths) {
  const test::TempDir dir("urdf_mesh_file");
  write_box_stl(dir.path() / "b.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  const std::string ok = dir.write("ok.urdf", two_links("<mesh filename=\"file://" + (dir.path() / "b.stl").string() + "\"/>"));
  EXPECT_EQ(RobotModel::load(ok).mesh_files().at(0), dir.path() / "b.stl");
  const std::string rel = dir.write("rel.urdf", two_links(R"(<mesh filename="file://b.stl"/>)"));
  EXPECT_NE(load_error(rel).find("rel.urdf:4: link 'b': collision: mesh: filename 'file://b.stl': a file:// name must be an absolute path"),
            std::string::npos)
      << load_error(rel);
}

TEST(UrdfMesh, AMeshThatCannotBeUsedIsRefusedAtItsLine) {
  const test::TempDir dir("urdf_mesh_bad");
  write_box_stl(dir.path() / "mm.stl", Eigen::Vector3d(100, 200, 300));
  write_box_stl(dir.path() / "m.stl", Eigen::Vector3d(0.1, 0.2, 0.3));
  std::filesystem::create_directories(dir.path() / "meshes");
  dir.write("junk.stl", "this is not a mesh\n");
  struct Case {
    std::string geometry, message;
  };
  const std::vector<Case> cases = {
      {R"(<mesh filename="none.stl"/>)", "collision: mesh: filename 'none.stl': " + (dir.path() / "none.stl").string() + ": does not exist"},
      {R"(<mesh filename="http://example.org/b.stl"/>)", "the URI scheme 'http://' is not supported"},
      {R"(<mesh filename="package://nopath"/>)", "not of the form package://NAME/path/to/file"},
      {R"(<mesh filename="mm.stl"/>)",
       "collision: mesh: " + (dir.path() / "mm.stl").string() +
           ": mesh is 300 m across after the URDF's scale (allowed 0.001 to 10 m): are its coordinates mm? "
           "(scale=\"0.001 0.001 0.001\"); or cm? (scale=\"0.01 0.01 0.01\")"},
      {R"(<mesh filename="m.stl" scale="0.001 0.001 0.001"/>)",
       "mesh is 0.0003 m across after the URDF's scale (allowed 0.001 to 10 m): is it scaled twice (a file in metres given a "
       "scale for millimetres)? (scale=\"1 1 1\")"},
      {R"(<mesh filename="m.stl" scale="1 1"/>)", "<mesh> scale: needs 3 numbers, got 2: '1 1'"},
      {R"(<mesh filename="m.stl" scale="1 nan 1"/>)", "<mesh> scale: not a finite number: 'nan'"},
      {R"(<mesh scale="1 1 1"/>)", "<mesh>: no filename attribute"},
      {R"(<mesh filename="package://dev/zero"/>)", "/dev/zero: not a regular file"},
      {R"(<mesh filename="meshes"/>)", "meshes: is a folder, not a mesh file"},
      {R"(<mesh filename="mm.stl" scale="0.001 0 0.001"/>)", "collision: mesh: scale: each factor finite, non-zero"},
      {R"(<mesh filename="junk.stl"/>)", "collision: mesh: " + (dir.path() / "junk.stl").string() + ": "},
      {R"(<mesh filename="/dev/zero"/>)", "filename '/dev/zero': /dev/zero: not a regular file"},
  };
  for (const auto& c : cases) {
    const std::string e = load_error(dir.write("r.urdf", two_links(c.geometry)));
    EXPECT_NE(e.find("r.urdf:4: link 'b': "), std::string::npos) << c.geometry << "\n" << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << c.geometry << "\n" << e;
  }
}

}  // namespace
}  // namespace garrt::robot
