// garrt-stroke end to end: bad input exits 2 naming the file, a small run writes the whole report.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cohort/cohort.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtStroke : public garrt::testing::ToolTest {
 protected:
  garrt::testing::CommandResult stroke(const std::string& args) const { return run_tool(GARRT_STROKE_EXE, args); }
  /// A small defect-free synthetic cohort written as recordings.csv and targets.csv.
  void write_cohort() const {
    garrt::motion::CohortSpec spec;
    spec.patients = 2;
    spec.controls = 2;
    spec.repetitions_per_target = 2;
    spec.defects = false;
    const auto c = garrt::motion::generate_cohort(spec);
    garrt::motion::write_recording(dir_ / "rec.csv", c.recording, garrt::motion::cohort_write_options());
    garrt::motion::write_targets(dir_ / "targets.csv", c.targets);
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }
};

TEST_F(GarrtStroke, BadInputExitsTwoNamingTheFile) {
  write_cohort();
  const std::string out = " -o " + path("report") + " --iterations 20 --chains 1 -q";
  auto r = stroke(path("missing.csv") + " --targets " + path("targets.csv") + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos) << r.err;
  r = stroke(path("rec.csv") + " --targets " + path("nothere.csv") + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nothere.csv"), std::string::npos) << r.err;
  const std::string bad = write("bad.csv",
                                "# sampling_rate_hz: 120\n# units: cm\n"
                                "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz\n"
                                "P01,patient,R,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                                "P01,patient,R,1,NC,M2,1,0.00833,abc,2,3,1,0,0,0\n");
  r = stroke(bad + " --targets " + path("targets.csv") + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv:5"), std::string::npos) << "names file and line: " << r.err;
  EXPECT_NE(r.err.find("abc"), std::string::npos) << r.err;
  r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") + " --iterations many");
  EXPECT_EQ(r.code, 2) << r.err;
  r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") + " --group-by colour");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report"));
}

TEST_F(GarrtStroke, SmallRunWritesTheReport) {
  write_cohort();
  const auto r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") +
                        " --iterations 100 --chains 2 --threads 2 --seed 5 --kappa-prior 5,4.7");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("32 trials, 32 accepted"), std::string::npos) << r.err;
  for (const char* f : {"trials.csv", "clusters.csv", "composition.csv", "subjects.csv", "distances.csv", "profiles.csv",
                        "summary.md"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / "report" / f)) << f;
    EXPECT_GT(fs::file_size(dir_ / "report" / f), 50u) << f;
  }
  const std::string subjects = slurp(dir_ / "report" / "subjects.csv");
  for (const char* s : {"P01,patient,", "P02,patient,", "C01,control,", "C02,control,"})
    EXPECT_NE(subjects.find(s), std::string::npos) << s << " in\n" << subjects;
  // The same seed gives the same report, whatever the thread count.
  const auto again = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("again") +
                            " --iterations 100 --chains 2 --threads 1 --seed 5 --kappa-prior 5,4.7 -q");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(again.err.empty()) << again.err;
  EXPECT_EQ(slurp(dir_ / "again" / "clusters.csv"), slurp(dir_ / "report" / "clusters.csv"));
}

// Every trial rejected (no target matches): nothing to fit, but trials.csv shows why; exit 1.
TEST_F(GarrtStroke, EveryTrialRejectedWritesTheTrialsAndExitsOne) {
  write_cohort();
  const std::string targets = write("other.csv", "# units: cm\nsubject,target,x,y,z,qw,qx,qy,qz\n,ZZ,0,22,0,1,0,0,0\n");
  const auto r = stroke(path("rec.csv") + " --targets " + targets + " -o " + path("report"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("all 32 trials were rejected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown_target 32"), std::string::npos) << r.err;
  const std::string trials = slurp(dir_ / "report" / "trials.csv");
  EXPECT_NE(trials.find("unknown_target"), std::string::npos) << trials.substr(0, 500);
  EXPECT_FALSE(fs::exists(dir_ / "report" / "clusters.csv"));
}

}  // namespace
