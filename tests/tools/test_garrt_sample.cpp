// garrt-sample end to end: the binary is run as a user would run it.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/io/pose_csv.hpp"
#include "stat_test_util.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtSample : public garrt::testing::ToolTest {
 protected:
  void put_old(const fs::path& p) const { std::ofstream(p, std::ios::binary) << "OLD\n"; }
  garrt::testing::CommandResult run(const std::string& args) const { return run_tool(GARRT_SAMPLE_EXE, args); }
  static std::string spec(const std::string& name) { return std::string(GARRT_DATA_DIR) + "/synthetic/" + name + ".json"; }

};

TEST_F(GarrtSample, SameSeedSameBytesWhateverTheThreads) {
  const fs::path a = dir_ / "a.csv", b = dir_ / "b.csv", c = dir_ / "c.csv";
  ASSERT_EQ(run(spec("validation") + " -n 20000 --seed 3 --threads 1 -q -o " + a.string()).code, 0);
  ASSERT_EQ(run(spec("validation") + " -n 20000 --seed 3 --threads 2 -q -o " + b.string()).code, 0);
  ASSERT_EQ(run(spec("validation") + " -n 20000 --seed 4 -q -o " + c.string()).code, 0);
  const std::string ta = slurp(a);
  EXPECT_EQ(ta, slurp(b));
  EXPECT_NE(ta, slurp(c));
  EXPECT_EQ(ta.substr(0, ta.find('\n')), "x,y,z,qw,qx,qy,qz,component");
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 20001);
}

TEST_F(GarrtSample, BadInputExitsTwoAndWritesNothing) {
  const nlohmann::json good = nlohmann::json::parse(slurp(spec("validation")));
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return j.dump(1);
  };
  const struct {
    std::string name, text, expect;
  } cases[] = {
      {"invalid.json", "{\"format\": ", "invalid JSON"},
      {"nonspd.json", with([](auto& j) { j["components"][0]["position"]["covariance"][0][0] = -1.0; }),
       "components[0].position.covariance: not positive definite"},
      {"kappa.json", with([](auto& j) { j["components"][0]["orientation"]["kappa"] = -200; }),
       "components[0].orientation.kappa: must be >= 0"},
      {"weight.json", with([](auto& j) { j["components"][0]["weight"] = 0; }), "components[0].weight: must be > 0"},
      {"quat.json", with([](auto& j) { j["components"][0]["orientation"]["mean"] = {0, 0, 0, 0}; }),
       "components[0].orientation.mean: zero-length"},
  };
  const fs::path out = dir_ / "out.csv";
  for (const auto& c : cases) {
    const std::string in = write(c.name, c.text);
    const auto r = run(in + " -n 10 -o " + out.string());
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.name), std::string::npos) << "message should name the file: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // A missing file: exit 2, named.
  const auto missing = run((dir_ / "nope.json").string() + " -n 10 -o " + out.string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
  // Bad usage: unknown option, negative count, no density.
  EXPECT_EQ(run(spec("validation") + " --frobnicate").code, 2);
  EXPECT_EQ(run(spec("validation") + " -n -5").code, 2);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(files_in_dir(), 5u);  // only the inputs written above: no partial or temporary output
}

TEST_F(GarrtSample, AnExistingOutputSurvivesAFailedRun) {
  const fs::path out = dir_ / "keep.csv";
  std::ofstream(out) << "precious\n";
  EXPECT_EQ(run(write("bad.json", "{}") + " -n 10 -o " + out.string()).code, 2);
  EXPECT_EQ(slurp(out), "precious\n");
}

// --sigma and --orientation-mass were ignored without --truncate; the help shows the defaults.
TEST_F(GarrtSample, TruncationOptionsNeedTruncateAndTheHelpShowsDefaults) {
  const fs::path out = dir_ / "t.csv";
  for (const char* opt : {"--sigma 2", "--orientation-mass 0.9"}) {
    const auto r = run(spec("validation") + " -n 10 " + opt + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << opt << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(opt).substr(0, std::string(opt).find(' ')) + " requires --truncate"), std::string::npos)
        << opt << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run(spec("validation") + " -n 10 --truncate --sigma 2 --orientation-mass 0.9 -q -o " + out.string()).code, 0);
  const fs::path help = dir_ / "help.txt";
  ASSERT_EQ(std::system((std::string(GARRT_SAMPLE_EXE) + " --help > " + help.string()).c_str()), 0);
  const std::string text = slurp(help);
  for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{
           {"--count", "=1000"}, {"--seed", "=1"}, {"--sigma", "=3"}, {"--orientation-mass", "=0.997"}}) {
    const std::size_t at = text.find(option + " ");
    ASSERT_NE(at, std::string::npos) << option << "\n" << text;
    const std::string line = text.substr(at, text.find('\n', at) - at);
    EXPECT_NE(line.find(value), std::string::npos) << line;
  }
}

TEST_F(GarrtSample, HelpAndUnwritableOutput) {
  const auto help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(run(spec("validation") + " -n 10 -o /dev/full").code, 1);
  // A folder that does not exist is refused before the work (docs/reliability.md).
  EXPECT_EQ(run(spec("validation") + " -n 10 -o /nonexistent-dir/x.csv").code, 2);
}

// n = 100,000 from every shipped spec: per component, the drawn fraction, mean, covariance and
// mean resultant length match the spec within 5 standard errors (false-failure rate ≤ 1e-6 each).
TEST_F(GarrtSample, ReproducesEverySyntheticSpec) {
  for (const char* name : {"validation", "op", "oo", "opo"}) {
    const fs::path out = dir_ / (std::string(name) + ".csv");
    ASSERT_EQ(run(spec(name) + " -n 100000 --seed 11 -q -o " + out.string()).code, 0) << name;
    const auto mixture = garrt::density::read_density(spec(name)).mixture;
    const auto table = garrt::io::read_pose_csv(out);
    const auto ci = table.extra_index("component");
    ASSERT_TRUE(ci.has_value());
    const double n = static_cast<double>(table.size());
    ASSERT_EQ(table.size(), 100000u);
    for (std::size_t j = 0; j < mixture.size(); ++j) {
      const auto& c = mixture.component(j);
      const Eigen::Vector3d mu = c.position().mean();
      const Eigen::Matrix3d cov = c.position().covariance();
      const Eigen::Vector4d m = c.orientation().mean();
      std::vector<double> in_j;
      std::vector<std::vector<double>> coord(3), prod(6);
      std::vector<double> t;
      for (std::size_t i = 0; i < table.size(); ++i) {
        const bool mine = table.extra_values[i][*ci] == std::to_string(j);
        in_j.push_back(mine ? 1.0 : 0.0);
        if (!mine) continue;
        const Eigen::Vector3d d = table.poses[i].position - mu;
        for (int a = 0, k = 0; a < 3; ++a) {
          coord[a].push_back(table.poses[i].position[a]);
          for (int b = 0; b <= a; ++b, ++k) prod[k].push_back(d[a] * d[b]);
        }
        t.push_back(m.dot(table.poses[i].orientation));
      }
      const double w = c.weight();
      EXPECT_TRUE(garrt::testing::mean_matches(in_j, w, std::sqrt(w * (1 - w)))) << name << " weight " << j;
      for (int a = 0, k = 0; a < 3; ++a) {
        EXPECT_TRUE(garrt::testing::mean_matches(coord[a], mu[a], std::sqrt(cov(a, a)))) << name << " mean " << j;
        for (int b = 0; b <= a; ++b, ++k) {
          const double sd = std::sqrt(cov(a, a) * cov(b, b) + cov(a, b) * cov(a, b));
          EXPECT_TRUE(garrt::testing::mean_matches(prod[k], cov(a, b), sd)) << name << " cov " << j;
        }
      }
      const double kappa = c.kappa();
      const double ap = garrt::stats::mean_resultant_length(4, kappa);
      const double var = 1.0 - 3.0 * ap / kappa - ap * ap;
      EXPECT_TRUE(garrt::testing::mean_matches(t, ap, std::sqrt(var))) << name << " mean resultant length " << j;
    }
    (void)n;
  }
}

}  // namespace
