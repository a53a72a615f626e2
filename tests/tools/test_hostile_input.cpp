// Regression tests of the hostile-input campaign (docs/reliability.md): each command that hung,
// gave a wrong answer with exit 0, lost a file or gave a message naming no option or file.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

std::string spec(const std::string& name) { return std::string(GARRT_DATA_DIR) + "/synthetic/" + name + ".json"; }

class HostileInput : public garrt::testing::ToolTest {
 protected:
  /// Runs a tool under a 60 s guard (`timeout` ends a hang with 124); returns the result and
  /// its wall time.
  garrt::testing::CommandResult timed(const char* exe, const std::string& args, double& seconds) const {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = run_tool(std::string("timeout -s KILL 60 ") + exe, args);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  /// validation.json with `edit` applied, written to the scratch directory.
  std::string edited_spec(const std::string& name, void (*edit)(nlohmann::json&)) const {
    nlohmann::json d = nlohmann::json::parse(slurp(spec("validation")));
    edit(d);
    return write(name, d.dump());
  }
  /// `cd dir_ && exe args`: for relative file names.
  garrt::testing::CommandResult run_here(const std::string& exe, const std::string& args) const {
    return run_tool("cd '" + dir_.string() + "' && " + exe, args);
  }
  /// Runs `exe args` in dir_; expects exit 2 with `message` on standard error and each file of
  /// `kept` (relative to dir_) byte-identical afterwards.
  void expect_input_kept(const char* exe, const std::string& args, const std::string& message,
                         const std::vector<std::string>& kept) const {
    std::vector<std::string> before;
    for (const std::string& name : kept) before.push_back(slurp(dir_ / name));
    const auto r = run_here(exe, args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(slurp(dir_ / kept[i]), before[i]) << args << ": " << kept[i];
  }
  /// Counts of the component column of a garrt-sample CSV.
  static std::vector<int> component_counts(const std::string& csv, int k) {
    std::vector<int> counts(static_cast<std::size_t>(k), 0);
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) ++counts.at(static_cast<std::size_t>(std::stoi(line.substr(line.rfind(',') + 1))));
    return counts;
  }
};

TEST_F(HostileInput, SampleWithKappaUpToTheLargestDoubleEnds) {
  for (const char* kappa : {"1e200", "1e300", "1.7976931348623157e308"}) {
    const std::string d = write("k.json", [&] {
      nlohmann::json j = nlohmann::json::parse(slurp(spec("validation")));
      j["components"][2]["orientation"]["kappa"] = std::stod(kappa);
      return j.dump();
    }());
    for (const char* extra : {"", " --truncate", " --truncate --orientation-mass 1e-9"}) {
      double s = 0.0;
      const auto r = timed(GARRT_SAMPLE_EXE, d + " -n 2000 -q -o " + (dir_ / "k.csv").string() + extra, s);
      EXPECT_EQ(r.code, 0) << "kappa " << kappa << extra << ": " << r.err;
      EXPECT_LT(s, 20.0) << "kappa " << kappa << extra;
    }
  }
}

TEST_F(HostileInput, TruncationAtTheEdgesOfItsRangeEnds) {
  for (const char* opt : {"--orientation-mass 1e-9", "--sigma 0.01", "--sigma 1e-300", "--sigma 1e-300 --orientation-mass 1e-9"}) {
    double s = 0.0;
    const auto r = timed(GARRT_SAMPLE_EXE, spec("validation") + " -n 1000 --truncate -q -o " + (dir_ / "t.csv").string() + " " + opt, s);
    EXPECT_EQ(r.code, 0) << opt << ": " << r.err;
    EXPECT_LT(s, 20.0) << opt;
    const std::string csv = slurp(dir_ / "t.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1001) << opt;
  }
}

TEST_F(HostileInput, WeightsNearTheLargestDoubleAreStillEqual) {
  const std::string d = edited_spec("w.json", [](nlohmann::json& j) {
    for (auto& c : j["components"]) c["weight"] = 1e308;
  });
  const auto r = run_tool(GARRT_SAMPLE_EXE, d + " -n 3000 -q -o " + (dir_ / "w.csv").string());
  ASSERT_EQ(r.code, 0) << r.err;
  // Each of the three components has probability 1/3: 1000 ± 26 draws; 800 is 7.7 sd away.
  for (int c : component_counts(slurp(dir_ / "w.csv"), 3)) EXPECT_GT(c, 800);
}

TEST_F(HostileInput, SeedsThatCannotBeRepresentedAreRefused) {
  const std::string out = " -n 5 -q -o " + (dir_ / "s.csv").string();
  for (const char* seed : {"-1", "18446744073709551616", "1e23", "1.5", "0x10", "", "99999999999999999999999"}) {
    const auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + out + " --seed '" + seed + "'");
    EXPECT_EQ(r.code, 2) << "seed '" << seed << "'";
    EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "s.csv"));
  EXPECT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + out + " --seed 18446744073709551615").code, 0);
  EXPECT_EQ(run_tool(GARRT_FIT_EXE, "x.csv -o d.json --seed -1").code, 2);
}

TEST_F(HostileInput, HugeNumbersInMessagesStayShort) {
  const auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " --truncate --sigma 1.8e308 -o x.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sigma"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'1.8e308'"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 200u) << r.err;
  for (const char* v : {"nan", "inf", "-inf", "1e999"}) {
    const auto bad = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " --truncate --sigma " + v + " -o x.csv");
    EXPECT_EQ(bad.code, 2) << v;
    EXPECT_NE(bad.err.find("--sigma: must be a finite number > 0"), std::string::npos) << bad.err;
  }
  const auto nan_mass = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " --truncate --orientation-mass nan -o x.csv");
  EXPECT_EQ(nan_mass.code, 2) << "CLI::Range alone lets NaN through";
}

TEST_F(HostileInput, AFullDiskNamesTheReasonAndTheHelpsLargestCountStreams) {
  // Linux's always-full device stands in for a full disk (Debian has it; so does CI's machine).
  ASSERT_TRUE(fs::exists("/dev/full")) << "this test needs /dev/full";
  const auto small = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 100000 -q -o /dev/full");
  EXPECT_EQ(small.code, 1);
  EXPECT_NE(small.err.find("/dev/full"), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("No space left on device"), std::string::npos) << small.err;
  // 2^40 poses: streamed in chunks, so the first failed chunk ends the run (no std::bad_alloc).
  double s = 0.0;
  const auto huge = timed(GARRT_SAMPLE_EXE, spec("validation") + " -n 1099511627776 -q -o /dev/full", s);
  EXPECT_EQ(huge.code, 1) << huge.err;
  EXPECT_NE(huge.err.find("No space left on device"), std::string::npos) << huge.err;
  EXPECT_EQ(huge.err.find("bad_alloc"), std::string::npos) << huge.err;
  EXPECT_LT(s, 20.0);
}

// ---- the defects of the option checks found on 2026-12-24 (docs/reliability.md) ----

/// `cd DIR && EXE`: for relative output names.
std::string in_dir(const fs::path& dir, const char* exe) { return "cd '" + dir.string() + "' && " + exe; }

TEST_F(HostileInput, TwoOutputsNamingOneFileAreRefusedAlsoBeforeItExists) {
  const std::string poses = (dir_ / "v.csv").string();
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 60 -q -o " + poses).code, 0);
  fs::create_directory(dir_ / "adir");
  const std::pair<const char*, std::string> fits[] = {{"--trace", "./n.json"},
                                                      {"--assignments", (dir_ / "n.json").string()},
                                                      {"--trace", "adir/../n.json"}};
  for (const auto& [option, other] : fits) {
    const auto r = run_tool(in_dir(dir_, GARRT_FIT_EXE), std::string("v.csv -o n.json --iterations 20 -q ") + option + " " + other);
    EXPECT_EQ(r.code, 2) << option << ' ' << other << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("-o and ") + option + " name the same file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "n.json")) << option << ' ' << other;
  }
  for (const std::string& args : {std::string("-o c.csv --truth ./c.csv"), std::string("--targets c.csv --truth ./c.csv"),
                                  "-o c.csv --targets ../" + dir_.filename().string() + "/c.csv"}) {
    const auto r = run_tool(in_dir(dir_, GARRT_COHORT_EXE), args + " -q --patients 1 --controls 0 --repetitions 1");
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("name the same file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "c.csv")) << args;
  }
#ifdef GARRT_PLAN_EXE
  // Tools with two outputs that did not check them: refused before the scene is even read.
  auto r = run_tool(in_dir(dir_, GARRT_PLAN_EXE), "nosuch.yaml -o r.json --benchmark-log ./r.json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o and --benchmark-log name the same file"), std::string::npos) << r.err;
  r = run_tool(in_dir(dir_, GARRT_SCENE_EXE), "nosuch.yaml -o x.svg --html ./x.svg");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o and --html name the same file"), std::string::npos) << r.err;
#endif
}

TEST_F(HostileInput, IntegerOptionsAreDecimal) {
  const std::string csv = (dir_ / "s.csv").string();
  const auto rows = [&] {
    const std::string t = slurp(csv);
    return std::count(t.begin(), t.end(), '\n') - 1;
  };
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 010 -q -o " + csv).code, 0);
  EXPECT_EQ(rows(), 10) << "-n 010 is ten poses (CLI11 alone read octal: 8)";
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 0 -q -o " + csv).code, 0);
  EXPECT_EQ(rows(), 0);
  for (const char* bad : {"0x10", "0X10", "1e3", "0b1", "10.0", "+", " 10"}) {
    const auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -q -o " + csv + " -n '" + bad + "'");
    EXPECT_EQ(r.code, 2) << "-n '" << bad << "': " << r.err;
    EXPECT_NE(r.err.find("--count"), std::string::npos) << r.err;
  }
  // Seeds: "010" is 10 and "08" is 8 (CLI11 alone: 8, and "Could not convert").
  const std::string a = (dir_ / "a.csv").string(), b = (dir_ / "b.csv").string();
  for (const auto& [padded, plain] : {std::pair<const char*, const char*>{"010", "10"}, {"08", "8"}, {"000", "0"}}) {
    ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 20 -q --seed " + padded + " -o " + a).code, 0) << padded;
    ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 20 -q --seed " + plain + " -o " + b).code, 0);
    EXPECT_EQ(slurp(a), slurp(b)) << "--seed " << padded;
  }
  // garrt-fit records the seed it used; --max-iterations 0x20 is refused, not 32.
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 60 -q -o " + csv).code, 0);
  const std::string d = (dir_ / "d.json").string();
  auto r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " --iterations 20 --seed 010 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(d))["fit"]["seed"], 10);
  r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " --max-iterations 0x20 -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--max-iterations"), std::string::npos) << r.err;
  // Hexadecimal numbers are refused in every number option (strtod read 0x0.1 as 0.0625); a
  // subnormal is a number (std::stod threw for it: "--min-weight 1e-310 ... not in [0, 1)").
  for (const char* bad : {"--min-weight 0x0.1", "--kappa-prior 0x5,0x4", "--kappa-prior 5,0X4"}) {
    r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " -q " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << r.err;
  }
  r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " -q --iterations 20 --min-weight 1e-310");
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 3 -q --truncate --sigma 0x2 -o " + csv);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--sigma"), std::string::npos) << r.err;
  // Beyond the 64-bit type, or negative for an unsigned one: refused (CLI11 saturated or wrapped them).
  for (const char* bad : {"99999999999999999999", "18446744073709551616", "-1"}) {
    r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " --max-iterations " + bad + " -q");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--max-iterations"), std::string::npos) << r.err;
  }
  r = run_tool(GARRT_FIT_EXE, csv + " -o " + d + " --chains 0x2 -q");
  EXPECT_EQ(r.code, 2) << r.err;
}

// Every option's default is in the help, as the code has it (garrt-fit showed none of its 12).
TEST_F(HostileInput, HelpShowsTheDefaults) {
  const std::vector<std::pair<const char*, std::vector<std::string>>> tools = {
      {GARRT_FIT_EXE, {"--chains INT:in [1 - 64]=4", "--seed UINT=1", "--kappa-prior FLOAT=1,0.99", "--auxiliary INT:in [1 - 50]=3",
                       "=joint", "=product", "=antipodal-vmf", "--iterations TEXT=auto", "--max-iterations INT=20000",
                       "=binder", "--units TEXT=cm"}},
      {GARRT_COHORT_EXE, {"=recordings.csv", "=targets.csv", "=15", "=13", "=20", "=M1,M2,M5", "--seed UINT=1"}},
      {GARRT_STROKE_EXE, {"=group", "--chains INT:in [1 - 64]=4", "--seed UINT=1", "--kappa-prior FLOAT=1,0.99"}},
      {GARRT_SAMPLE_EXE, {"=1000", "=0.997"}}};
  for (const auto& [exe, shown] : tools) {
    const std::string help = (dir_ / "help.txt").string();
    ASSERT_EQ(std::system((std::string(exe) + " --help > " + help).c_str()), 0) << exe;
    const std::string text = slurp(help);
    for (const auto& s : shown) EXPECT_NE(text.find(s), std::string::npos) << exe << ": " << s << "\n" << text;
    EXPECT_NE(text.find("--seed"), std::string::npos);
  }
}

TEST_F(HostileInput, OrientationMassCheckAndHelpAgree) {
  const std::string out = " --truncate -n 200 -q -o " + (dir_ / "m.csv").string();
  for (const char* ok : {"0.999999999", "0.9999999999", "0.9999999999999999", "1e-9"}) {
    const auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + out + " --orientation-mass " + ok);
    EXPECT_EQ(r.code, 0) << ok << ": " << r.err;
  }
  const auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + out + " --orientation-mass 1");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--orientation-mass: must be a number in [1e-09 - 1), got '1'"), std::string::npos) << r.err;
  const std::string help = (dir_ / "help.txt").string();
  ASSERT_EQ(std::system((std::string(GARRT_SAMPLE_EXE) + " --help > " + help).c_str()), 0);
  EXPECT_NE(slurp(help).find("FLOAT:in [1e-09 - 1)"), std::string::npos) << slurp(help);
}

TEST_F(HostileInput, SubnormalOptionValuesAreNumbers) {
  const std::string out = " -n 100 -q -o " + (dir_ / "t.csv").string();
  for (const char* sigma : {"1e-310", "4.9406564584124654e-324", "2.2250738585072014e-308"}) {
    double s = 0.0;
    const auto r = timed(GARRT_SAMPLE_EXE, spec("validation") + out + " --truncate --sigma " + sigma, s);
    EXPECT_EQ(r.code, 0) << "--sigma " << sigma << ": " << r.err;
  }
  // 1e-400 rounds to 0: a number (here refused as not > 0, which it is once read).
  auto r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + out + " --truncate --sigma 1e-400");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sigma: must be a finite number > 0"), std::string::npos) << r.err;
  const std::string poses = write("q.csv", "x,y,z,qw,qx,qy,qz,quality\n0,0,0,1,0,0,0,0.5\n1,0,0,1,0,0,0,0.5\n"
                                          "0,1,0,1,0,0,0,0.5\n0,0,1,0,1,0,0,0.5\n");
  r = run_tool(GARRT_FIT_EXE, poses + " -o " + (dir_ / "d.json").string() + " --iterations 20 -q --min-quality 1e-400");
  EXPECT_EQ(r.code, 0) << r.err;
  r = run_tool(GARRT_FIT_EXE, poses + " -o " + (dir_ / "d.json").string() + " --iterations 20 -q --min-quality -1e-320");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(HostileInput, AFailedWriteToStandardOutputNamesTheReason) {
  ASSERT_TRUE(fs::exists("/dev/full")) << "this test needs /dev/full";
  const fs::path err = dir_ / "err.txt";
  const int status =
      std::system((std::string(GARRT_SAMPLE_EXE) + " " + spec("validation") + " -n 3 -q > /dev/full 2> " + err.string()).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(slurp(err).find("standard output: write failed: No space left on device"), std::string::npos) << slurp(err);
}

// `garrt-sample ... -o /dev/stdout >> log.txt` replaced log.txt: /dev/stdout was followed through
// /proc/self/fd/1 to log.txt, a new file renamed over it (its contents lost, exit 0) and the
// shell's descriptor left on the deleted file. An output naming a descriptor is written to it.
TEST_F(HostileInput, AnOutputNamingStandardOutputIsWrittenToItNeverReplacingItsFile) {
  const fs::path log = dir_ / "log.txt";
  const fs::path err = dir_ / "err.txt";
  write("log.txt", "keep\n");
  const std::string sample = std::string(GARRT_SAMPLE_EXE) + " " + spec("validation") + " -n 2 -q";
  int status = std::system((sample + " -o /dev/stdout >> " + log.string() + " 2> " + err.string()).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(err);
  std::string text = slurp(log);
  EXPECT_EQ(text.rfind("keep\nx,y,z,qw,qx,qy,qz,component\n", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4) << text;
  // Written at the descriptor's offset, between what the shell wrote before and after (/dev/fd/1).
  const fs::path out = dir_ / "out.txt";
  status = std::system(("{ echo '# header'; " + sample + " -o /dev/fd/1; echo '# footer'; } > " + out.string() +
                        " 2> " + err.string()).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(err);
  text = slurp(out);
  EXPECT_EQ(text.rfind("# header\nx,y,z,", 0), 0u) << text;
  EXPECT_EQ(text.substr(text.size() - 9), "# footer\n") << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5) << text;
  EXPECT_EQ(files_in_dir(), 3u);  // log.txt, out.txt, err.txt: no temporary
}

// `-o /dev/stdout >&-` failed after the work with "cannot create temporary file '/proc/self/fd/1.tmp-…'".
TEST_F(HostileInput, AnOutputNamingAClosedDescriptorIsRefusedBeforeTheWork) {
  const fs::path err = dir_ / "err.txt";
  for (const char* name : {"/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
    const int status = std::system((std::string(GARRT_SAMPLE_EXE) + " " + spec("validation") + " -n 2 -q -o " + name +
                                    " >&- 2> " + err.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << name << ": " << slurp(err);
    EXPECT_NE(slurp(err).find(std::string("-o: '") + name + "' names standard output, which is closed"), std::string::npos)
        << slurp(err);
  }
}

// Two names of one descriptor, or a descriptor and the file it is open on, are one output.
TEST_F(HostileInput, AnOutputNamingStandardOutputAndItsFileAreOneOutput) {
  const fs::path log = dir_ / "log.txt";
  const fs::path err = dir_ / "err.txt";
  write("log.txt", "keep\n");
  for (const std::string& other : {std::string("/dev/fd/1"), std::string("/proc/thread-self/fd/1"), log.string()}) {
    const int status = std::system((std::string(GARRT_FIT_EXE) + " nosuch.csv -q -o /dev/stdout --trace " + other +
                                    " >> " + log.string() + " 2> " + err.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << other << ": " << slurp(err);
    EXPECT_NE(slurp(err).find("-o and --trace name the same file"), std::string::npos) << other << ": " << slurp(err);
  }
  EXPECT_EQ(slurp(log), "keep\n");
  // On a pipe: /proc/thread-self/fd/1 leads to /proc/<pid>/task/<tid>/fd, and its "pipe:[N]" was
  // compared there, not as the pipe /dev/stdout names: the two outputs were not refused.
  std::system((std::string(GARRT_FIT_EXE) + " nosuch.csv -q -o /dev/stdout --trace /proc/thread-self/fd/1 2> " +
               err.string() + " | cat > /dev/null").c_str());
  EXPECT_NE(slurp(err).find("-o and --trace name the same file"), std::string::npos) << slurp(err);
}

// Standard output and standard error on one pipe or terminal (`2>&1`) are two streams written in
// turn, as is the null device named twice: they were refused as "the same file".
TEST_F(HostileInput, TwoStreamsOnOnePipeAreTwoOutputs) {
  const std::string poses = (dir_ / "v.csv").string(), both = (dir_ / "both.txt").string();
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 40 -q -o " + poses).code, 0);
  const std::string fit = std::string(GARRT_FIT_EXE) + " " + poses + " -q --iterations 10 --chains 1 ";
  const int status = std::system((fit + "-o /dev/stdout --trace /dev/stderr 2>&1 | cat > " + both).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << slurp(both);
  EXPECT_NE(slurp(both).find("\"format\": \"garrt-density\""), std::string::npos) << slurp(both);
  EXPECT_NE(slurp(both).find("iteration,chain,k,"), std::string::npos) << slurp(both);
  EXPECT_EQ(run_tool(fit, "-o /dev/null --trace /dev/null").code, 0);
  // Two descriptors opened on one file each have their own offset: the trace overwrote the JSON.
  const std::string log = (dir_ / "log.txt").string();
  const int same = std::system((fit + "-o /dev/stdout --trace /dev/stderr >" + log + " 2>" + log).c_str());
  ASSERT_TRUE(WIFEXITED(same));
  EXPECT_EQ(WEXITSTATUS(same), 2) << slurp(log);
  EXPECT_NE(slurp(log).find("-o and --trace name the same file"), std::string::npos) << slurp(log);
}

TEST_F(HostileInput, TextOfTheRecordMustBeUtf8AndAnyFileNameCanBeFitted) {
  const std::string poses = (dir_ / "v.csv").string();
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 60 -q -o " + poses).code, 0);
  const std::string d = (dir_ / "d.json").string();
  for (const char* option : {"--units", "--object"}) {
    double s = 0.0;
    const auto r = timed(GARRT_FIT_EXE, poses + " -o " + d + " --iterations 2000 -q " + option + " '\xff'", s);  // the byte itself (sh has no $'...')
    EXPECT_EQ(r.code, 2) << option << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(option) + ": must be valid UTF-8"), std::string::npos) << r.err;
    EXPECT_LT(s, 5.0) << "refused before the fit";
  }
  EXPECT_FALSE(fs::exists(d));
  // A file name with a byte that is not UTF-8: fitted, recorded with U+FFFD in its place.
  const fs::path odd = dir_ / "v\xff.csv";
  fs::copy_file(poses, odd);
  const auto r = run_tool(GARRT_FIT_EXE, "'" + odd.string() + "' -o " + d + " --iterations 20 -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string file = nlohmann::json::parse(slurp(d))["fit"]["data"]["file"].get<std::string>();
  EXPECT_EQ(file, (dir_ / "v\xef\xbf\xbd.csv").string());
}

TEST_F(HostileInput, EmptyOutputNamesAreRefusedNamingTheOption) {
  const std::string poses = (dir_ / "v.csv").string();
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 60 -q -o " + poses).code, 0);
  double s = 0.0;
  auto r = timed(GARRT_FIT_EXE, poses + " -o '' --iterations 1000 -q", s);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: an empty file name"), std::string::npos) << r.err;
  EXPECT_LT(s, 5.0) << "refused before the fit";
  r = run_tool(GARRT_FIT_EXE, poses + " -o d.json --trace '' --iterations 20 -q");
  EXPECT_NE(r.err.find("--trace: an empty file name"), std::string::npos) << r.err;
  r = run_tool(GARRT_PREDICT_EXE, spec("validation") + " " + poses + " -o ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: an empty file name"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("v.csv"), std::string::npos) << "the input file is not to blame: " << r.err;
  r = run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 3 -o ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: an empty file name"), std::string::npos) << r.err;
  r = run_tool(GARRT_COHORT_EXE, "--truth '' --patients 1 --controls 0 --repetitions 1 -q -o " + (dir_ / "c.csv").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--truth: an empty file name"), std::string::npos) << r.err;
}

// Defect of 2026-12-27: an output naming a directory, or a file in a folder that does not exist, was
// found only when the file was written, after the work (exit 1). Every tool now refuses it before
// reading its inputs (the inputs named here do not exist and are not blamed), exit 2 naming the option.
TEST_F(HostileInput, OutputsWhereNoFileCanBePutAreRefusedBeforeTheWork) {
  fs::create_directory(dir_ / "adir");
  const std::string adir = (dir_ / "adir").string(), nodir = (dir_ / "nodir" / "x").string();
  const std::string dir_message = "' is a directory", nodir_message = "' is in a directory that does not exist ('";
  const std::string cohort = " -q --patients 1 --controls 0 --repetitions 1";
  struct Case {
    const char* exe;
    std::string args, message;
  };
  std::vector<Case> cases = {
      {GARRT_SAMPLE_EXE, "nosuch.json -n 3 -o " + adir, "-o: '" + adir + dir_message},
      {GARRT_SAMPLE_EXE, "nosuch.json -n 3 -o " + nodir, "-o: '" + nodir + nodir_message},
      {GARRT_PREDICT_EXE, "nosuch.json nosuch.csv -o " + adir, "-o: '" + adir + dir_message},
      {GARRT_COHORT_EXE, "-o " + adir + cohort, "-o: '" + adir + dir_message},
      {GARRT_COHORT_EXE, "-o c.csv --targets " + nodir + cohort, "--targets: '" + nodir + nodir_message},
      {GARRT_COHORT_EXE, "-o c.csv --truth " + adir + cohort, "--truth: '" + adir + dir_message},
#ifdef GARRT_PLAN_EXE
      {GARRT_PLAN_EXE, "nosuch.yaml -o " + adir, "-o: '" + adir + dir_message},
      {GARRT_PLAN_EXE, "nosuch.yaml -o r.json --benchmark-log " + nodir, "--benchmark-log: '" + nodir + nodir_message},
      {GARRT_SCENE_EXE, "nosuch.yaml -o " + nodir, "-o: '" + nodir + nodir_message},
      {GARRT_SCENE_EXE, "nosuch.yaml --obj " + adir, "--obj: '" + adir + dir_message},
      {GARRT_SCENE_EXE, "nosuch.yaml --html " + adir, "--html: '" + adir + dir_message},
      {GARRT_GRASPMAP_EXE, "--object nosuch.yaml -o " + adir, "-o: '" + adir + dir_message},
      {GARRT_MESH_EXE, "--box 0.1,0.1,0.1 -o " + nodir, "-o: '" + nodir + nodir_message},
#endif
  };
  for (const auto& c : cases) {
    const auto r = run_tool(in_dir(dir_, c.exe), c.args);
    EXPECT_EQ(r.code, 2) << c.exe << ' ' << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(": error: " + c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("nosuch"), std::string::npos) << "refused before the inputs are read: " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "nodir")) << "no folder is created";
  EXPECT_TRUE(fs::is_empty(dir_ / "adir"));
  EXPECT_EQ(files_in_dir(), 0u);
}

// A folder the user may not write is refused before the work, as a missing one is (it was found
// when the file was written: garrt-fit fitted for minutes, then exit 1). As root, whose permissions
// nothing denies, the tools run as user nobody (setpriv), as the owner otherwise.
TEST_F(HostileInput, OutputsInAFolderThatCannotBeWrittenAreRefusedBeforeTheWork) {
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  fs::permissions(dir_, fs::perms::all);
  const fs::path locked = dir_ / "locked";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const std::string denied = "', where no file can be created (Permission denied)";
  auto r = run_tool(as_user + GARRT_SAMPLE_EXE, "nosuch.json -n 3 -o " + (locked / "s.csv").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: '" + (locked / "s.csv").string() + "' is in '" + locked.string() + denied), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("nosuch"), std::string::npos) << "refused before the inputs are read: " << r.err;
  for (const fs::path& report : {locked, locked / "new" / "report"}) {
    r = run_tool(as_user + GARRT_STROKE_EXE, "nosuch.csv --targets nosuch.csv -o " + report.string());
    EXPECT_EQ(r.code, 2) << r.err;
    const std::string tail = report == locked ? "" : ": '" + locked.string() + "'";
    EXPECT_NE(r.err.find("-o: '" + report.string() + "'" + tail + " cannot be written (Permission denied)"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("nosuch"), std::string::npos) << "refused before the inputs are read: " << r.err;
  }
  // A relative report path without an existing parent is made in the working directory.
  for (const char* report : {"newrep", "sub/newrep"}) {
    r = run_tool("cd " + locked.string() + " && " + as_user + GARRT_STROKE_EXE,
                 std::string("nosuch.csv --targets nosuch.csv -o ") + report);
    EXPECT_EQ(r.code, 2) << report << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("-o: '") + report + "': '.' cannot be written (Permission denied)"), std::string::npos)
        << r.err;
  }
  EXPECT_TRUE(fs::is_empty(locked));
}

// garrt-stroke's -o is a report directory, created with its parents when missing (docs/stroke.md):
// an existing directory is its output, and a file where the directory should be is refused before
// the work.
TEST_F(HostileInput, TheStrokeReportDirectoryMustNotBeAFile) {
  const std::string file = write("f.txt", "x"), in = " --targets nosuch.csv -o ";
  auto r = run_tool(GARRT_STROKE_EXE, "nosuch.csv" + in + file);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: '" + file + "' is not a directory"), std::string::npos) << r.err;
  r = run_tool(GARRT_STROKE_EXE, "nosuch.csv" + in + file + "/report/deeper");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o: '" + file + "/report/deeper': '" + file + "' is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("nosuch"), std::string::npos) << "refused before the inputs are read: " << r.err;
  // A directory, existing or not (nor its parents): the inputs are read (and here missing).
  fs::create_directory(dir_ / "report");
  for (const fs::path& report : {dir_ / "report", dir_ / "new" / "report"}) {
    r = run_tool(GARRT_STROKE_EXE, "nosuch.csv" + in + report.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("nosuch.csv"), std::string::npos) << r.err;
  }
  r = run_tool(GARRT_STROKE_EXE, "nosuch.csv" + in + "''");
  EXPECT_NE(r.err.find("-o: an empty file name"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(file), "x");
}

TEST_F(HostileInput, ASensorGivenTwiceIsRefused) {
  for (const char* sensors : {"M1 M2 M5 M2", "M1,M2,M5,M2", "M1,M1"}) {
    const auto r = run_tool(GARRT_COHORT_EXE, std::string("-q --patients 1 --controls 0 --repetitions 1 -o ") +
                                                  (dir_ / "c.csv").string() + " --targets " + (dir_ / "t.csv").string() +
                                                  " --sensors " + sensors);
    EXPECT_EQ(r.code, 2) << sensors << ": " << r.err;
    EXPECT_NE(r.err.find("--sensors: M"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  }
  EXPECT_EQ(files_in_dir(), 0u);
}

// The generator's own messages named neither option: "garrt::motion::generate_cohort: unknown sensor ''".
TEST_F(HostileInput, CohortOptionErrorsNameTheOption) {
  const std::pair<std::string, std::string> cases[] = {
      {"--sensors ''", "--sensors: an empty sensor name"},
      {"--sensors m1", "--sensors: unknown sensor 'm1' (the sensors are M1..M5)"},
      {"--sensors M1,M6", "--sensors: unknown sensor 'M6'"},
      {"--patients 0 --controls 0", "--patients, --controls: at least one subject is needed"}};
  for (const auto& [args, message] : cases) {
    const auto r = run_here(GARRT_COHORT_EXE, "-q --repetitions 1 -o c.csv --targets t.csv " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("garrt-cohort: error: " + message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(files_in_dir(), 0u);
}

// ---- the defect of 2026-12-25: an output naming one of the tool's inputs replaced it, exit 0 ----

TEST_F(HostileInput, AnOutputNamingAnInputOfTheFitIsRefused) {
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 60 -q -o " + (dir_ / "v.csv").string()).code, 0);
  fs::create_symlink("v.csv", dir_ / "link.csv");
  const std::string fit = " --iterations 20 --chains 1 -q";
  const std::pair<std::string, std::string> cases[] = {
      {"v.csv -o v.csv", "-o: 'v.csv' is the input poses file (an output would replace it)"},
      {"v.csv -o ./v.csv", "-o: './v.csv' is the input poses file 'v.csv'"},
      {"v.csv -o link.csv", "-o: 'link.csv' is the input poses file 'v.csv'"},
      {"link.csv -o " + (dir_ / "v.csv").string(), "is the input poses file 'link.csv'"},
      {"v.csv -o n.json --trace v.csv", "--trace: 'v.csv' is the input poses file"},
      {"v.csv -o n.json --assignments ./link.csv", "--assignments: './link.csv' is the input poses file 'v.csv'"},
      {"/dev/stdin -o v.csv < v.csv", "-o: 'v.csv' is the input poses file '/dev/stdin'"}};
  for (const auto& [args, message] : cases) expect_input_kept(GARRT_FIT_EXE, args + fit, message, {"v.csv"});
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "n.json"));
  // Standard input on a pipe and outputs written through are no input file: they keep working.
  EXPECT_EQ(run_here("cat v.csv | " + std::string(GARRT_FIT_EXE), "/dev/stdin -o /dev/stdout" + fit).code, 0);
  EXPECT_EQ(run_here(GARRT_FIT_EXE, "v.csv -o /dev/null --trace /dev/null" + fit).code, 0);
}

TEST_F(HostileInput, AnOutputNamingADensityOrPosesInputIsRefused) {
  write("d.json", slurp(spec("validation")));
  ASSERT_EQ(run_tool(GARRT_SAMPLE_EXE, spec("validation") + " -n 20 -q -o " + (dir_ / "v.csv").string()).code, 0);
  fs::create_symlink("d.json", dir_ / "link.json");
  const std::vector<std::string> kept{"d.json", "v.csv"};
  expect_input_kept(GARRT_PREDICT_EXE, "d.json v.csv -o d.json", "-o: 'd.json' is the input density file", kept);
  expect_input_kept(GARRT_PREDICT_EXE, "d.json v.csv -o ./v.csv", "-o: './v.csv' is the input poses file 'v.csv'", kept);
  expect_input_kept(GARRT_PREDICT_EXE, "link.json v.csv -o d.json", "is the input density file 'link.json'", kept);
  expect_input_kept(GARRT_SAMPLE_EXE, "d.json -n 5 -q -o d.json", "-o: 'd.json' is the input density file", kept);
  expect_input_kept(GARRT_SAMPLE_EXE, "d.json -n 5 -q -o link.json", "-o: 'link.json' is the input density file 'd.json'", kept);
  EXPECT_EQ(run_here(GARRT_PREDICT_EXE, "d.json v.csv -o p.csv").code, 0);
  EXPECT_EQ(run_here(GARRT_SAMPLE_EXE, "d.json -n 5 -q -o /dev/stdout").code, 0);
}

TEST_F(HostileInput, AnInputInTheStrokeReportDirectoryIsRefused) {
  fs::create_directory(dir_ / "rep");
  ASSERT_EQ(run_here(GARRT_COHORT_EXE, "-q --patients 1 --controls 1 --repetitions 2 -o rep/trials.csv --targets rep/summary.md").code, 0);
  const std::vector<std::string> kept{"rep/trials.csv", "rep/summary.md"};
  const std::string fit = " --iterations 20 --chains 1 -q";
  expect_input_kept(GARRT_STROKE_EXE, "rep/trials.csv --targets rep/summary.md -o rep" + fit,
                    "-o: 'rep/trials.csv' is the input recordings file (an output would replace it)", kept);
  expect_input_kept(GARRT_STROKE_EXE, "rep/trials.csv --targets rep/summary.md -o ./rep/" + fit,
                    "-o: './rep/trials.csv' is the input recordings file 'rep/trials.csv'", kept);
  fs::rename(dir_ / "rep" / "trials.csv", dir_ / "rec.csv");
  expect_input_kept(GARRT_STROKE_EXE, "rec.csv --targets rep/summary.md -o rep" + fit,
                    "-o: 'rep/summary.md' is the --targets file", {"rec.csv", "rep/summary.md"});
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "rep"), fs::directory_iterator()), 1);  // nothing written
}

#ifdef GARRT_PLAN_EXE
TEST_F(HostileInput, AnOutputNamingAnInputOfThePlannerOrViewerIsRefused) {
  write("d.json", slurp(std::string(GARRT_DATA_DIR) + "/objects/mug/density.json"));
  std::string scene = slurp(std::string(GARRT_DATA_DIR) + "/scenes/env1.yaml");
  for (std::size_t p = scene.find("../"); p != std::string::npos; p = scene.find("../", p))
    scene.replace(p, 3, std::string(GARRT_DATA_DIR) + "/");
  const std::string density_line = "density: " + std::string(GARRT_DATA_DIR) + "/objects/mug/density.json";
  scene.replace(scene.find(density_line), density_line.size(), "density: d.json");
  write("s.yaml", scene);
  const std::vector<std::string> kept{"d.json", "s.yaml"};
  const std::string plan = " --runs 1 --max-iterations 200 -q";
  expect_input_kept(GARRT_PLAN_EXE, "s.yaml --density d.json -o d.json" + plan, "-o: 'd.json' is the --density file", kept);
  expect_input_kept(GARRT_PLAN_EXE, "s.yaml -o r.json --benchmark-log ./s.yaml" + plan,
                    "--benchmark-log: './s.yaml' is the input scene file 's.yaml'", kept);
  expect_input_kept(GARRT_PLAN_EXE, "s.yaml -o d.json" + plan, "-o: 'd.json' is the object.density file", kept);
  expect_input_kept(GARRT_SCENE_EXE, "s.yaml -o s.yaml", "-o: 's.yaml' is the input scene file", kept);
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));
}

// Files that an input names (a mesh named by an object file, the gripper and object files of a
// scene, a mesh obstacle) are inputs too: an output naming one is refused once it is read.
TEST_F(HostileInput, AnOutputNamingAFileThatAnInputNamesIsRefused) {
  const std::string data = GARRT_DATA_DIR;
  write("box.stl", slurp(data + "/objects/box/box.stl"));
  write("box.yaml", slurp(data + "/objects/box/box.yaml"));
  write("gripper.yaml", slurp(data + "/robots/up6/gripper.yaml"));
  std::string scene = slurp(data + "/scenes/env1.yaml");
  for (std::size_t p = scene.find("../"); p != std::string::npos; p = scene.find("../", p)) scene.replace(p, 3, data + "/");
  scene.replace(scene.find(data + "/robots/up6/gripper.yaml"), (data + "/robots/up6/gripper.yaml").size(), "gripper.yaml");
  scene += "  - { name: crate, mesh: box.stl, units: mm, pose: { xyz: [0.6, -0.6, 0.1] } }\n";
  ASSERT_NE(scene.find("obstacles:"), std::string::npos);
  write("s.yaml", scene);
  ASSERT_EQ(run_here(GARRT_SCENE_EXE, "s.yaml -o ok.svg").code, 0) << run_here(GARRT_SCENE_EXE, "s.yaml -o ok.svg").err;
  const std::vector<std::string> kept{"box.stl", "box.yaml", "gripper.yaml", "s.yaml"};
  const std::string map = " --gripper gripper.yaml --samples 20 -q";
  expect_input_kept(GARRT_GRASPMAP_EXE, "--object box.yaml -o box.stl" + map,
                    "-o: 'box.stl' is the mesh file of the object (an output would replace it)", kept);
  expect_input_kept(GARRT_MESH_EXE, "--object box.yaml -o ./box.stl", "-o: './box.stl' is the mesh file of the object", kept);
  expect_input_kept(GARRT_SCENE_EXE, "s.yaml -o gripper.yaml", "-o: 'gripper.yaml' is the gripper.model file", kept);
  expect_input_kept(GARRT_SCENE_EXE, "s.yaml -o ok.svg --obj box.stl", "--obj: 'box.stl' is the mesh file of obstacle 'crate'", kept);
#ifdef GARRT_VIEW_EXE
  expect_input_kept(GARRT_VIEW_EXE, "s.yaml -o box.stl -q", "-o: 'box.stl' is the mesh file of obstacle 'crate'", kept);
  expect_input_kept(GARRT_VIEW_EXE, "--object box.yaml -o box.stl -q", "-o: 'box.stl' is the mesh file of the object", kept);
#endif
  expect_input_kept(GARRT_PLAN_EXE, "s.yaml -o gripper.yaml --runs 1 --max-iterations 200 -q", "is the gripper.model file", kept);
}
#endif

}  // namespace
