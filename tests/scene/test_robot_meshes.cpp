// A robot whose arm links are URDF <mesh> collision geometry: the UP6 with each arm primitive
// written as a mesh file (boxes exactly, cylinders as inscribed 32-gon prisms), in the box scene
// (mesh object and mesh post) and env4. A mesh inside its primitive: the meshed arm collides only
// where the primitive arm does, and nearly everywhere it does (FCL checks meshes as surfaces: a
// shape wholly inside a link is the difference); the sphere broad phase never says free where FCL
// finds the meshed arm in collision; the mesh files are inputs of the scene.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <optional>
#include <sstream>

#include "garrt/error.hpp"
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/scene/sphere_checker.hpp"
#include "garrt/shape/mesh_file.hpp"
#include "robot/robot_test_util.hpp"

namespace garrt::scene {
namespace {

#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr int kConfigurations = 1000;
#else
constexpr int kConfigurations = 20000;
#endif

/// The text between `open` and the next `close` after `from`, and where it ends; npos when absent.
std::string between(const std::string& s, const std::string& open, const std::string& close, std::size_t& at) {
  const std::size_t a = s.find(open, at);
  if (a == std::string::npos) return at = std::string::npos, std::string();
  const std::size_t b = s.find(close, a + open.size());
  at = b + close.size();
  return s.substr(a + open.size(), b - a - open.size());
}

/// The geometry of one URDF line's <collision> primitive (a box or a cylinder), if it has one.
std::optional<shape::Geometry> collision_primitive(const std::string& line, std::string& element) {
  std::size_t at = line.find("<collision>");
  if (at == std::string::npos) return std::nullopt;
  std::size_t from = at;
  if (const std::string size = between(line, "<box size=\"", "\"", from); from != std::string::npos) {
    element = "<box size=\"" + size + "\"/>";
    std::istringstream words(size);
    Eigen::Vector3d v;
    words >> v.x() >> v.y() >> v.z();
    return shape::Geometry{shape::Box{v}};
  }
  from = at;
  const std::string radius = between(line, "<cylinder radius=\"", "\"", from);
  if (from == std::string::npos) return std::nullopt;
  const std::string length = between(line, " length=\"", "\"", from);
  element = "<cylinder radius=\"" + radius + "\" length=\"" + length + "\"/>";
  return shape::Geometry{shape::Cylinder{std::stod(radius), std::stod(length)}};
}

/// The UP6 URDF with every arm <collision> primitive (not the gripper's, whose boxes the gripper
/// file checks) replaced by a mesh file `meshes/arm_K.stl` written beside it. (String search, not
/// std::regex: GCC 12's regex warns of uninitialised members under the sanitizers.)
std::string meshed_up6(const test::TempDir& dir) {
  std::filesystem::create_directories(dir.path() / "meshes");
  std::string out;
  int k = 0;
  std::istringstream lines(test::read_text(test::up6_urdf()));
  for (std::string line; std::getline(lines, line);) {
    const bool gripper = line.find("0.046 0.15 0.07") != std::string::npos || line.find("0.02 0.012 0.09") != std::string::npos;
    std::string element;
    const auto g = gripper ? std::nullopt : collision_primitive(line, element);
    if (g) {
      const std::string name = "meshes/arm_" + std::to_string(k++) + ".stl";
      std::ofstream stl(dir.path() / name, std::ios::binary);
      shape::write_mesh(stl, {{"part", shape::tessellate(*g, 32)}}, shape::MeshFormat::kStlBinary);
      line.replace(line.find(element), element.size(), "<mesh filename=\"" + name + "\"/>");
    }
    out += line + "\n";
  }
  EXPECT_EQ(k, 10);  // the arm's ten primitives
  return dir.write("up6_meshes.urdf", out);
}

/// `text` with every "../" made absolute (GARRT_DATA_DIR/) and `meshes/` of the obstacles too.
std::string absolute_paths(std::string text) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"../", std::string(GARRT_DATA_DIR) + "/"},
                                 {"mesh: meshes/", "mesh: " + std::string(GARRT_DATA_DIR) + "/scenes/meshes/"}}) {
    for (std::size_t p = 0; (p = text.find(from, p)) != std::string::npos; p += to.size()) text.replace(p, from.size(), to);
  }
  return text;
}

/// A shipped scene with its paths made absolute and its URDF replaced by `urdf`.
Scene scene_with(const test::TempDir& dir, const std::string& name, const std::string& urdf) {
  std::string text = test::read_text(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
  text = absolute_paths(test::replaced(text, "../robots/up6/up6.urdf", urdf));
  return load_scene(dir.write(name + "_meshes.yaml", text));
}

TEST(RobotMeshes, TheMeshedArmCollidesWhereThePrimitiveArmDoes) {
  const test::TempDir dir("robot_meshes");
  const std::string urdf = meshed_up6(dir);
  for (const char* name : {"box1", "env4"}) {
    const Scene prim = load_scene(std::string(GARRT_DATA_DIR) + "/scenes/" + name + ".yaml");
    const Scene meshed = scene_with(dir, name, urdf);
    ASSERT_EQ(meshed.robot.mesh_files().size(), 10u);
    CollisionWorld wp(prim), wm(meshed);
    SphereChecker broad(wm);
    std::mt19937_64 rng(3);
    const Eigen::VectorXd lo = prim.robot.lower_limits(), hi = prim.robot.upper_limits();
    Eigen::VectorXd q(6);
    long both = 0, prim_only = 0, mesh_only = 0, wrong_free = 0, cleared = 0;
    for (int s = 0; s < kConfigurations; ++s) {
      for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      const bool p = wp.in_collision(q), m = wm.in_collision(q);
      both += p && m;
      prim_only += p && !m;
      mesh_only += m && !p;
      const BroadVerdict v = broad.classify(q);
      wrong_free += m && v == BroadVerdict::kFree;
      cleared += v == BroadVerdict::kFree;
    }
    std::printf("%s: %d states: both in collision %ld, primitive arm only %ld, meshed arm only %ld; broad phase free %ld, "
                "free where FCL collides %ld\n",
                name, kConfigurations, both, prim_only, mesh_only, cleared, wrong_free);
    EXPECT_EQ(mesh_only, 0) << name;
    EXPECT_EQ(wrong_free, 0) << name;
    EXPECT_GT(both, kConfigurations / 10) << name;                 // not hollow: many collisions
    EXPECT_LT(prim_only, (both + prim_only) / 50 + 5) << name;     // containment is rare
    EXPECT_GT(cleared, kConfigurations / 10) << name;              // the broad phase still clears states
    // The start of the scene is free either way.
    EXPECT_FALSE(wm.in_collision(meshed.start)) << name;
  }
}

TEST(RobotMeshes, TheMeshFilesAreInputsOfTheScene) {
  const test::TempDir dir("robot_meshes_inputs");
  const Scene meshed = scene_with(dir, "env1", meshed_up6(dir));
  int listed = 0;
  for (const auto& [what, file] : scene_files(meshed)) {
    if (what == "mesh file of robot.urdf") {
      ++listed;
      EXPECT_TRUE(std::filesystem::exists(file)) << file;
    }
  }
  EXPECT_EQ(listed, 10);
}

TEST(RobotMeshes, PaddingIsRefusedWithMeshLinksAndPackagesAreFolders) {
  const test::TempDir dir("robot_meshes_padding");
  const std::string urdf = meshed_up6(dir);
  std::string text = test::read_text(std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml");
  text = absolute_paths(test::replaced(text, "../robots/up6/up6.urdf", urdf));
  const std::string padded = dir.write("padded.yaml", text + "collision: { padding: 0.01 }\n");
  try {
    load_scene(padded);
    ADD_FAILURE() << "padding accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("padded.yaml:26: collision.padding: a padding needs primitive links"), std::string::npos)
        << e.what();
  }
  const std::string packages = dir.write("packages.yaml", test::replaced(text, "  tip: tcp\n", "  tip: tcp\n  packages: [nowhere]\n"));
  try {
    load_scene(packages);
    ADD_FAILURE() << "a missing package folder accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("packages.yaml:11: robot.packages[0]: " + (dir.path() / "nowhere").string() + ": not a folder"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace garrt::scene
