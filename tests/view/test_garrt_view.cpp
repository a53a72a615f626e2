// garrt-view and garrt-scene --html run as a user runs them: one page written atomically, bad
// input exit 2 naming the file and field.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "tool_test_util.hpp"

namespace {

using garrt::testing::ToolTest;

const std::string kData = GARRT_DATA_DIR;
const std::string kView = GARRT_VIEW_EXE;
const std::string kMugDensity = kData + "/objects/mug/density.json";

class GarrtView : public ToolTest {
 protected:
  std::string results(const std::string& scene) const {
    return write("r.json", "{\"format\": \"garrt-plan-results\", \"version\": 1, \"scene\": \"" + scene +
                               "\", \"runs\": [{\"run\": 0, \"status\": \"exact_solution\", \"success\": true, "
                               "\"path\": [[0, 0, 0, 0, -90, 0], [10, 0, 0, 0, -80, 0]]}]}");
  }
  std::string out() const { return (dir_ / "page.html").string(); }
};

TEST_F(GarrtView, WritesOnePageWithTheDataAndTheViewer) {
  const auto r = run_tool(kView, kData + "/scenes/env1.yaml --density " + kMugDensity + " -n 50 --graspmap " + kData +
                                     "/objects/mug/graspmap.csv --path " + results(kData + "/scenes/env1.yaml") +
                                     " -q -o " + out());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out());
  EXPECT_NE(html.find("id=\"garrt-data\">{"), std::string::npos);
  for (const char* key : {"\"scene\":", "\"density\":", "\"graspmap\":", "\"runs\":"}) {
    EXPECT_NE(html.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_GT(html.size(), 300000u);  // three.js is inside
  EXPECT_EQ(files_in_dir(), 2u);    // r.json and the page: no temporary left
}

TEST_F(GarrtView, ADensityOfAnotherObjectIsBadInput) {
  const auto r = run_tool(kView, kData + "/scenes/env1.yaml --density " + kData + "/synthetic/validation.json -o " + out());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("validation.json: components[0].position.mean:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out()));
}

TEST_F(GarrtView, AResultsFileOfAnotherSceneIsBadInput) {
  const std::string file = results(kData + "/scenes/env4.yaml");
  const auto r = run_tool(kView, kData + "/scenes/env1.yaml --path " + file + " -o " + out());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file + ": scene: the runs were planned in"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out()));
}

TEST_F(GarrtView, MissingFilesColumnsAndNothingToShowAreBadInput) {
  EXPECT_EQ(run_tool(kView, "--density " + (dir_ / "none.json").string() + " -o " + out()).code, 2);
  const std::string poses = write("p.csv", "x,y,z,qw,qx,qy,qz,group\n0,0,0,1,0,0,0,a\n");
  const auto r = run_tool(kView, "--poses " + poses + " --colour-by cluster -o " + out());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("p.csv: column cluster: not in the file (columns: group)"), std::string::npos) << r.err;
  EXPECT_EQ(run_tool(kView, "-o " + out()).code, 2);
  EXPECT_EQ(run_tool(kView, "--poses " + poses + " -o " + out()).code, 0);
}

// The options of a layer given without it were ignored (-n without --density, ...); an empty
// value in --joints ("0,0,0,0,-90,0,") was read as the six others.
TEST_F(GarrtView, LayerOptionsNeedTheirLayerAndJointsHaveNoEmptyValues) {
  const std::string poses = write("p.csv", "x,y,z,qw,qx,qy,qz,group\n0,0,0,1,0,0,0,a\n");
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--poses " + poses + " -n 10", "--samples requires --density"},
           {"--poses " + poses + " --seed 3", "--seed requires --density"},
           {"--density " + kMugDensity + " --colour-by group", "--colour-by requires --poses"},
           {kData + "/scenes/env1.yaml --step 5", "--step requires --path"},
           {"--density " + kMugDensity + " --units mm", "--units requires --graspmap or --poses"}}) {
    const auto r = run_tool(kView, args + " -o " + out());
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  const auto comma = run_tool(kView, kData + "/scenes/env1.yaml --joints 0,0,0,0,-90,0, -o " + out());
  EXPECT_EQ(comma.code, 2) << comma.err;
  EXPECT_NE(comma.err.find("--joints: an empty value in '0,0,0,0,-90,0,'"), std::string::npos) << comma.err;
  EXPECT_FALSE(std::filesystem::exists(out()));
  EXPECT_EQ(run_tool(kView, "--poses " + poses + " --colour-by group -q -o " + out()).code, 0);
}

// The runs' joint values are checked as garrt-scene checks them: finite, within the limits, the
// message naming the file, the run and the waypoint.
TEST_F(GarrtView, PathJointValuesOutsideTheLimitsAreRefused) {
  const std::string file = write("bad.json", "{\"format\": \"garrt-plan-results\", \"version\": 1, \"scene\": \"" + kData +
                                                 "/scenes/env1.yaml\", \"runs\": [{\"success\": false, \"path\": []}, "
                                                 "{\"success\": true, \"path\": [[0, 0, 0, 0, -90, 0], [720, 0, 0, 0, -80, 0]]}]}");
  for (const char* tool : {GARRT_VIEW_EXE, GARRT_SCENE_EXE}) {
    const std::string html = tool == kView ? " -o " + out() : " --html " + out();
    const auto r = run_tool(tool, kData + "/scenes/env1.yaml --path " + file + html);
    EXPECT_EQ(r.code, 2) << tool << ": " << r.err;
    EXPECT_NE(r.err.find("bad.json: runs[1].path[1]: joint_s = 720 deg is outside its limits"), std::string::npos)
        << tool << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out()));
}

TEST_F(GarrtView, AnUnwritableOutputIsAFailure) {
  const auto r = run_tool(kView, "--density " + kMugDensity + " -o /dev/full");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << r.err;
}

// Before 2026-12-27 these were found when the page was written, after the work (exit 1).
TEST_F(GarrtView, AnOutputWhereNoPageCanBePutIsRefusedBeforeTheWork) {
  const std::string nodir = (dir_ / "no" / "dir" / "p.html").string();
  auto r = run_tool(kView, "--density " + (dir_ / "none.json").string() + " -o " + nodir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: '" + nodir + "' is in a directory that does not exist ('" + (dir_ / "no" / "dir").string() + "')"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("none.json"), std::string::npos) << "refused before the inputs are read: " << r.err;
  r = run_tool(kView, "--density " + (dir_ / "none.json").string() + " -o " + dir_.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: '" + dir_.string() + "' is a directory"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "no"));
}

TEST_F(GarrtView, GarrtSceneWritesTheThreeDPictureBesideTheSvg) {
  const std::string svg = (dir_ / "s.svg").string();
  const auto r = run_tool(GARRT_SCENE_EXE, kData + "/scenes/env4.yaml --path " + results(kData + "/scenes/env4.yaml") +
                                               " -q -o " + svg + " --html " + out());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  const std::string html = slurp(out());
  EXPECT_NE(html.find("\"runs\":"), std::string::npos);
  EXPECT_NE(html.find("\"name\":\"env4\""), std::string::npos);
  const auto bad = run_tool(GARRT_SCENE_EXE, kData + "/scenes/env1.yaml --path " + results(kData + "/scenes/env4.yaml") +
                                                 " --html " + (dir_ / "x.html").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find(": scene: the runs were planned in"), std::string::npos) << bad.err;
}

}  // namespace
