// garrt-predict end to end: membership probabilities, the most probable component and the
// log-density of poses the density was not fitted to; bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <tuple>
#include <utility>

#include "garrt/density/density_json.hpp"
#include "garrt/io/pose_csv.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtPredict : public garrt::testing::ToolTest {
 protected:
  garrt::testing::CommandResult predict(const std::string& args) const {
    return run_tool(GARRT_PREDICT_EXE, args);
  }
  const std::string density_ = std::string(GARRT_DATA_DIR) + "/synthetic/validation.json";
};

TEST_F(GarrtPredict, ScoresEveryRowLikeTheLibrary) {
  const fs::path poses = dir_ / "poses.csv", out = dir_ / "scored.csv";
  const std::string cmd = std::string(GARRT_SAMPLE_EXE) + " " + density_ + " -n 200 --seed 7 -q -o " + poses.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto r = predict(density_ + " " + poses.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;

  const auto doc = garrt::density::read_density(density_);
  const auto in = garrt::io::read_pose_csv(poses);
  const auto scored = garrt::io::read_pose_csv(out);
  ASSERT_EQ(scored.size(), in.size());
  const std::size_t k = doc.mixture.size();
  // Extras: the sampler's `component`, then cluster, p0..p{K-1}, log_density.
  ASSERT_EQ(scored.extra_names.size(), 1 + 1 + k + 1);
  EXPECT_EQ(scored.extra_names[1], "cluster");
  EXPECT_EQ(scored.extra_names.back(), "log_density");
  std::size_t agree = 0;
  for (std::size_t i = 0; i < scored.size(); ++i) {
    const auto& e = scored.extra_values[i];
    std::vector<double> p(k);
    for (std::size_t j = 0; j < k; ++j) p[j] = std::stod(e[2 + j]);
    double sum = 0.0;
    for (double v : p) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-12) << "row " << i;
    EXPECT_EQ(std::stoul(e[1]), static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin()));
    const auto& pose = in.poses[i];
    EXPECT_EQ(std::stod(e.back()), doc.mixture.log_pdf(pose.position, pose.orientation)) << "row " << i;
    agree += e[0] == e[1];  // the component that drew the pose is (nearly always) the most probable one
  }
  EXPECT_GT(agree, scored.size() * 9 / 10);
}

TEST_F(GarrtPredict, BadInputExitsTwoNamingTheFile) {
  const fs::path out = dir_ / "scored.csv";
  const std::string bad = write("zeroq.csv", "x,y,z,qw,qx,qy,qz\n1,2,3,0,0,0,0\n");
  auto r = predict(density_ + " " + bad + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("zeroq.csv:2: columns qw,qx,qy,qz: quaternion length 0"), std::string::npos) << r.err;
  const std::string good = write("ok.csv", "x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0,0\n");
  r = predict((dir_ / "missing.json").string() + " " + good + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  const std::string notdensity = write("d.json", "{\"format\": \"something\"}");
  r = predict(notdensity + " " + good + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("d.json"), std::string::npos) << r.err;
  const std::string scored = write("scored_before.csv", "x,y,z,qw,qx,qy,qz,p1\n1,2,3,1,0,0,0,0.5\n");
  r = predict(density_ + " " + scored + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("scored_before.csv: column 'p1'"), std::string::npos) << r.err;
  // A pose ~1e155 from every component: its probabilities were written as -nan.
  const std::string far = write("far.csv", "x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0,0\n1e155,0,5,1,0,0,0\n");
  r = predict(density_ + " " + far + " -o " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("far.csv: line 3: the pose at (1e+155, 0, 5) has density 0 under every component"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {

// A density whose fit record is nested 50,000 deep (300 kB) killed garrt-sample and garrt-predict by
// a stack overflow (SIGSEGV); arrays 300,000 deep too. Nesting beyond 1000 levels is refused while
// parsing, exit 2 naming the file.
TEST_F(GarrtPredict, DeeplyNestedDensityJsonIsRefusedNamingTheFile) {
  const std::string component =
      R"({"weight":1,"position":{"mean":[0,0,0],"covariance":[[1,0,0],[0,1,0],[0,0,1]]},)"
      R"("orientation":{"mean":[1,0,0,0],"kappa":1}})";
  const fs::path poses = dir_ / "poses.csv", out = dir_ / "out.csv";
  const std::string cmd = std::string(GARRT_SAMPLE_EXE) + " " + density_ + " -n 5 --seed 7 -q -o " + poses.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const auto& [levels, open, close] :
       {std::tuple{50000, "{\"a\":", "}"}, std::tuple{300000, "[", "]"}}) {
    std::string fit;
    for (int i = 0; i < levels; ++i) fit += open;
    fit += "1";
    for (int i = 0; i < levels; ++i) fit += close;
    const std::string deep =
        write("deep.json", R"({"format":"garrt-density","version":1,"fit":)" + fit + R"(,"components":[)" + component + "]}");
    for (const auto& [exe, args] : {std::pair{GARRT_SAMPLE_EXE, deep + " -n 2 -o " + out.string()},
                                    std::pair{GARRT_PREDICT_EXE, deep + " " + poses.string() + " -o " + out.string()}}) {
      const auto r = run_tool(exe, args);
      EXPECT_EQ(r.code, 2) << exe << " " << levels << ": " << r.err;
      EXPECT_NE(r.err.find(deep + ": JSON nested deeper than 1000 levels"), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out));
    }
  }
}

}  // namespace
