// garrt-cohort end to end: reproducible bytes, subject counts, usage errors, unwritable outputs.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "garrt/io/csv.hpp"
#include "garrt/motion/recording.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtCohort : public garrt::testing::ToolTest {
 protected:
  garrt::testing::CommandResult cohort(const std::string& args) const { return run_tool(GARRT_COHORT_EXE, args); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// Runs a small cohort into files "<stem>-rec.csv", "<stem>-targets.csv", "<stem>-truth.csv".
  garrt::testing::CommandResult small(const std::string& stem, const std::string& args) const {
    return cohort("-o " + path(stem + "-rec.csv") + " --targets " + path(stem + "-targets.csv") + " --truth " +
                  path(stem + "-truth.csv") + " --repetitions 2 -q " + args);
  }
  /// The distinct subjects of a recordings file, and its number of trials.
  std::set<std::string> subjects(const std::string& file, std::size_t* trials = nullptr) const {
    const garrt::motion::Recording rec = garrt::motion::read_recording(path(file));
    std::set<std::string> s;
    for (const auto& t : rec.trials) s.insert(t.subject);
    if (trials != nullptr) *trials = rec.trials.size();
    return s;
  }
};

TEST_F(GarrtCohort, SameSeedSameBytesWhateverTheThreads) {
  ASSERT_EQ(small("a", "--patients 2 --controls 2 --seed 3 --threads 1").code, 0);
  ASSERT_EQ(small("b", "--patients 2 --controls 2 --seed 3 --threads 2").code, 0);
  ASSERT_EQ(small("c", "--patients 2 --controls 2 --seed 4 --threads 2").code, 0);
  for (const char* f : {"-rec.csv", "-targets.csv", "-truth.csv"}) {
    const std::string a = slurp(dir_ / ("a" + std::string(f)));
    EXPECT_GT(a.size(), 100u) << f;
    EXPECT_EQ(a, slurp(dir_ / ("b" + std::string(f)))) << f << ": --threads 1 and 2 differ";
  }
  // Another seed gives other data (so the comparison above is not between constant files).
  EXPECT_NE(slurp(dir_ / "a-rec.csv"), slurp(dir_ / "c-rec.csv"));
  EXPECT_NE(slurp(dir_ / "a-truth.csv"), slurp(dir_ / "c-truth.csv"));
}

TEST_F(GarrtCohort, PatientsAndControlsSetTheSubjects) {
  ASSERT_EQ(small("a", "--patients 2 --controls 1").code, 0);
  ASSERT_EQ(small("b", "--patients 1 --controls 3").code, 0);
  std::size_t trials = 0;
  EXPECT_EQ(subjects("a-rec.csv", &trials), (std::set<std::string>{"P01", "P02", "C01"}));
  EXPECT_EQ(trials, 3u * 4u * 2u);
  EXPECT_EQ(subjects("b-rec.csv", &trials), (std::set<std::string>{"P01", "C01", "C02", "C03"}));
  EXPECT_EQ(trials, 4u * 4u * 2u);
  ASSERT_EQ(cohort("-o " + path("c-rec.csv") + " --targets " + path("c-targets.csv") +
                   " --patients 0 --controls 1 --repetitions 1 -q")
                .code,
            0);
  EXPECT_EQ(subjects("c-rec.csv", &trials), (std::set<std::string>{"C01"}));
  EXPECT_EQ(trials, 4u);
}

TEST_F(GarrtCohort, BadOptionExitsTwoNamingIt) {
  for (const std::string& bad : {std::string("--patients -1"), std::string("--controls many"),
                                 std::string("--repetitions 21"), std::string("--threads 0"),
                                 std::string("--colour blue")}) {
    const auto r = small("x", bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    const std::string option = bad.substr(0, bad.find(' '));
    EXPECT_NE(r.err.find(option), std::string::npos) << bad << ": " << r.err;
  }
  // No subject at all is refused by the generator, also with exit 2.
  const auto r = small("x", "--patients 0 --controls 0");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("subject"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 0u) << "a refused run writes nothing";
}

TEST_F(GarrtCohort, UnwritableOutputExitsOneWithoutPartialFiles) {
  // The recordings cannot be written (the disk is full): nothing is. (A folder that does not exist
  // is refused before the work, exit 2: HostileInput.OutputsWhereNoFileCanBePutAreRefusedBeforeTheWork.)
  auto r = cohort("-o /dev/full --targets " + path("targets.csv") + " --truth " + path("truth.csv") +
                  " --patients 1 --controls 1 --repetitions 1 -q");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 0u);
  // The truth, the last output, cannot be written: none of the three is (one transaction), the
  // previous files stay as they were and no temporary is left behind.
  std::ofstream(path("rec.csv")) << "OLD\n";
  r = cohort("-o " + path("rec.csv") + " --targets " + path("targets.csv") + " --truth /dev/full" +
             " --patients 1 --controls 1 --repetitions 1 -q");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 1u);
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(slurp(path("rec.csv")), "OLD\n");
  // Two outputs on one file: refused (exit 2) before anything is generated.
  r = cohort("-o " + path("rec.csv") + " --targets " + path("rec.csv") + " --patients 1 --controls 1 --repetitions 1 -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o and --targets name the same file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(path("rec.csv")), "OLD\n");
}

/// Runs `exe` with `args` (standard output and error discarded); returns its exit status (-1 when
/// a signal ended it) and its peak resident memory in MB.
std::pair<int, double> run_measured(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::setenv("ASAN_OPTIONS", "quarantine_size_mb=0", 1);  // under AddressSanitizer: freed memory is freed
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return {-2, 0.0};
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, static_cast<double>(usage.ru_maxrss) / 1024.0};
}

// The cohort was held in memory until written (10 MB per subject at 20 repetitions: 50 patients
// took 498 MB, the help's 2000 subjects 20 GB); subjects are now written as they are generated, so
// memory holds one per thread and does not grow with the cohort. 10 patients with 2 threads took
// 105 MB, now 25 MB; 2 patients about as much.
TEST_F(GarrtCohort, SubjectsAreWrittenAsTheyAreGeneratedSoMemoryStaysSmall) {
  auto peak_mb = [&](const char* patients) {
    const auto [code, mb] = run_measured(GARRT_COHORT_EXE, {"--patients", patients, "--controls", "0", "--threads", "2",
                                                            "-o", path("rec.csv"), "--targets", path("targets.csv"),
                                                            "--truth", path("truth.csv")});
    EXPECT_EQ(code, 0) << patients << " patients";
    return mb;
  };
  const double two = peak_mb("2"), ten = peak_mb("10");
  EXPECT_LT(ten, 1.5 * two + 10.0) << "peak resident memory in MB of 10 patients against 2: " << ten << ", " << two;
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer's shadow memory adds to the resident size
  EXPECT_LT(ten, 60.0) << "peak resident memory in MB";
#endif
  EXPECT_EQ(garrt::io::read_csv(path("truth.csv")).rows.size(), 10u * 4u * 20u);
  EXPECT_GT(fs::file_size(path("rec.csv")), 60000000u);
}

}  // namespace
