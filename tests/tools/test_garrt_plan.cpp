// garrt-plan as a user runs it: exit codes, messages, outputs, reproducibility across processes.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/io/sha256.hpp"
#include "planning/planning_test_util.hpp"
#include "tool_test_util.hpp"

namespace garrt::planning {
namespace {

class GarrtPlan : public garrt::testing::ToolTest {
 protected:
  std::string density(const std::string& name, const density::Mixture& m, const nlohmann::json& fit = {{"object", "mug"}}) {
    return write(name, density::to_json(m, fit).dump());
  }
  std::string scene(const std::string& name, const std::string& text) {
    // Paths in the shipped scenes are relative to data/scenes.
    std::string t = text;
    for (std::size_t p = 0; (p = t.find("../", p)) != std::string::npos;) {
      t.replace(p, 3, std::string(GARRT_DATA_DIR) + "/");
    }
    return write(name, t);
  }
  std::string env1() { return std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml"; }
  nlohmann::json json(const std::string& file) { return nlohmann::json::parse(slurp(dir_ / file)); }
};

TEST_F(GarrtPlan, PlansAndWritesResultsAndBenchmarkLog) {
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --density " + d + " --runs 3 --seed 4 -o " + (dir_ / "r.json").string() +
                                              " --benchmark-log " + (dir_ / "r.log").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json("r.json");
  EXPECT_EQ(j["format"], "garrt-plan-results");
  EXPECT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["settings"]["seed"].get<int>(), 4);
  EXPECT_EQ(j["scene_sha256"], garrt::io::sha256_hex(slurp(env1())));  // what garrt-scene --path checks
  EXPECT_EQ(j["summary"]["success_rate"].get<double>(), 1.0);
  EXPECT_TRUE(j["runs"][0]["line_of_sight"].get<bool>());
  EXPECT_EQ(slurp(dir_ / "r.log").rfind("OMPL version", 0), 0u);
  EXPECT_NE(r.err.find("ga-rrt"), std::string::npos);
}

// A URDF with a mesh link (the UP6's base box as an STL beside it): garrt-plan plans with it and
// refuses --padding, which a mesh cannot take, before any work.
TEST_F(GarrtPlan, ARobotWithMeshLinksPlansAndRefusesAPadding) {
  const auto m = run_tool(GARRT_MESH_EXE, "--box 0.4,0.4,0.12 -q -o " + (dir_ / "base.stl").string());
  ASSERT_EQ(m.code, 0) << m.err;
  const std::string box = R"(<geometry><box size="0.4 0.4 0.12"/></geometry></collision>)";
  std::string urdf = slurp(std::string(GARRT_DATA_DIR) + "/robots/up6/up6.urdf");
  const auto at = urdf.find(box, urdf.find("<collision>"));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, box.size(), R"(<geometry><mesh filename="base.stl"/></geometry></collision>)");
  write("up6_mesh.urdf", urdf);
  std::string text = slurp(env1());
  text.replace(text.find("../robots/up6/up6.urdf"), 22, (dir_ / "up6_mesh.urdf").string());
  const std::string s = scene("mesh.yaml", text);
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto ok = run_tool(GARRT_PLAN_EXE, s + " --density " + d + " --runs 2 --seed 4 -q -o " + (dir_ / "r.json").string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(json("r.json")["summary"]["success_rate"].get<double>(), 1.0);
  const auto padded = run_tool(GARRT_PLAN_EXE, s + " --density " + d + " --padding 0.01 -q -o " + (dir_ / "p.json").string());
  EXPECT_EQ(padded.code, 2) << padded.err;
  EXPECT_NE(padded.err.find("--padding: " + (dir_ / "up6_mesh.urdf").string() + " has mesh collision geometry"), std::string::npos)
      << padded.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "p.json"));
}

TEST_F(GarrtPlan, SameSeedSameResultAcrossProcesses) {
  const std::string d = density("d.json", planning::testing::handle_density());
  const std::string s4 = std::string(GARRT_DATA_DIR) + "/scenes/env4.yaml";
  for (const char* out : {"a.json", "b.json"}) {
    const auto r = run_tool(GARRT_PLAN_EXE, s4 + " --density " + d + " --runs 2 --seed 9 -q -o " + (dir_ / out).string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const auto a = json("a.json"), b = json("b.json");
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a["runs"][i]["path"], b["runs"][i]["path"]);  // the same doubles, printed the same
    EXPECT_EQ(a["runs"][i]["iterations"], b["runs"][i]["iterations"]);
    EXPECT_EQ(a["runs"][i]["final_pose"], b["runs"][i]["final_pose"]);
  }
}

TEST_F(GarrtPlan, MissingDensityIsBadInput) {
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --density " + (dir_ / "nope.json").string() + " -o " +
                                              (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 0u);  // no results file
}

// A map the scene names but that is not there is bad input, as a missing density is: it used to be a
// warning, and the run graded by the measure with map screening off (exit 0).
TEST_F(GarrtPlan, MissingSceneMapIsBadInput) {
  std::string text = planning::testing::scene_text("env1");
  const std::size_t at = text.find("graspmap: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "graspmap: nothere.csv");
  const std::string s = scene("typo.yaml", text);
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto r = run_tool(GARRT_PLAN_EXE, s + " --density " + d + " --runs 1 -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("typo.yaml: object.graspmap: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothere.csv does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "r.json"));
}

// GR-RRT on a map without two successful grasps: bad input naming the map and the grade as given
// (it was "garrt::planning::fit_gr_rrt_goals: ... quality >= 0.69999999999999996").
TEST_F(GarrtPlan, GrRrtOnAMapWithoutSuccessfulGraspsNamesTheMap) {
  const std::string map = write("weak.csv",
                                "# units: cm\nx,y,z,qw,qx,qy,qz,quality\n6.9,0,5,1,0,0,0,0.5\n7,0,5,1,0,0,0,0.69\n");
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --density " + d + " --graspmap " + map +
                                              " --planner gr-rrt --goal-min-grade 0 --runs 1 -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("weak.csv: gr-rrt fits its goals to the map's grasps of quality >= 0.7: it needs at least 2, "
                       "the map has 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "r.json"));
}

TEST_F(GarrtPlan, DensityInAnotherFrameOrUnitOrObjectIsBadInput) {
  const auto m = planning::testing::handle_density();
  const density::Mixture world(m.components(), m.orientation_model(), "cm", "world");
  const density::Mixture feet(m.components(), m.orientation_model(), "ft", "object");
  const struct {
    std::string file, expect;
  } cases[] = {{density("world.json", world), "frame"},
               {density("feet.json", feet), "units"},
               {density("cup.json", m, {{"object", "cup"}}), "'cup'"}};
  for (const auto& c : cases) {
    const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --density " + c.file + " -o " + (dir_ / "r.json").string());
    EXPECT_EQ(r.code, 2) << c.file;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  }
}

TEST_F(GarrtPlan, UnreachableObjectIsBadInput) {
  std::string text = planning::testing::scene_text("env1");
  const std::string from = "xyz: [0.85, 0.0, 0.40]";
  text.replace(text.find(from), from.size(), "xyz: [3.0, 0.0, 0.40]");
  const std::string s = scene("far.yaml", text);
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto r = run_tool(GARRT_PLAN_EXE, s + " --density " + d + " -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("object unreachable"), std::string::npos) << r.err;
}

TEST_F(GarrtPlan, EnclosedObjectFailsWithNoGoal) {
  const std::string s = scene("caged.yaml", planning::testing::scene_text("env1", planning::testing::kCage));
  const std::string d = density("d.json", planning::testing::handle_density());
  const auto r = run_tool(GARRT_PLAN_EXE, s + " --density " + d + " --runs 2 --max-iterations 300 -o " +
                                              (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = json("r.json");
  EXPECT_EQ(j["runs"][0]["status"], "no_goal");
  EXPECT_EQ(j["runs"][1]["iterations"].get<int>(), 300);
  EXPECT_NE(r.err.find("no_goal"), std::string::npos);
}

// Issue 15: garrt-plan on a 5-joint arm names the scene and the URDF (it said "PlanningContext: the
// robot must have 6 joints, it has 5").
TEST_F(GarrtPlan, FiveJointArmIsBadInputNamingTheFile) {
  const std::string s = scene("five.yaml", "robot: { urdf: ../robots/up6/up6.urdf, tip: link_b }\n"
                                           "start: [0, 0, 0, 0, 0]\nobject: { name: mug, model: ../objects/mug/mug.yaml,"
                                           " pose: { xyz: [0.85, 0, 0.4] }, density: ../objects/mug/density.json }\n");
  const auto r = run_tool(GARRT_PLAN_EXE, s + " --runs 1 -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("five.yaml:1: robot.urdf: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("up6.urdf: the chain base_link -> link_b has 5 moving joints"), std::string::npos) << r.err;
}

// Issue 13: an arm without an OPW geometry plans through the numerical IK, with the shipped density.
TEST_F(GarrtPlan, Ur5ScenePlansWithNumericalIk) {
  const std::string s = std::string(GARRT_DATA_DIR) + "/scenes/ur5_env1.yaml";
  const auto r = run_tool(GARRT_PLAN_EXE, s + " --runs 3 --seed 1 -o " + (dir_ / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json("r.json");
  EXPECT_EQ(j["summary"]["success_rate"].get<double>(), 1.0) << j["summary"].dump();
  EXPECT_NE(r.err.find("grasp success"), std::string::npos) << r.err;
}

TEST_F(GarrtPlan, BadUsage) {
  EXPECT_EQ(run_tool(GARRT_PLAN_EXE, env1()).code, 2);  // no -o
  EXPECT_EQ(run_tool(GARRT_PLAN_EXE, env1() + " --planner rrt-star -o x.json").code, 2);
  EXPECT_EQ(run_tool(GARRT_PLAN_EXE, env1() + " --p-sample 2 -o x.json").code, 2);
  EXPECT_EQ(run_tool(GARRT_PLAN_EXE, "--help").code, 0);
  // Values the planner cannot use are refused naming the option (--range -1 used to act as 0,
  // --range nan to name a C++ function).
  // --max-iterations beyond 2^64 − 1 was saturated there by CLI11 and recorded (exit 0), -1 read as it.
  for (const char* bad : {"--range -1", "--range nan", "--time-limit inf", "--seed -1", "--p-sample nan",
                          "--max-iterations 99999999999999999999", "--max-iterations 18446744073709551616",
                          "--max-iterations -1", "--runs 99999999999999999999"}) {
    const auto r = run_tool(GARRT_PLAN_EXE, env1() + " " + bad + " -o " + (dir_ / "x.json").string());
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(r.err.find("garrt::"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.json"));
}

// The motion check's steps and the extension step are checked before any work, naming the option
// and its range: a motion step of 1e-21 m failed in the broad phase ("SphereChecker::classify:
// half_widths must be >= 0", exit 2) and joint steps of 1e-13 or 1000 degrees inside OMPL ("The
// fraction of the extent must be larger than 0 and less than 1", exit 1).
TEST_F(GarrtPlan, MotionCheckAndExtensionStepsOutsideTheirRangesAreRefused) {
  const std::string out = (dir_ / "x.json").string();
  for (const auto& [bad, message] : std::vector<std::pair<std::string, std::string>>{
           {"--motion-step 1e-21", "--motion-step: must be a number 0 or in [1e-06 - 1], got '1e-21'"},
           {"--motion-step 1e-7", "--motion-step: must be a number 0 or in [1e-06 - 1]"},
           {"--motion-step -1", "--motion-step: must be a number 0 or in [1e-06 - 1]"},
           {"--motion-step 0 --resolution 1e-13", "--resolution: must be a number in [1e-06 - 10], got '1e-13'"},
           {"--motion-step 0 --resolution 1000", "--resolution: must be a number in [1e-06 - 10], got '1000'"},
           {"--resolution 1000", "--resolution: must be a number in [1e-06 - 10]"},
           {"--range 1e-300", "--range: must be a number 0 or in [0.001 - 1000], got '1e-300'"},
           {"--range 1e300", "--range: must be a number 0 or in [0.001 - 1000]"},
           {"--padding 0.2", "--padding: must be a number in [0 - 0.1]"}}) {
    const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --runs 1 " + bad + " -o " + out);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << bad << ": " << r.err;
    EXPECT_EQ(r.err.find("garrt::"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("fraction of the extent"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // The ends of the ranges plan.
  for (const char* ok : {"--motion-step 1 --range 1000", "--motion-step 0 --resolution 10", "--range 0.001 --time-limit 0.2"}) {
    const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --runs 1 -q " + ok + " -o " + out);
    EXPECT_TRUE(r.code == 0 || r.code == 1) << ok << ": " << r.code << " " << r.err;
  }
}

// --planner lists: a planner given twice ran twice, and empty names ("", ",,", "ga-rrt,") ran the
// default without a word.
TEST_F(GarrtPlan, PlannerListsRefuseDuplicatesAndEmptyNames) {
  const std::string out = (dir_ / "x.json").string();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--planner ga-rrt,ga-rrt", "--planner: ga-rrt is given twice"},
           {"--planner ga-rrt --planner ga-rrt", "--planner: ga-rrt is given twice"},
           {"--planner all,gr-rrt", "--planner: gr-rrt is given twice"},
           {"--planner ''", "--planner: an empty planner name in ''"},
           {"--planner ,,", "--planner: an empty planner name in ',,'"},
           {"--planner ga-rrt,", "--planner: an empty planner name in 'ga-rrt,'"},
           {"--planner rrt-star", "--planner: unknown planner 'rrt-star'"}}) {
    const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --runs 1 " + args + " -o " + out);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --runs 1 -q --planner ga-rrt,rrtconnect-best -o " + out);
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
  EXPECT_EQ(json("x.json")["baselines"].size(), 1u);
}

// Every loop of a run honours --time-limit: draws from a tightly truncated density, motion checks
// of a million states each, and a fine motion-check resolution.
TEST_F(GarrtPlan, TimeLimitHoldsInGoalSamplingAndMotionChecks) {
  for (const char* opt : {"--truncation 0.001", "--motion-step 0 --resolution 1e-6", "--motion-step 1e-6",
                          "--motion-step 0 --resolution 0.001"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_tool("timeout -s KILL 120 " + std::string(GARRT_PLAN_EXE),
                            env1() + " --runs 1 --time-limit 1 -q -o " + (dir_ / "t.json").string() + " " + opt);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.code == 0 || r.code == 1) << opt << ": " << r.code << " " << r.err;
    // 1 s of planning plus loading, the measure and the re-check (slower under the sanitizers).
    EXPECT_LT(s, 30.0) << opt;
    const auto runs = json("t.json")["runs"];
    ASSERT_EQ(runs.size(), 1u) << opt;
    EXPECT_LT(runs[0]["time_s"].get<double>(), 1.5) << opt;
  }
}

// A run ended by the time limit is a timeout: with 1e-6 s run 0 was invalid_start (its start's check
// came after the limit) and the others no_goal.
TEST_F(GarrtPlan, ARunEndedByTheTimeLimitIsATimeout) {
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --runs 5 --seed 1 --time-limit 1e-6 -q -o " + (dir_ / "t.json").string());
  EXPECT_EQ(r.code, 1) << r.err;
  const auto runs = json("t.json")["runs"];
  ASSERT_EQ(runs.size(), 5u);
  for (const auto& run : runs) EXPECT_EQ(run["status"], "timeout") << run["run"];
  // Limits about as long as a planner's setup: the state checks' deadline and the planners'
  // termination condition are one (the condition counted from solve() let a check past the
  // deadline pass for an invalid start or no goal while the condition had not yet fired).
  for (const char* limit : {"2e-5", "1e-4", "5e-4"}) {
    const auto t = run_tool(GARRT_PLAN_EXE, env1() + " --runs 4 --seed 2 --planner all --time-limit " + limit + " -q -o " +
                                                (dir_ / "s.json").string());
    const auto results = json("s.json");  // a named value: a range over a temporary's member dangles
    for (const auto& run : results["runs"]) {
      const std::string status = run["status"];
      EXPECT_TRUE(status == "timeout" || status == "exact_solution") << limit << " " << run["planner"] << ": " << status;
    }
  }
}

TEST_F(GarrtPlan, HeaderOnlyMapAndDuplicateKeysAreNamed) {
  const std::string map = write("empty.csv", "x,y,z,qw,qx,qy,qz,quality,type\n");
  const auto r = run_tool(GARRT_PLAN_EXE, env1() + " --graspmap " + map + " -o " + (dir_ / "x.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("empty.csv: the graspability map has no rows"), std::string::npos) << r.err;
  std::string text = slurp(env1());
  const std::size_t at = text.find("\nobject:");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 1, "name: twice\n");
  text.insert(at + 1, "name: once\n");
  const std::string twice = scene("twice.yaml", text);
  const auto d = run_tool(GARRT_PLAN_EXE, twice + " -o " + (dir_ / "x.json").string());
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("twice.yaml:"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("given twice"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace garrt::planning
