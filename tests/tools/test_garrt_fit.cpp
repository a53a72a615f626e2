// garrt-fit end to end: bad and degenerate input, thread invariance, the files it writes.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtFit : public garrt::testing::ToolTest {
 protected:
  garrt::testing::CommandResult fit(const std::string& args) const { return run_tool(GARRT_FIT_EXE, args); }
  std::string sample(std::size_t n, int seed) const {
    const fs::path out = dir_ / ("s" + std::to_string(n) + "_" + std::to_string(seed) + ".csv");
    const std::string cmd = std::string(GARRT_SAMPLE_EXE) + " " + GARRT_DATA_DIR + "/synthetic/validation.json -n " +
                            std::to_string(n) + " --seed " + std::to_string(seed) + " -q -o " + out.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return out.string();
  }
};

constexpr const char* kHeader = "x,y,z,qw,qx,qy,qz\n";

TEST_F(GarrtFit, BadInputExitsTwoNamingTheProblem) {
  const fs::path out = dir_ / "d.json";
  const struct {
    std::string file, text, args, expect;
  } cases[] = {
      {"empty.csv", "", "", "empty file"},
      {"header.csv", kHeader, "", "no poses to fit"},
      {"zeroq.csv", std::string(kHeader) + "1,2,3,0,0,0,0\n", "", "quaternion length 0"},
      {"nan.csv", std::string(kHeader) + "1,nan,3,1,0,0,0\n", "", "column y: not finite"},
      {"inf.csv", std::string(kHeader) + "1,2,inf,1,0,0,0\n", "", "column z: not finite"},
      {"word.csv", std::string(kHeader) + "1,2,abc,1,0,0,0\n", "", "column z: not a number: 'abc'"},
      {"noq.csv", std::string(kHeader) + "1,2,3,1,0,0,0\n", "--min-quality 0.7", "no 'quality' column"},
      {"lowq.csv", "x,y,z,qw,qx,qy,qz,quality\n1,2,3,1,0,0,0,0.2\n", "--min-quality 0.7", "no pose has quality >= 0.7"},
      // Issue 15: was "garrt::stats::MultivariateNormal: covariance is not finite".
      {"huge.csv", std::string(kHeader) + "1,2,3,1,0,0,0\n1e200,2,3,1,0,0,0\n", "", "huge.csv:3: column x: 1e+200 is beyond"},
  };
  for (const auto& c : cases) {
    const auto r = fit(write(c.file, c.text) + " -o " + out.string() + " --iterations 10 --chains 1 " + c.args);
    EXPECT_EQ(r.code, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << "the message names the file: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.file;
  }
  EXPECT_EQ(fit((dir_ / "missing.csv").string() + " -o " + out.string()).code, 2);
  EXPECT_EQ(fit(sample(20, 1) + " -o " + out.string() + " --kappa-prior 1,2").code, 2);
  EXPECT_EQ(fit(sample(20, 1) + " -o " + out.string() + " --iterations many").code, 2);
  EXPECT_EQ(fit(sample(20, 1) + " -o " + out.string() + " --mode sideways").code, 2);
  {
    const auto r = fit(sample(20, 1) + " -o " + out.string() + " --moves peel");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("split-merge-peel"), std::string::npos) << "the message lists the choices: " << r.err;
  }
  {
    const auto r = fit(sample(20, 1) + " -o " + out.string() + " --moves split-merge-peel --mode position");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--moves gibbs"), std::string::npos) << r.err;
  }
  // Issue 15: --kappa-prior 1e300,1 ended in "slice_sample: shrinkage did not terminate".
  {
    const auto r = fit(sample(20, 1) + " -o " + out.string() + " --kappa-prior 1e300,1");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--kappa-prior"), std::string::npos) << r.err;
  }
  // Issue 15: a floor above the cap names both options and the default floor.
  {
    const auto r = fit(sample(20, 1) + " -o " + out.string() + " --min-iterations 300 --max-iterations 200");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--min-iterations"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--max-iterations"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(GarrtFit, TheMeanPriorIsAnOptionAndIsRecorded) {
  const std::string poses = sample(40, 2);
  const fs::path out = dir_ / "d.json";
  for (const std::string prior : {"", "uniform", "data"}) {
    const auto r = fit(poses + " -o " + out.string() + " --iterations 20 --chains 1 -q" +
                       (prior.empty() ? "" : " --mean-prior " + prior));
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(out);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["fit"]["settings"]["mean_prior"], prior.empty() ? "uniform" : prior);
  }
  const auto bad = fit(poses + " -o " + (dir_ / "e.json").string() + " --mean-prior UNIFORM");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--mean-prior"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "e.json"));
}

TEST_F(GarrtFit, DegenerateInputGivesAWellDefinedFitWithoutNaN) {
  const std::string p = "1,2,3,0,1,0,0\n";
  const struct {
    std::string file, text;
  } cases[] = {
      {"one.csv", std::string(kHeader) + p},
      {"two.csv", std::string(kHeader) + p + p},
      {"same.csv", std::string(kHeader) + p + p + p + p + p + p + p + p},
      {"line.csv", std::string(kHeader) + "0,0,0,1,0,0,0\n1,1,1,1,0,0,0\n2,2,2,1,0,0,0\n3,3,3,0.8,0.6,0,0\n"},
  };
  for (const auto& c : cases) {
    const fs::path out = dir_ / (c.file + ".json");
    const auto r = fit(write(c.file, c.text) + " -o " + out.string() + " --iterations 60 --chains 2 --assignments " +
                       (dir_ / (c.file + ".a.csv")).string());
    ASSERT_EQ(r.code, 0) << c.file << ": " << r.err;
    const std::string text = slurp(out);
    EXPECT_EQ(text.find("null"), std::string::npos) << c.file << ": NaN or Inf written as null";
    EXPECT_EQ(text.find("nan"), std::string::npos) << c.file;
    const auto j = nlohmann::json::parse(text);
    EXPECT_GE(j["components"].size(), 1u);
    EXPECT_GT(j["fit"]["data_regularisation"].get<double>(), 0.0) << c.file;
    const std::string a = slurp(dir_ / (c.file + ".a.csv"));
    EXPECT_EQ(a.find("nan"), std::string::npos) << c.file;
  }
}

TEST_F(GarrtFit, SameComponentsWhateverTheThreadsAndAllFilesWritten) {
  const std::string data = sample(200, 3);
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json", trace = dir_ / "t.csv", assign = dir_ / "as.csv";
  ASSERT_EQ(fit(data + " -o " + a.string() + " --iterations 200 --threads 1 --seed 9 --trace " + trace.string() +
                " --assignments " + assign.string()).code, 0);
  ASSERT_EQ(fit(data + " -o " + b.string() + " --iterations 200 --threads 2 --seed 9").code, 0);
  const auto ja = nlohmann::json::parse(slurp(a)), jb = nlohmann::json::parse(slurp(b));
  EXPECT_EQ(ja["components"], jb["components"]);
  EXPECT_EQ(ja["components"].size(), 3u);
  EXPECT_EQ(ja["fit"]["data"]["fitted"], 200);
  EXPECT_EQ(ja["fit"]["data"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(ja["fit"]["seed"], 9);
  EXPECT_EQ(ja["fit"]["summary"]["kind"], "binder");
  const std::string t = slurp(trace);
  EXPECT_EQ(t.substr(0, t.find('\n')), "iteration,chain,k,k_above_min_weight,alpha,beta,log_likelihood,log_posterior,seconds");
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 1 + 4 * 200);
  const std::string s = slurp(assign);
  EXPECT_EQ(s.substr(0, s.find('\n')), "x,y,z,qw,qx,qy,qz,component,cluster,p0,p1,p2");
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 201);
}

}  // namespace

namespace {

class GarrtFitOutputs : public garrt::testing::ToolTest {};

TEST_F(GarrtFitOutputs, ASecondOutputThatFailsLeavesTheFirstAsItWas) {
  const std::string poses = (dir_ / "p.csv").string();
  const std::string cmd = std::string(GARRT_SAMPLE_EXE) + " " + GARRT_DATA_DIR + "/synthetic/validation.json -n 60 -q -o " + poses;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string density = write("d.json", "OLD\n");
  // The trace fails when it is written (a folder that does not exist is refused before the fit).
  auto r = run_tool(GARRT_FIT_EXE, poses + " -o " + density + " --iterations 20 --trace /dev/full");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(density), "OLD\n");
  // Two outputs on one file: refused before anything is fitted or written.
  const std::string same = write("same.csv", "OLD\n");
  r = run_tool(GARRT_FIT_EXE, poses + " -o " + same + " --iterations 20 --assignments " + same);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o and --assignments name the same file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(same), "OLD\n");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// Defect of 2026-12-27: an output naming a directory, or a file in a folder that does not exist,
// was found when the file was written, after the fit (minutes, then exit 1).
TEST_F(GarrtFitOutputs, AnOutputWhereNoFileCanBePutIsRefusedBeforeTheFit) {
  const std::string poses = (dir_ / "p.csv").string();
  const std::string cmd = std::string(GARRT_SAMPLE_EXE) + " " + GARRT_DATA_DIR + "/synthetic/validation.json -n 200 -q -o " + poses;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  fs::create_directory(dir_ / "adir");
  fs::create_symlink(dir_ / "gone" / "d.json", dir_ / "dangling");
  const std::string adir = (dir_ / "adir").string(), nodir = (dir_ / "nodir" / "t.csv").string();
  const std::string under_file = poses + "/a.csv", density = (dir_ / "d.json").string();
  const struct {
    std::string args, message;
  } cases[] = {
      {"-o " + adir, "-o: '" + adir + "' is a directory"},
      {"-o " + adir + "/", "-o: '" + adir + "/' is a directory"},
      {"-o " + density + " --trace " + nodir,
       "--trace: '" + nodir + "' is in a directory that does not exist ('" + (dir_ / "nodir").string() + "')"},
      {"-o " + density + " --assignments " + under_file,
       "--assignments: '" + under_file + "' is in '" + poses + "', which is not a directory"},
      {"-o " + (dir_ / "dangling").string(),  // a dangling link: the folder of the file it points to
       "-o: '" + (dir_ / "dangling").string() + "' is in a directory that does not exist ('" + (dir_ / "gone").string() + "')"},
  };
  for (const auto& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_tool(std::string("timeout -s KILL 60 ") + GARRT_FIT_EXE, poses + " --iterations 100000 -q " + c.args);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find("garrt-fit: error: " + c.message + "\n"), std::string::npos) << r.err;
    EXPECT_LT(s, 5.0) << "refused before the fit: " << c.args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "nodir")) << "no folder is created";
  EXPECT_FALSE(fs::exists(dir_ / "gone"));
  EXPECT_FALSE(fs::exists(density));
  EXPECT_TRUE(fs::is_empty(dir_ / "adir"));
}

TEST_F(GarrtFit, CapBelowTheDefaultFloorRunsToTheCap) {
  // Issue 15: `--iterations auto --max-iterations 200` was refused ("need 1 <= min_iterations <=
  // max_iterations") under gibbs, whose default floor is 400: the floor now follows the cap.
  const fs::path out = dir_ / "d.json";
  const auto r = fit(sample(40, 2) + " -o " + out.string() + " --moves gibbs --iterations auto --max-iterations 200 --chains 2 -q");
  EXPECT_NE(r.code, 2) << r.err;
  ASSERT_TRUE(fs::exists(out));
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  EXPECT_LE(j["fit"]["iterations_per_chain"].get<int>(), 200);
}

TEST_F(GarrtFit, ObjectNameIsRecordedAsFitObject) {
  // --object: the name garrt-plan and garrt-view compare with the scene's object (fit.object).
  const fs::path out = dir_ / "d.json";
  const std::string poses = sample(40, 2);
  const auto r = fit(poses + " -o " + out.string() + " --object box --iterations 20 --chains 1 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["fit"]["object"], "box");
  ASSERT_EQ(fit(poses + " -o " + out.string() + " --iterations 20 --chains 1 -q").code, 0);
  EXPECT_FALSE(nlohmann::json::parse(slurp(out))["fit"].contains("object"));
  const auto empty = fit(poses + " -o " + (dir_ / "e.json").string() + " --object '' --iterations 20 --chains 1 -q");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("--object"), std::string::npos) << empty.err;
  // A name of two lines, as in a scene's object.name, is no name (it was recorded).
  const auto lines = fit(poses + " -o " + (dir_ / "e.json").string() + " --object \"$(printf 'mug\\nx')\" --iterations 20 --chains 1 -q");
  EXPECT_EQ(lines.code, 2);
  EXPECT_NE(lines.err.find("--object: a name must be one line without control characters"), std::string::npos) << lines.err;
  EXPECT_FALSE(fs::exists(dir_ / "e.json"));
  // Read back, fit.object must be such a name (5 or null were ignored by garrt-plan and garrt-view).
  nlohmann::json d = nlohmann::json::parse(slurp(out));
  for (const nlohmann::json& bad : {nlohmann::json(5), nlohmann::json(nullptr), nlohmann::json("a\nb")}) {
    d["fit"]["object"] = bad;
    std::ofstream(dir_ / "bad.json") << d.dump();
    const auto s = run_tool(GARRT_SAMPLE_EXE, (dir_ / "bad.json").string() + " -n 1 -q -o " + (dir_ / "s.csv").string());
    EXPECT_EQ(s.code, 2) << bad.dump();
    EXPECT_NE(s.err.find("bad.json: fit.object: "), std::string::npos) << s.err;
  }
}

TEST_F(GarrtFit, PeelMovesAreRecorded) {
  const fs::path out = dir_ / "d.json";
  const auto r = fit(sample(300, 4) + " -o " + out.string() + " --moves split-merge-peel --iterations 60 --chains 2 -q");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["fit"]["settings"]["moves"], "split-merge-peel");
  EXPECT_GT(j["fit"]["moves"]["peel_splits_proposed"].get<long>(), 0);
  EXPECT_GT(j["fit"]["moves"]["peel_merges_proposed"].get<long>(), 0);
  EXPECT_GT(j["fit"]["moves"]["splits_proposed"].get<long>(), 0);
}

TEST_F(GarrtFit, SingletonMovesAreRecordedAndNeedSplitMerge) {
  const fs::path out = dir_ / "d.json";
  const auto r = fit(sample(300, 4) + " -o " + out.string() + " --singletons --iterations 60 --chains 2 -q");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["fit"]["settings"]["singletons"], "on");
  EXPECT_EQ(j["fit"]["singletons_from"], 0);
  EXPECT_GT(j["fit"]["moves"]["births_proposed"].get<long>(), 0);
  EXPECT_GT(j["fit"]["moves"]["deaths_proposed"].get<long>(), 0);
  // A fixed count leaves the default (auto) nothing to switch on; --no-singletons never does.
  for (const std::string flag : {"", " --no-singletons"}) {
    const auto off = fit(sample(300, 4) + " -o " + out.string() + flag + " --iterations 20 --chains 2 -q");
    EXPECT_EQ(off.code, 0) << off.err;
    std::ifstream g(out);
    const auto k = nlohmann::json::parse(g);
    EXPECT_EQ(k["fit"]["settings"]["singletons"], flag.empty() ? "auto" : "off");
    EXPECT_FALSE(k["fit"].contains("singletons_from"));
    EXPECT_FALSE(k["fit"]["moves"].contains("births_proposed"));
  }
  const auto both = fit(sample(300, 4) + " -o " + out.string() + " --singletons --no-singletons --iterations 5 -q");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--no-singletons"), std::string::npos) << both.err;
  const auto gibbs = fit(sample(300, 4) + " -o " + out.string() + " --singletons --moves gibbs --iterations 5 -q");
  EXPECT_EQ(gibbs.code, 2);
  EXPECT_NE(gibbs.err.find("--singletons"), std::string::npos) << gibbs.err;
}

TEST_F(GarrtFit, AFitShortOfTheRuleNamesTheChecksItFails) {
  // The warning said "split R-hat still >= 1.01" whichever check failed (an ESS under 100 too).
  const fs::path out = dir_ / "d.json";
  const auto r = fit(sample(300, 4) + " -o " + out.string() + " --iterations 30");
  EXPECT_EQ(r.code, 0) << r.err;
  // Under a fixed --iterations it is a warning, which -q ("nothing but errors") keeps quiet.
  const auto quiet = fit(sample(300, 4) + " -o " + out.string() + " --iterations 30 -q");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  ASSERT_NE(r.err.find("warning: not converged after 30 iterations per chain: "), std::string::npos) << r.err;
  std::ifstream f(out);
  const auto d = nlohmann::json::parse(f)["fit"]["diagnostics"];
  ASSERT_FALSE(d["converged"].get<bool>());
  // Within the warning (the summary line before it prints R-hat of K and the log-posterior too).
  const std::size_t from = r.err.find("warning: not converged");
  const std::size_t rhat_end = r.err.find("(need < 1.01)", from), ess_at = r.err.find("bulk ESS of ", from);
  const std::pair<const char*, const char*> names[] = {{"k", "K"}, {"log_posterior", "the log-posterior"}, {"alpha", "alpha"}};
  for (const auto& [key, label] : names) {
    char rhat[64], ess[64];
    std::snprintf(rhat, sizeof rhat, "%s %.3f", label, d["rhat"][key].get<double>());
    std::snprintf(ess, sizeof ess, "%s %.0f", label, d["ess"][key].get<double>());
    const std::size_t at_r = r.err.find(rhat, from), at_e = r.err.rfind(ess);
    if (d["rhat"][key].get<double>() >= 1.01) {
      EXPECT_TRUE(at_r != std::string::npos && at_r < rhat_end) << key << ": " << r.err;
    } else {
      EXPECT_TRUE(at_r == std::string::npos || rhat_end == std::string::npos || at_r > rhat_end) << key << ": " << r.err;
    }
    if (d["ess"][key].get<double>() < 100.0) {
      EXPECT_TRUE(ess_at != std::string::npos && at_e != std::string::npos && at_e > ess_at) << key << ": " << r.err;
    } else {
      EXPECT_TRUE(at_e == std::string::npos || ess_at == std::string::npos || at_e < ess_at) << key << ": " << r.err;
    }
  }
  // Five draws are too few for the diagnostics (the record's rhat and ess are empty).
  const auto few = fit(sample(300, 4) + " -o " + out.string() + " --iterations 5");
  EXPECT_EQ(few.code, 0) << few.err;
  EXPECT_NE(few.err.find("not converged after 5 iterations per chain: too few draws to check"), std::string::npos)
      << few.err;
}

TEST_F(GarrtFit, MinWeightIsAutoOrANumber) {
  const fs::path out = dir_ / "d.json";
  const std::string data = sample(300, 4);
  const auto r = fit(data + " -o " + out.string() + " --iterations 5 --chains 1 -q");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream f(out);
  EXPECT_EQ(nlohmann::json::parse(f)["fit"]["settings"]["min_weight"], "auto");
  for (const char* bad : {"1.5", "-0.1", "x", "0.05y"}) {
    const auto b = fit(data + " -o " + out.string() + " --iterations 5 --min-weight " + bad + " -q");
    EXPECT_EQ(b.code, 2) << bad;
    EXPECT_NE(b.err.find("--min-weight"), std::string::npos) << b.err;
  }
}

// A small, distinct cluster dropped under --min-weight auto was stated only in the JSON
// (fit.summary.dropped_below_min_weight): stderr said "K = 1".
TEST_F(GarrtFit, DroppedComponentsAreStatedOnStderr) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::string csv = "x,y,z,qw,qx,qy,qz\n";
  for (int i = 0; i < 1010; ++i) {
    const bool far = i % 100 == 99 && i < 1000;  // 10 far poses, turned 180 degrees
    const double x = (far ? 100.0 : 0.0) + noise(rng), y = noise(rng), z = noise(rng);
    csv += std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z) + (far ? ",0,1,0,0\n" : ",1,0,0,0\n");
  }
  const std::string data = write("bigsmall.csv", csv), out = (dir_ / "d.json").string();
  const auto r = fit(data + " -o " + out + " --seed 1 --iterations 300 --chains 2");
  EXPECT_EQ(r.code, 0) << r.err;
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  const int dropped = j["fit"]["summary"]["dropped_below_min_weight"].get<int>();
  ASSERT_GE(dropped, 1) << r.err;
  EXPECT_NE(r.err.find(std::to_string(dropped) + (dropped == 1 ? " component of " : " components of ")), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" dropped under --min-weight auto (--assignments gives their poses the most probable component kept"),
            std::string::npos)
      << r.err;
  const auto kept = fit(data + " -o " + out + " --seed 1 --iterations 300 --chains 2 --min-weight 0");
  EXPECT_EQ(kept.err.find("dropped under"), std::string::npos) << kept.err;
}

TEST_F(GarrtFit, AnExplicitBinderSummaryAboveItsLimitWarnsOnStderr) {
  // Issue 15: --summary binder above 4,000 points fell back to final with only a note in the JSON.
  const fs::path out = dir_ / "d.json";
  const std::string data = sample(4100, 3);
  const auto asked = fit(data + " -o " + out.string() + " --iterations 2 --chains 1 --summary binder");
  EXPECT_EQ(asked.code, 0) << asked.err;
  EXPECT_NE(asked.err.find("warning: --summary binder"), std::string::npos) << asked.err;
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["fit"]["summary"]["kind"], "final");
  EXPECT_TRUE(j["fit"]["summary"].contains("note"));
  // The default summary (binder up to 4,000 poses, final above, as documented) stays quiet.
  const auto by_default = fit(data + " -o " + out.string() + " --iterations 2 --chains 1");
  EXPECT_EQ(by_default.code, 0) << by_default.err;
  EXPECT_EQ(by_default.err.find("--summary binder"), std::string::npos) << by_default.err;
}

}  // namespace

namespace {

// κ priors within the documented rule (a > b > 0, a <= 1e6) with large a and b near a ended in
// "log_vmf_normalizer: kappa must be finite and >= 0, got -nan" (the prior's table stopped before
// its peak); they sample now, under either sampler. One whose mass lies beyond κ = 1e12 is refused.
TEST_F(GarrtFit, KappaPriorsWithLargeAAndBNearASample) {
  const std::string data = sample(100, 1);
  const fs::path out = dir_ / "d.json";
  for (const char* prior : {"1e4,9e3", "1e5,9e4", "5e5,4.5e5", "1e6,9e5", "1e6,999999"}) {
    for (const char* moves : {"split-merge", "gibbs"}) {
      const auto r = fit(data + " -o " + out.string() + " --iterations 20 --chains 2 -q --kappa-prior " + prior +
                         " --moves " + moves);
      EXPECT_EQ(r.code, 0) << prior << " " << moves << ": " << r.err;
    }
  }
  const auto r = fit(data + " -o " + (dir_ / "tiny.json").string() + " --iterations 20 --kappa-prior 1e-320,1e-321");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--kappa-prior: needs a - b >= 1e-9 max(1, a)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a = 1e-320, b = 1e-321"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "tiny.json"));
}

// --assignments on an input that already has `cluster` or `p0..` (garrt-predict's output) wrote a
// CSV with two columns of one name; it is refused before the fit, naming the option and the column.
TEST_F(GarrtFit, AssignmentsRefuseAnInputColumnTheyWouldAdd) {
  const std::string body = "1,2,3,1,0,0,0,1,0.5\n1.1,2,3,1,0,0,0,0,0.5\n";
  const fs::path out = dir_ / "d.json", a = dir_ / "a.csv";
  for (const char* column : {"cluster", "p0", "p12"}) {
    const std::string in = write(std::string(column) + ".csv", std::string("x,y,z,qw,qx,qy,qz,") + column + ",other\n" + body);
    const auto r = fit(in + " -o " + out.string() + " --iterations 20 --assignments " + a.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--assignments: " + in + ": column '" + column + "'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("iterations in"), std::string::npos) << "refused before the fit: " << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(a));
    // Without --assignments the column is only carried along.
    EXPECT_EQ(fit(in + " -o " + out.string() + " --iterations 20 --chains 1 -q").code, 0);
    fs::remove(out);
  }
  // log_density is not a column garrt-fit's assignments add.
  const std::string in = write("ld.csv", "x,y,z,qw,qx,qy,qz,log_density\n1,2,3,1,0,0,0,1\n1.1,2,3,1,0,0,0,0\n");
  EXPECT_EQ(fit(in + " -o " + out.string() + " --iterations 20 --chains 1 -q --assignments " + a.string()).code, 0);
}

// The options' messages name the option and echo the values as given.
TEST_F(GarrtFit, OptionMessagesNameTheOption) {
  const std::string data = sample(20, 1);
  const fs::path out = dir_ / "d.json";
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--iterations 20 --burn-in 20", "--burn-in: must be smaller than --iterations: got --burn-in 20 and --iterations 20"},
      {"--moves foo", "--moves: must be split-merge, split-merge-peel or gibbs, got 'foo'"},
      {"--kappa-prior 4.7,5", "--kappa-prior: needs a > b > 0 (the prior is improper otherwise), got a = 4.7, b = 5"},
  };
  for (const auto& c : cases) {
    const auto r = fit(data + " -o " + out.string() + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
