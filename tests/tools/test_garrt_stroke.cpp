// garrt-stroke end to end: bad input exits 2 naming the file, a small run writes the whole report.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cohort/cohort.hpp"
#include "tool_test_util.hpp"

namespace fs = std::filesystem;

namespace {

class GarrtStroke : public garrt::testing::ToolTest {
 protected:
  garrt::testing::CommandResult stroke(const std::string& args) const { return run_tool(GARRT_STROKE_EXE, args); }
  /// A small defect-free synthetic cohort (2 repetitions per target); its targets written as targets.csv.
  garrt::motion::SyntheticCohort cohort(int patients, int controls) const {
    garrt::motion::CohortSpec spec;
    spec.patients = patients;
    spec.controls = controls;
    spec.repetitions_per_target = 2;
    spec.defects = false;
    auto c = garrt::motion::generate_cohort(spec);
    garrt::motion::write_targets(dir_ / "targets.csv", c.targets);
    return c;
  }
  /// cohort(2, 2) written as recordings.csv and targets.csv.
  void write_cohort() const {
    garrt::motion::write_recording(dir_ / "rec.csv", cohort(2, 2).recording, garrt::motion::cohort_write_options());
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
  // A header only said "all 0 trials were rejected" (exit 1); a second rate line silently won.
  const std::string head = "# sampling_rate_hz: 120\n# units: cm\n"
                           "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz\n";
  r = stroke(write("head.csv", head) + " --targets " + path("targets.csv") + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("head.csv: no trials"), std::string::npos) << r.err;
  r = stroke(write("tworates.csv", "# sampling_rate_hz: 60\n" + head) + " --targets " + path("targets.csv") + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("tworates.csv:2: the sampling rate given a second time (first on line 1)"), std::string::npos) << r.err;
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

// Under --iterations auto a fit that misses the rule is exit 1, the report written, and stderr names
// each such group with the checks it fails (it said only "raise --iterations", an option that turns
// the rule off). 60 iterations leave 2 x 30 draws, fewer than the ESS of 100 the rule needs.
TEST_F(GarrtStroke, AGroupThatDoesNotConvergeIsNamedWithItsChecks) {
  write_cohort();
  const auto r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") +
                        " --max-iterations 60 --min-iterations 60 --chains 2 --seed 5");
  EXPECT_EQ(r.code, 1) << r.err;
  for (const char* group : {"group 'patient' did not converge after 60", "group 'control' did not converge after 60"})
    EXPECT_NE(r.err.find(group), std::string::npos) << group << " in\n" << r.err;
  EXPECT_NE(r.err.find("bulk ESS of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(need >= 100)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raise --max-iterations"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "report" / "summary.md"));
  // The options are checked as garrt-fit's are.
  const auto bad = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("bad") +
                          " --max-iterations 50 --min-iterations 80");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--min-iterations"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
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

// Defect of 2026-12-24: a run that ended with only trials.csv (every trial rejected) left the
// previous run's summary.md, clusters.csv... beside it, so the directory contradicted itself.
TEST_F(GarrtStroke, EveryTrialRejectedRemovesThePreviousReportsOtherFiles) {
  write_cohort();
  const fs::path report = dir_ / "report";
  fs::create_directory(report);
  const char* previous[] = {"trials.csv", "clusters.csv", "composition.csv", "subjects.csv",
                            "distances.csv", "profiles.csv", "summary.md"};
  for (const char* name : previous) write(std::string("report/") + name, "previous run\n");
  write("report/notes.txt", "mine\n");  // not a report file: kept
  const std::string targets = write("other.csv", "# units: cm\nsubject,target,x,y,z,qw,qx,qy,qz\n,ZZ,0,22,0,1,0,0,0\n");
  const auto r = stroke(path("rec.csv") + " --targets " + targets + " -o " + report.string());
  EXPECT_EQ(r.code, 1) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(report)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"notes.txt", "trials.csv"}));
  EXPECT_NE(slurp(report / "trials.csv").find("unknown_target"), std::string::npos);
  // A run refused before its commit (bad input, exit 2) leaves the previous report as it was.
  for (const char* name : previous) write(std::string("report/") + name, "previous run\n");
  const auto bad = stroke(path("rec.csv") + " --targets " + path("missing.csv") + " -o " + report.string());
  EXPECT_EQ(bad.code, 2) << bad.err;
  for (const char* name : previous) EXPECT_EQ(slurp(report / name), "previous run\n") << name;
}

// Recordings of other sensor names and no trunk sensor: the CLI could not analyse them (every trial
// missing_sensor), the library could. A rate too low for the 6 Hz filter named no file.
TEST_F(GarrtStroke, OtherSensorNamesNoTrunkAndARateTooLow) {
  auto c = cohort(1, 1);
  for (auto& t : c.recording.trials) {
    t.sensors.erase(std::remove_if(t.sensors.begin(), t.sensors.end(), [](const auto& s) { return s.name == "M5"; }),
                    t.sensors.end());
    for (auto& s : t.sensors)
      if (s.name == "M2") s.name = "wrist";
  }
  garrt::motion::write_recording(dir_ / "rec.csv", c.recording, garrt::motion::cohort_write_options());
  const std::string in = path("rec.csv") + " --targets " + path("targets.csv") + " --iterations 50 --chains 1 -o ";
  const auto defaults = stroke(in + path("a"));
  EXPECT_EQ(defaults.code, 1) << defaults.err;
  EXPECT_NE(defaults.err.find("missing_sensor 16"), std::string::npos) << defaults.err;
  const auto named = stroke(in + path("b") + " --wrist-sensor wrist --trunk-sensor \"\"");
  ASSERT_EQ(named.code, 0) << named.err;
  EXPECT_NE(named.err.find("16 trials, 16 accepted"), std::string::npos) << named.err;
  c.recording.header.sampling_rate_hz = 11.0;
  garrt::motion::write_recording(dir_ / "slow.csv", c.recording, garrt::motion::cohort_write_options());
  const auto slow = stroke(path("slow.csv") + " --targets " + path("targets.csv") + " -o " + path("c"));
  EXPECT_EQ(slow.code, 2) << slow.err;
  EXPECT_NE(slow.err.find("slow.csv: the sampling rate, 11 Hz, is too low for the 6 Hz low-pass filter"), std::string::npos)
      << slow.err;
}

// One sensor for two roles gave meaningless measures (--wrist-sensor M1 --hand-sensor M1 ran to the
// end); it is refused before any file is read, naming both options.
TEST_F(GarrtStroke, OneSensorForTwoRolesIsRefusedNamingBothOptions) {
  const std::string in = path("absent.csv") + " --targets " + path("absent-targets.csv") + " -o " + path("r");
  const std::pair<const char*, const char*> cases[] = {
      {"--wrist-sensor M1 --hand-sensor M1", "--wrist-sensor and --hand-sensor both name sensor 'M1'"},
      {"--trunk-sensor M2", "--wrist-sensor and --trunk-sensor both name sensor 'M2'"},
      {"--hand-sensor M5", "--hand-sensor and --trunk-sensor both name sensor 'M5'"}};
  for (const auto& [args, message] : cases) {
    const auto r = stroke(in + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

// summary.md says what a reader would otherwise miss: a group with no accepted trial (it vanished),
// a subject under two groups, and covariances in m (two decimals showed them all as 0.00).
TEST_F(GarrtStroke, SummaryNotesMissingGroupsMixedSubjectsAndKeepsMetresPrecise) {
  auto c = cohort(2, 2);
  c.recording.trials[0].group = "control";  // P01's first trial
  c.recording.trials[1].group = "pilot";    // a group of one trial, of an unknown target
  c.recording.trials[1].target = "ZZ";
  for (auto& t : c.recording.trials)
    for (auto& s : t.sensors)
      for (auto& p : s.position) p /= 100.0;  // cm -> m
  c.recording.header.units = garrt::motion::LengthUnit::m;
  garrt::motion::write_recording(dir_ / "rec.csv", c.recording, garrt::motion::cohort_write_options());
  const auto r = stroke(path("rec.csv") + " --targets " + path("targets.csv") +
                        " --iterations 100 --chains 1 --kappa-prior 5,4.7 -q -o " + path("report"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = slurp(dir_ / "report" / "summary.md");
  EXPECT_NE(md.find("**Note**: group **pilot**: no accepted trial of 1"), std::string::npos) << md;
  EXPECT_NE(md.find("**Note**: subject P01 has trials in more than one group: control, patient, pilot"), std::string::npos) << md;
  EXPECT_EQ(md.find("| 0.00, 0.00, 0.00 |"), std::string::npos) << md;
}

// A '# sampling_rate_hz' the time stamps contradict was accepted (any rate 60–180 Hz for 120 Hz
// data), every time and speed wrong: the file is refused, exit 2, naming it and both rates.
TEST_F(GarrtStroke, AHeaderRateTheTimeStampsContradictExitsTwo) {
  auto c = cohort(1, 1);
  c.recording.header.sampling_rate_hz = 150.0;
  garrt::motion::write_recording(dir_ / "rec.csv", c.recording, garrt::motion::cohort_write_options());
  const auto r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") + " -q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(path("rec.csv") + ": the header's sampling rate, 150 Hz, disagrees with the time stamps, which "
                                         "show 120 Hz"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "report" / "trials.csv"));
}

// A per-subject target row of a subject the recordings spell otherwise was silently passed over
// (its trials had the shared row): stderr and summary.md name it.
TEST_F(GarrtStroke, TargetRowsNoTrialUsedAreWarnedOf) {
  write_cohort();
  std::string targets = slurp(dir_ / "targets.csv");
  const auto line = std::count(targets.begin(), targets.end(), '\n') + 1;
  write("targets.csv", targets + "P1,NC,0,22,0,1,0,0,0\n");
  const auto r = stroke(path("rec.csv") + " --targets " + path("targets.csv") + " -o " + path("report") +
                        " --iterations 50 --chains 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string row = "1 row of " + path("targets.csv") + " used by no trial (subject, target, line): 'P1', 'NC', line " +
                          std::to_string(line) + " (its subject or target is not in the recordings";
  EXPECT_NE(r.err.find("garrt-stroke: warning: " + row), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir_ / "report" / "summary.md").find("used by no trial (subject, target, line): P1, NC, line " + std::to_string(line)),
            std::string::npos);
}

}  // namespace
