// garrt-graspmap as a user runs it: a small map, its header and columns, determinism across
// thread counts, grading a user's poses, and exit status 2 on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "garrt/io/pose_csv.hpp"
#include "tool_test_util.hpp"

namespace garrt::grasp {
namespace {

class GarrtGraspmap : public garrt::testing::ToolTest {
 protected:
  std::string exe() const { return GARRT_GRASPMAP_EXE; }
  static std::string gripper() { return std::string(" --gripper ") + GARRT_DATA_DIR "/robots/up6/gripper.yaml"; }
  static std::string inputs() { return std::string("--object ") + GARRT_DATA_DIR "/objects/mug/mug.yaml" + gripper(); }
  static std::string small() { return " --approaches 60 --rolls 3 --standoffs 0 --targets 1,1,1 --seed 5"; }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(GarrtGraspmap, WritesAGradedMapWithHeaderAndSummary) {
  const auto r = run_tool(exe(), inputs() + small() + " --threads 1 -o " + path("map.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("quality>=0.7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("handle"), std::string::npos);
  const std::string text = slurp(dir_ / "map.csv");
  EXPECT_EQ(text.rfind("# Graspability map", 0), 0u);
  EXPECT_NE(text.find("# units: cm"), std::string::npos);
  EXPECT_NE(text.find("made by: garrt-graspmap"), std::string::npos);
  EXPECT_NE(text.find("\nx,y,z,qw,qx,qy,qz,quality,type\n"), std::string::npos);
  const io::PoseTable table = io::read_pose_csv(dir_ / "map.csv");
  ASSERT_GT(table.size(), 10u);
  ASSERT_TRUE(table.has_quality());
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string& type = table.extra_values[i][0];
    EXPECT_EQ(table.quality[i] == 0.0, type == "none") << i;
    // Positions in cm: every TCP is within 30 cm of the mug.
    EXPECT_LT(table.poses[i].position.norm(), 30.0);
  }
}

TEST_F(GarrtGraspmap, OutputDoesNotDependOnThreads) {
  ASSERT_EQ(run_tool(exe(), inputs() + small() + " --threads 1 -q -o " + path("a.csv")).code, 0);
  ASSERT_EQ(run_tool(exe(), inputs() + small() + " --threads 3 -q -o " + path("b.csv")).code, 0);
  const std::string a = slurp(dir_ / "a.csv"), b = slurp(dir_ / "b.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the files differ";
}

TEST_F(GarrtGraspmap, GradesGivenPosesAndReplacesTheirGrades) {
  // The handle grasp and a pose 30 cm away, in cm, with a stale quality and a label column.
  const std::string poses = write("poses.csv",
                                  "x,y,z,qw,qx,qy,qz,quality,label\n"
                                  "6.9,0,5,0.70710678118654752,0,-0.70710678118654752,0,0.1,handle\n"
                                  "-30,0,5,0.70710678118654752,0,-0.70710678118654752,0,0.9,far\n");
  const auto r = run_tool(exe(), inputs() + " --grade " + poses + " -o " + path("graded.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const io::PoseTable t = io::read_pose_csv(dir_ / "graded.csv");
  ASSERT_EQ(t.size(), 2u);
  ASSERT_EQ(t.extra_names, (std::vector<std::string>{"label", "type"}));
  EXPECT_EQ(t.extra_values[0][0], "handle");
  EXPECT_EQ(t.extra_values[1][1], "none");
  EXPECT_EQ(t.quality[1], 0.0);
  EXPECT_EQ(t.extra_values[0][1], "handle");
  EXPECT_GE(t.quality[0], 0.7);
}

TEST_F(GarrtGraspmap, DemonstrationsAroundCanonicalGraspsCarryTheirNames) {
  const std::string canonical = write("canonical.csv",
                                      "# two canonical grasps\nname,x,y,z,qw,qx,qy,qz\n"
                                      "handle,6.9,0,5,0.70710678118654752,0,-0.70710678118654752,0\n"
                                      "far,-30,0,5,1,0,0,0\n");
  const auto r = run_tool(exe(), inputs() + " --around " + canonical + " --per-pose 20 --jitter 0.3,3 --seed 4 -o " +
                                     path("demo.csv") + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const io::PoseTable t = io::read_pose_csv(dir_ / "demo.csv");
  ASSERT_EQ(t.size(), 40u);
  ASSERT_EQ(t.extra_names, (std::vector<std::string>{"name", "type"}));
  std::size_t good_handle = 0;
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_EQ(t.extra_values[i][0], i < 20 ? "handle" : "far");
    if (i < 20) {
      good_handle += t.quality[i] >= 0.7;
      EXPECT_LT((t.poses[i].position - Eigen::Vector3d(6.9, 0, 5)).norm(), 0.3 * 6.0);
    } else {
      EXPECT_EQ(t.quality[i], 0.0);
    }
  }
  EXPECT_GE(good_handle, 10u);
  EXPECT_EQ(slurp(dir_ / "demo.csv").find("--threads"), std::string::npos);
  // The same with 3 threads, byte for byte; --around and --grade exclude each other; a bad --jitter.
  ASSERT_EQ(run_tool(exe(), inputs() + " --around " + canonical + " --per-pose 20 --jitter 0.3,3 --seed 4 -q -o " +
                                path("demo3.csv") + " --threads 3").code, 0);
  EXPECT_TRUE(slurp(dir_ / "demo.csv") == slurp(dir_ / "demo3.csv"));
  EXPECT_EQ(run_tool(exe(), inputs() + " --around " + canonical + " --grade " + canonical + " -o " + path("x.csv")).code, 2);
  const auto bad = run_tool(exe(), inputs() + " --around " + canonical + " --jitter -1,3 -o " + path("x.csv"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--jitter"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.csv"));
}

TEST_F(GarrtGraspmap, BadInputExitsTwoAndNamesTheProblem) {
  auto r = run_tool(exe(), gripper() + " --object " + path("missing.yaml") + " -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
  r = run_tool(exe(), inputs() + " --elevation 60,10 -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("elevation"), std::string::npos) << r.err;
  r = run_tool(exe(), inputs() + " --rolls 0 -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  r = run_tool(exe(), inputs() + " --targets 1,2 -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  // Standoffs beyond 1 m are refused with the options, naming --standoffs (a C++ function's name
  // and "standoffs:" came from inside the work).
  r = run_tool(exe(), inputs() + " --standoffs 0,5 -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--standoffs"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("garrt::"), std::string::npos) << r.err;
  // The lattice's and the jitter's options are named as options (the library's field and function
  // names were printed: "garrt::grasp::graspmap_candidates: handle_cone_deg: must be in (0, 180]").
  const std::pair<std::string, std::string> named[] = {
      {" --handle-cone -5", "--handle-cone: must be in (0, 180]"}, {" --rim-cone 0", "--rim-cone: must be in (0, 180]"},
      {" --targets 0,0,0", "--targets: at least one target is needed"}, {" --targets -1,6,12", "--targets: must be >= 0"},
      {" --elevation 45,-45", "--elevation: need -90 <= min <= max <= 90"},
      {" --around " + std::string(GARRT_DATA_DIR) + "/objects/mug/canonical_grasps.csv --jitter 1e300,1",
       "--jitter: standard deviations must be >= 0 and at most 1e6"}};
  for (const auto& [args, message] : named) {
    r = run_tool(exe(), inputs() + args + " -o " + path("m.csv"));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("garrt::"), std::string::npos) << r.err;
  }
  // A gripper whose finger pads the measure cannot cover is named (was a bare library message).
  std::string big = slurp(std::string(GARRT_DATA_DIR) + "/robots/up6/gripper.yaml");
  big.replace(big.find("finger: [0.02, 0.012, 0.09]"), 27, "finger: [0.5, 0.012, 1.9]");
  const std::string big_gripper = write("big.yaml", big);
  r = run_tool(exe(), "--gripper " + big_gripper + " --object " + std::string(GARRT_DATA_DIR) + "/objects/mug/mug.yaml -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(big_gripper + ": the 0.5 x 1.9 m finger pad needs "), std::string::npos) << r.err;
  // The count is the grid's own: a 155 x 155 mm pad takes 63 x 63 = 3969 rays, within the 4096.
  big.replace(big.find("finger: [0.5, 0.012, 1.9]"), 25, "finger: [0.155, 0.012, 0.155]");
  r = run_tool(exe(), "--gripper " + write("g155.yaml", big) + " --object " + std::string(GARRT_DATA_DIR) +
                          "/objects/mug/mug.yaml --approaches 2 --handle-approaches 2 --rim-approaches 2 --rolls 2 -q -o " + path("ok.csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string bad = write("bad.csv", "x,y,z,qw,qx,qy,qz\n1,2,3,abc,0,0,0\n");
  r = run_tool(exe(), inputs() + " --grade " + bad + " -o " + path("g.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:2"), std::string::npos) << r.err;
  r = run_tool(exe(), inputs());  // no -o
  EXPECT_EQ(r.code, 2);
  // No output file was left behind by any failed run.
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "g.csv"));
}

// The options of one way of making a map were ignored when the map was made another way:
// `--samples 5` on the mug still gave its 6120 lattice rows.
TEST_F(GarrtGraspmap, OptionsOfAnotherObjectTypeOrModeAreRefused) {
  ASSERT_EQ(run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 --units mm -o " + path("box.stl")).code, 0);
  const std::string box = " --object " + write("box.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: box.stl\nunits: mm\n");
  const std::string poses = write("p.csv", "x,y,z,qw,qx,qy,qz\n0,0,5,1,0,0,0\n");
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {inputs() + " --samples 5", "--samples: applies to mesh objects (type: mesh), not to the mug's lattice"},
           {inputs() + " --cone-fraction 0.2", "--cone-fraction: applies to mesh objects"},
           {box + gripper() + " --targets 1,1,1", "--targets: applies to the mug's lattice (type: mug objects), not to the mesh object"},
           {box + gripper() + " --roll-span 90", "--roll-span: applies to the mug's lattice"},
           {inputs() + " --grade " + poses + " --rolls 3", "--rolls: applies to generated maps, not to --grade"},
           {inputs() + " --per-pose 3", "--per-pose requires --around"}}) {
    const auto r = run_tool(exe(), args + " -o " + path("m.csv"));
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(path("m.csv")));
  EXPECT_EQ(run_tool(exe(), box + gripper() + " --samples 5 --rolls 2 -q -o " + path("m.csv")).code, 0);
}

TEST_F(GarrtGraspmap, AMeshObjectFromGarrtMesh) {
  // garrt-mesh writes a 50 x 70 x 150 mm box in mm; its object file; the map names the faces.
  const auto m = run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 --units mm --binary -o " + path("box.stl"));
  ASSERT_EQ(m.code, 0) << m.err;
  const std::string object = write("box.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: box.stl\nunits: mm\n");
  const auto r = run_tool(exe(), "--object " + object + gripper() + " --samples 40 --rolls 4 --threads 2 -o " + path("map.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("+x/-x"), std::string::npos) << r.err;
  const io::PoseTable table = io::read_pose_csv(dir_ / "map.csv");
  ASSERT_GT(table.size(), 100u);
  std::size_t faces = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const std::string& type = table.extra_values[i][0];
    EXPECT_EQ(table.quality[i] == 0.0, type == "none") << i;
    faces += type == "+x/-x" || type == "+y/-y";
  }
  EXPECT_GT(faces, table.size() / 2);
  EXPECT_NE(slurp(dir_ / "map.csv").find("type: the contacts' surface region"), std::string::npos);
}

// One OBJ object of two cubes (mm), the one at x = 150 mm written inside out: it was left so,
// silently, and the map had no grasp on it.
TEST_F(GarrtGraspmap, AnInvertedBodyInAPartIsRepairedAndGraspable) {
  std::string obj = "o box\n";
  const std::vector<std::pair<double, double>> cubes = {{0.0, 50.0}, {150.0, 40.0}};  // centre x, side
  for (const auto& [x, side] : cubes) {
    for (int i = 0; i < 8; ++i) {
      obj += "v " + std::to_string(x + (i & 1 ? 0.5 : -0.5) * side) + " " + std::to_string((i & 2 ? 0.5 : -0.5) * side) + " " +
             std::to_string((i & 4 ? 0.5 : -0.5) * side) + "\n";
    }
  }
  // Outward faces of the cube at vertices b+1..b+8 (vertex i at bit 0: x, bit 1: y, bit 2: z).
  const std::vector<std::vector<int>> quads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int b : {0, 8}) {
    for (const auto& q : quads) {
      auto f = [&](int i, int j, int k) {
        const bool inverted = b == 8;
        obj += "f " + std::to_string(b + q[i] + 1) + " " + std::to_string(b + q[inverted ? k : j] + 1) + " " +
               std::to_string(b + q[inverted ? j : k] + 1) + "\n";
      };
      f(0, 1, 2);
      f(0, 2, 3);
    }
  }
  write("two.obj", obj);
  const std::string object = write("two.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: two.obj\nunits: mm\n");
  const auto r = run_tool(exe(), "--object " + object + gripper() + " --samples 200 --rolls 4 --threads 2 -o " + path("map.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("repaired: part 'box': 1 of 2 shells had inward normals: turned inside out"), std::string::npos) << r.err;
  const io::PoseTable table = io::read_pose_csv(dir_ / "map.csv");
  std::size_t on_small = 0;  // good grasps about the small cube (x in cm)
  for (std::size_t i = 0; i < table.size(); ++i) on_small += table.poses[i].position.x() > 10.0 && table.quality[i] >= 0.9;
  EXPECT_GT(on_small, 100u) << on_small << " of " << table.size();
}

TEST_F(GarrtGraspmap, GarrtMeshFormatByOptionOrExtension) {
  // A name without an extension (or the null device) needs --format; --binary is STL's only.
  const auto none = run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 -o " + path("box"));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("unknown mesh format ''"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("--format"), std::string::npos) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "box"));
  const auto obj = run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 --format obj -o " + path("box"));
  ASSERT_EQ(obj.code, 0) << obj.err;
  const std::string text = slurp(dir_ / "box");
  EXPECT_EQ(text.rfind("o box\nv ", 0), 0u) << text;  // an OBJ file: the part, then its vertices
  EXPECT_NE(text.find("\nf "), std::string::npos) << text;
  const auto binary_obj = run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 --binary -o " + path("b.obj"));
  EXPECT_EQ(binary_obj.code, 2);
  EXPECT_NE(binary_obj.err.find("--binary: only STL output can be binary"), std::string::npos) << binary_obj.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "b.obj"));
  const auto stl = run_tool(GARRT_MESH_EXE, "--box 0.05,0.07,0.15 --format stl --binary -o " + path("box.obj"));
  ASSERT_EQ(stl.code, 0) << stl.err;  // the option wins over the name
  EXPECT_EQ(std::filesystem::file_size(dir_ / "box.obj"), 84u + 12u * 50u);  // 12 triangles
}

// A 20 cm cube is wider than the gripper's opening on every side: the map is empty (a header), which
// was written without a word.
TEST_F(GarrtGraspmap, AnObjectTooLargeForTheGripperIsSaid) {
  ASSERT_EQ(run_tool(GARRT_MESH_EXE, "--box 0.2,0.2,0.2 -o " + path("big.stl")).code, 0);
  const std::string object = write("big.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: big.stl\nunits: m\n");
  const auto r = run_tool(exe(), "--object " + object + gripper() + " --samples 20 -o " + path("map.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: no candidate grasp on " + object), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("usable opening (96 mm)"), std::string::npos) << r.err;
  EXPECT_EQ(io::read_pose_csv(dir_ / "map.csv").size(), 0u);
  const auto quiet = run_tool(exe(), "--object " + object + gripper() + " --samples 20 -q -o " + path("map.csv"));
  EXPECT_EQ(quiet.err, "");
}

TEST_F(GarrtGraspmap, BadMeshesExitTwoNamingTheFile) {
  const std::string missing = write("missing.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: nope.stl\n");
  auto r = run_tool(exe(), "--object " + missing + gripper() + " -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.yaml:4: mesh: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nope.stl: mesh file does not exist"), std::string::npos) << r.err;
  write("junk.stl", "not a mesh\n");
  const std::string junk = write("junk.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: junk.stl\n");
  r = run_tool(exe(), "--object " + junk + gripper() + " -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.stl: "), std::string::npos) << r.err;
  write("empty.obj", "");
  const std::string empty = write("empty.yaml", "format: garrt-object\nversion: 1\ntype: mesh\nmesh: empty.obj\n");
  r = run_tool(exe(), "--object " + empty + gripper() + " -o " + path("m.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("empty.obj: empty file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m.csv"));
}

}  // namespace
}  // namespace garrt::grasp
