// garrt-scene end to end: the binary run as a user would run it; exit codes 0 / 2 / 1.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "garrt/io/sha256.hpp"
#include "robot/robot_test_util.hpp"

namespace {

struct RunResult {
  int code;
  std::string err;
};

class GarrtScene : public ::testing::Test {
 protected:
  GarrtScene() : dir_("garrt_scene") {}
  RunResult run(const std::string& args) const {
    const auto err = dir_.path() / "stderr.txt";
    const std::string cmd = std::string(GARRT_SCENE_EXE) + " " + args + " 2>" + err.string() + " >/dev/null";
    const int status = std::system(cmd.c_str());
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    std::filesystem::remove(err);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
  }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::size_t files() const {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_.path())) n += e.is_regular_file();
    return n;
  }
  garrt::test::TempDir dir_;
};

TEST_F(GarrtScene, DrawsTheStartAndAGivenConfiguration) {
  const auto svg = dir_.path() / "env3.svg", obj = dir_.path() / "env3.obj";
  const RunResult r = run(garrt::test::scene_file(3) + " -o " + svg.string() + " --obj " + obj.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("collision-free, clearance"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(svg).rfind("<?xml", 0), 0u);
  EXPECT_EQ(slurp(obj).rfind("# GARRT scene export", 0), 0u);
  const RunResult moved = run(garrt::test::scene_file(1) + " --joints 0,40,-20,0,-70,0 -q -o " + svg.string());
  EXPECT_EQ(moved.code, 0) << moved.err;
  EXPECT_EQ(moved.err, "");
  // A configuration in collision is drawn (red) and reported, not refused.
  const RunResult hit = run(garrt::test::scene_file(1) + " --joints 0,0,-160,0,0,0 -o " + svg.string());
  EXPECT_EQ(hit.code, 0) << hit.err;
  EXPECT_NE(hit.err.find("IN COLLISION"), std::string::npos) << hit.err;
  EXPECT_NE(slurp(svg).find("#d62728"), std::string::npos);
}

TEST_F(GarrtScene, DrawsAPlannedPathFromAResultsFile) {
  // A results file in the garrt-plan format with a failed run and a three-waypoint run.
  const std::string results = dir_.write(
      "results.json",
      R"({"format": "garrt-plan-results", "version": 1, "scene": ")" + garrt::test::scene_file(1) + R"(",
          "runs": [{"success": false, "path": []},
          {"success": true, "path": [[0, 0, 0, 0, -90, 0], [10, 20, 0, 0, -80, 0], [20, 25, 0, 0, -70, 0]]}]})");
  const auto svg = dir_.path() / "plan.svg";
  const RunResult r = run(garrt::test::scene_file(1) + " --path " + results + " -o " + svg.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // The robot is drawn at the last waypoint, the first successful run is chosen, the trace is drawn.
  EXPECT_NE(r.err.find("configuration [20.0, 25.0, 0.0, 0.0, -70.0, 0.0]"), std::string::npos) << r.err;
  const std::string text = slurp(svg);
  EXPECT_NE(text.find("TCP path (run 1)"), std::string::npos);
  std::size_t lines = 0;
  for (std::size_t at = text.find("<polyline"); at != std::string::npos; at = text.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 4u);  // one per view
  // A run without a path, a run out of range, a file of another format: exit 2, nothing written.
  std::filesystem::remove(svg);
  const RunResult empty = run(garrt::test::scene_file(1) + " --path " + results + " --run 0 -o " + svg.string());
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("runs[0].path: empty"), std::string::npos) << empty.err;
  const RunResult beyond = run(garrt::test::scene_file(1) + " --path " + results + " --run 5 -o " + svg.string());
  EXPECT_EQ(beyond.code, 2);
  EXPECT_NE(beyond.err.find("the file has 2 runs"), std::string::npos) << beyond.err;
  const std::string other = dir_.write("other.json", R"({"format": "garrt-density"})");
  const RunResult wrong = run(garrt::test::scene_file(1) + " --path " + other + " -o " + svg.string());
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("not a garrt-plan results file"), std::string::npos) << wrong.err;
  // Another version, a success that is not a boolean, a joint value beyond any limit: refused as
  // such (version 2 and "success": "yes" were drawn or skipped silently; 1e308 became "inf deg").
  const std::string original = slurp(results);
  int edits = 0;
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = original;
    t.replace(t.find(from), from.size(), to);
    return dir_.write("edited" + std::to_string(++edits) + ".json", t);
  };
  const std::pair<std::string, std::string> bad[] = {
      {edited("\"version\": 1", "\"version\": 2"), "edited1.json: version: unsupported version (expected 1), got 2"},
      {edited("\"version\": 1", "\"version\": \"1\""), "version: unsupported version (expected 1), got \"1\""},
      {edited("\"success\": false", "\"success\": \"yes\""), "edited3.json: runs[0].success: expected true or false, got \"yes\""},
      {edited("\"success\": true", "\"success\": 1"), "runs[1].success: expected true or false, got 1"},
      {edited("[10, 20, 0, 0, -80, 0]", "[1e308, 20, 0, 0, -80, 0]"),
       "runs[1].path[1]: joint_s = 1e+308 deg is outside its limits [-170 deg, 170 deg]"},
      {edited("{\"success\": false, \"path\": []}", "{\"success\": false, \"path\": []}, {\"success\": \"yes\"}"),
       "runs[1].success: expected true or false, got \"yes\""},
      {edited("[10, 20, 0, 0, -80, 0]", "[170.0000001, 20, 0, 0, -80, 0]"),
       "runs[1].path[1]: joint_s = 170.0000001 deg is outside its limits [-170 deg, 170 deg]"}};
  for (const auto& [file, message] : bad) {
    const RunResult r = run(garrt::test::scene_file(1) + " --path " + file + " -o " + svg.string());
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(svg));
  // The runs of env1 are not drawn on env4 without a word.
  const RunResult elsewhere = run(garrt::test::scene_file(4) + " --path " + results + " -o " + svg.string());
  EXPECT_EQ(elsewhere.code, 2);
  EXPECT_NE(elsewhere.err.find("the runs were planned in"), std::string::npos) << elsewhere.err;
  EXPECT_FALSE(std::filesystem::exists(svg));
}

// A path's joint values are checked as --joints is: finite and within the robot's limits, the
// message naming the file, the run and the waypoint (720 deg on the +-170 deg joint_s was drawn,
// 1e300 printed as a 300-digit number).
TEST_F(GarrtScene, PathJointValuesOutsideTheLimitsAreRefusedNamingRunAndWaypoint) {
  const auto svg = dir_.path() / "plan.svg";
  auto results = [&](const std::string& name, const std::string& last) {
    return dir_.write(name, R"({"format": "garrt-plan-results", "version": 1, "scene": ")" + garrt::test::scene_file(1) +
                                R"(", "runs": [{"success": false, "path": []}, {"success": true, "path": [[0, 0, 0, 0, -90, 0],
                                [10, 20, 0, 0, -80, 0], )" + last + "]}]}");
  };
  for (const auto& [last, message] :
       std::vector<std::pair<std::string, std::string>>{{"[720, 25, 0, 0, -70, 0]", "joint_s = 720 deg is outside its limits"},
                                                        {"[20, 25, 0, 0, -70, 1e300]", "joint_t = 1e+300 deg is outside its limits"}}) {
    const std::string file = results("r.json", last);
    for (const std::string& run_option : {std::string(), std::string(" --run 1")}) {
      const RunResult r = run(garrt::test::scene_file(1) + " --path " + file + run_option + " -o " + svg.string());
      EXPECT_EQ(r.code, 2) << last << run_option << ": " << r.err;
      EXPECT_NE(r.err.find("r.json: runs[1].path[2]: " + message), std::string::npos) << last << ": " << r.err;
      EXPECT_LT(r.err.size(), 300u) << r.err;
      EXPECT_FALSE(std::filesystem::exists(svg));
    }
  }
  // A number beyond the doubles is refused by the JSON reader, naming the file and the text.
  const RunResult huge = run(garrt::test::scene_file(1) + " --path " + results("h.json", "[20, 25, 0, 0, -70, 1e999]") +
                             " -o " + svg.string());
  EXPECT_EQ(huge.code, 2) << huge.err;
  EXPECT_NE(huge.err.find("h.json: not JSON"), std::string::npos) << huge.err;
  EXPECT_NE(huge.err.find("1e999"), std::string::npos) << huge.err;
  const RunResult ok = run(garrt::test::scene_file(1) + " --path " + results("ok.json", "[170, 25, 0, 0, -70, 0]") + " -o " +
                           svg.string());
  EXPECT_EQ(ok.code, 0) << ok.err;  // a waypoint at the limit is within it
}

// With --html alone the page shows every run, so a file in which no run succeeded is drawn (the
// robot at the start); the SVG and the OBJ draw the end of a run and still need one.
TEST_F(GarrtScene, HtmlAloneDrawsAResultsFileWithoutASuccessfulRun) {
  const std::string results = dir_.write(
      "fail.json", R"({"format": "garrt-plan-results", "version": 1, "scene": ")" + garrt::test::scene_file(1) +
                       R"(", "runs": [{"success": false, "status": "timeout", "path": []}, {"success": false, "path": []}]})");
  const auto html = dir_.path() / "f.html", svg = dir_.path() / "f.svg";
  const RunResult page = run(garrt::test::scene_file(1) + " --path " + results + " --html " + html.string());
  if (page.err.find("built without the 3-D viewer") != std::string::npos) {  // GARRT_BUILD_VIEW=OFF: refused
    EXPECT_NE(page.code, 0) << page.err;
    EXPECT_FALSE(std::filesystem::exists(html));
    return;
  }
  EXPECT_EQ(page.code, 0) << page.err;
  EXPECT_TRUE(std::filesystem::exists(html));
  EXPECT_NE(page.err.find("configuration [0.0, 0.0, 0.0, 0.0, -90.0, 0.0]"), std::string::npos) << page.err;
  for (const std::string& output : {" -o " + svg.string(), " --html " + html.string() + " -o " + svg.string(),
                                    " --obj " + (dir_.path() / "f.obj").string()}) {
    const RunResult r = run(garrt::test::scene_file(1) + " --path " + results + output);
    EXPECT_EQ(r.code, 2) << output << ": " << r.err;
    EXPECT_NE(r.err.find("fail.json: runs: no successful run to draw"), std::string::npos) << output << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(svg));
}

// --run without --path was silently ignored; --joints with an empty value was read as 6 values.
TEST_F(GarrtScene, RunNeedsPathAndJointsHaveNoEmptyValues) {
  const auto svg = dir_.path() / "x.svg";
  const RunResult r = run(garrt::test::scene_file(1) + " --run 0 -o " + svg.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--run requires --path"), std::string::npos) << r.err;
  for (const char* joints : {"0,0,0,0,-90,0,", ",0,0,0,0,-90,0", "0,0,,0,0,-90,0", "0,0, ,0,0,-90,0"}) {
    const RunResult j = run(garrt::test::scene_file(1) + " --joints \"" + joints + "\" -o " + svg.string());
    EXPECT_EQ(j.code, 2) << joints << ": " << j.err;
    EXPECT_NE(j.err.find("--joints: an empty value in '"), std::string::npos) << joints << ": " << j.err;
  }
  EXPECT_FALSE(std::filesystem::exists(svg));
  EXPECT_EQ(run(garrt::test::scene_file(1) + " --joints \"0, 0, 0, 0, -90, 0\" -q").code, 0);
}

TEST_F(GarrtScene, ResultsAreMatchedToTheSceneBySha256) {
  // The scene named by the results need not exist here: with scene_sha256 the text decides (a
  // moved copy is the same scene, an edited file is not); without it (files written before it was
  // recorded) the file name does.
  const std::string env1 = garrt::test::scene_file(1);
  const std::string sha = garrt::io::sha256_hex(slurp(env1)), other = garrt::io::sha256_hex("another scene");
  auto results = [&](const std::string& name, const std::string& scene, const std::string& hash) {
    return dir_.write(name, R"({"format": "garrt-plan-results", "version": 1, "scene": ")" + scene + "\"" +
                                (hash.empty() ? "" : R"(, "scene_sha256": ")" + hash + "\"") +
                                R"(, "runs": [{"success": true, "path": [[0, 0, 0, 0, -90, 0], [10, 20, 0, 0, -80, 0]]}]})");
  };
  const auto svg = dir_.path() / "plan.svg";
  auto draw = [&](const std::string& file) { return run(env1 + " --path " + file + " -o " + svg.string()); };
  EXPECT_EQ(draw(results("old.json", "moved/env1.yaml", "")).code, 0);
  const RunResult moved = draw(results("moved.json", "moved/env1.yaml", sha));
  EXPECT_EQ(moved.code, 0) << moved.err;
  const RunResult renamed = draw(results("renamed.json", "elsewhere/mine.yaml", sha));
  EXPECT_EQ(renamed.code, 0) << renamed.err;
  const RunResult another = draw(results("another.json", "moved/env1.yaml", other));
  EXPECT_EQ(another.code, 2);
  EXPECT_NE(another.err.find("the runs were planned in moved/env1.yaml, not in"), std::string::npos) << another.err;
  const RunResult edited = draw(results("edited.json", env1, other));
  EXPECT_EQ(edited.code, 2);
  EXPECT_NE(edited.err.find("as it was then (scene_sha256 differs: edited since?)"), std::string::npos) << edited.err;
  const RunResult typed = draw(dir_.write("typed.json", R"({"format": "garrt-plan-results", "version": 1, "scene": "x.yaml",
                                                          "scene_sha256": 7, "runs": []})"));
  EXPECT_EQ(typed.code, 2);
  EXPECT_NE(typed.err.find("scene_sha256: not a string"), std::string::npos) << typed.err;
}

TEST_F(GarrtScene, BadInputExitsTwoAndWritesNothing) {
  const auto svg = dir_.path() / "out.svg";
  auto expect_bad = [&](const std::string& args, const std::string& message) {
    const RunResult r = run(args + " -o " + svg.string());
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(svg));
  };
  expect_bad(garrt::test::scene_file(1) + " --joints 0,0,0", "--joints: expected 6 joint values, got 3");
  expect_bad(garrt::test::scene_file(1) + " --joints 0,0,0,0,200,0", "--joints: joint_b = 200 deg is outside its limits");
  expect_bad((dir_.path() / "missing.yaml").string(), "missing.yaml: cannot open");
  const std::string bad = dir_.write("bad.yaml", "robot: { urdf: " + garrt::test::up6_urdf() + " }\nstart: [0, 0, 0, 0, -90]\n");
  expect_bad(bad, "bad.yaml:2: start: expected 6 joint values");
  expect_bad(dir_.write("syntax.yaml", "robot: { urdf: x\nstart: [0,\n"), "syntax.yaml:");
  expect_bad(dir_.write("tip.yaml", "robot: { urdf: " + garrt::test::up6_urdf() + ", tip: hand }\nstart: [0, 0, 0, 0, -90, 0]\n"),
             "tip.yaml:1: robot.tip: unknown link 'hand'");
  expect_bad(dir_.write("flange.yaml", "robot: { urdf: " + garrt::test::up6_urdf() + ", tip: flange }\ngripper: { model: " +
                                           garrt::test::up6_gripper() + " }\nstart: [0, 0, 0, 0, -90, 0]\n"),
             "flange.yaml:1: robot.tip: 'flange' is not the gripper's tcp_link 'tcp'");
  const std::string urdf = dir_.write("broken.urdf", "<robot name=\"r\"><link name=\"a\"></robot>");
  expect_bad(dir_.write("b2.yaml", "robot: { urdf: broken.urdf }\nstart: []\n"), "b2.yaml:1: robot.urdf: ");
  const std::string hit = dir_.write("hit.yaml", "robot: { urdf: " + garrt::test::up6_urdf() +
                                                     " }\nstart: [0, 0, 0, 0, 0, 0]\nobstacles:\n"
                                                     "  - { name: wall, box: [0.1, 1, 1], pose: { xyz: [1.0, 0, 1.1] } }\n");
  expect_bad(hit, "hit.yaml:2: start: the start configuration is in collision");
  // --allow-collision draws it anyway.
  const RunResult allowed = run(hit + " --allow-collision -o " + svg.string());
  EXPECT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_NE(allowed.err.find("IN COLLISION"), std::string::npos);
  std::filesystem::remove(svg);
  EXPECT_EQ(run("--nonsense").code, 2);
  EXPECT_EQ(run("").code, 2);
  (void)urdf;
}

// Issue 15: a 5-joint URDF and a URDF with a kinematic loop are refused naming the scene and the URDF.
TEST_F(GarrtScene, NonArmUrdfsExitTwoNamingTheFile) {
  const std::string five = dir_.write("five.yaml", "robot: { urdf: " + garrt::test::up6_urdf() +
                                                       ", tip: link_b }\nstart: [0, 0, 0, 0, 0]\n");
  const RunResult r5 = run(five);
  EXPECT_EQ(r5.code, 2) << r5.err;
  EXPECT_NE(r5.err.find("five.yaml:1: robot.urdf: "), std::string::npos) << r5.err;
  EXPECT_NE(r5.err.find("up6.urdf: the chain base_link -> link_b has 5 moving joints"), std::string::npos) << r5.err;
  dir_.write("loop.urdf", R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="tcp"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="tcp"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)");
  const RunResult loop = run(dir_.write("loop.yaml", "robot: { urdf: loop.urdf }\nstart: [0, 0]\n"));
  EXPECT_EQ(loop.code, 2) << loop.err;
  EXPECT_NE(loop.err.find("loop.yaml:1: robot.urdf: "), std::string::npos) << loop.err;
  EXPECT_NE(loop.err.find("loop.urdf:"), std::string::npos) << loop.err;
  EXPECT_NE(loop.err.find("kinematic loop"), std::string::npos) << loop.err;
}

TEST_F(GarrtScene, ReportsWhichInverseKinematicsApplies) {
  const RunResult up6 = run(garrt::test::scene_file(1));
  EXPECT_EQ(up6.code, 0) << up6.err;
  EXPECT_NE(up6.err.find("inverse kinematics: analytic (OPW)"), std::string::npos) << up6.err;
  const RunResult ur5 = run(std::string(GARRT_DATA_DIR) + "/scenes/ur5_env1.yaml");
  EXPECT_EQ(ur5.code, 0) << ur5.err;
  EXPECT_NE(ur5.err.find("inverse kinematics: numerical (multi-start damped least squares): not OPW: axis 6 does "
                         "not pass through the wrist centre"),
            std::string::npos)
      << ur5.err;
  EXPECT_NE(ur5.err.find("collision-free"), std::string::npos) << ur5.err;
  // The UP6 with its L axis tilted by 3.7e-6 rad (π/2 rounded to 1.5708 would do that): refined.
  dir_.write("tilted.urdf", garrt::test::replaced(garrt::test::read_text(garrt::test::up6_urdf()),
                                                  "<origin xyz=\"0.15 0 0.45\" rpy=\"0 0 0\"/>",
                                                  "<origin xyz=\"0.15 0 0.45\" rpy=\"0.0000037 0 0\"/>"));
  const RunResult tilted = run(dir_.write("tilted.yaml", "robot: { urdf: tilted.urdf }\nstart: [0, 0, 0, 0, -90, 0]\n"));
  EXPECT_EQ(tilted.code, 0) << tilted.err;
  EXPECT_NE(tilted.err.find("inverse kinematics: analytic (OPW, refined on the exact model): a1 0.15, a2 -0.13"),
            std::string::npos)
      << tilted.err;
  EXPECT_NE(tilted.err.find("(not exactly OPW: axis 2 is 3.7e-06 rad from perpendicular to axis 1)"), std::string::npos)
      << tilted.err;
}

TEST_F(GarrtScene, UnwritableOutputExitsOneAndLeavesNoTemporary) {
  RunResult r = run(garrt::test::scene_file(1) + " -o " + (dir_.path() / "x.svg").string() + " --obj /dev/full");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(files(), 0u);
  // A folder that does not exist is refused before the work (docs/reliability.md).
  r = run(garrt::test::scene_file(1) + " -o " + (dir_.path() / "no_dir" / "x.svg").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is in a directory that does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(files(), 0u);
}

TEST_F(GarrtScene, HelpExitsZero) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.code, 0);
}

}  // namespace
