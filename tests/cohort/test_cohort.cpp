#include "cohort/cohort.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/io/csv.hpp"
#include "garrt/motion/analysis.hpp"

namespace {

using namespace garrt::motion;

std::string text_of(const SyntheticCohort& c) {
  std::ostringstream os;
  write_recording(os, c.recording, cohort_write_options());
  return os.str();
}

CohortSpec small_spec() {
  CohortSpec s;
  s.patients = 3;
  s.controls = 2;
  s.repetitions_per_target = 2;
  return s;
}

/// The bundled cohort's settings (data/recordings/README.md): seed 1, 15 + 13 subjects, 2 repetitions.
const SyntheticCohort& bundled() {
  static const SyntheticCohort c = [] {
    CohortSpec s;
    s.repetitions_per_target = 2;
    s.threads = 2;
    return generate_cohort(s);
  }();
  return c;
}

const TrialAnalysis& bundled_analysis() {
  static const TrialAnalysis a = [] {
    // Through the file format, with the bundled rounding, as a user would read it.
    return analyse_recording(parse_recording(text_of(bundled()), "recordings.csv"), bundled().targets);
  }();
  return a;
}

TEST(Cohort, ShapeAndLabels) {
  const SyntheticCohort c = generate_cohort(small_spec());
  ASSERT_EQ(c.recording.trials.size(), 5u * 4u * 2u);
  ASSERT_EQ(c.truth.size(), c.recording.trials.size());
  std::map<std::string, std::set<std::string>> trial_numbers;
  for (std::size_t i = 0; i < c.truth.size(); ++i) {
    const TrialRecording& t = c.recording.trials[i];
    EXPECT_EQ(t.subject, c.truth[i].subject);
    EXPECT_EQ(t.trial, c.truth[i].trial);
    const int n = std::stoi(t.trial);
    EXPECT_GE(n, 1);
    EXPECT_LE(n, 80);
    EXPECT_TRUE(trial_numbers[t.subject].insert(t.trial).second) << "repeated trial number";
    ASSERT_EQ(t.sensors.size(), 3u);
    EXPECT_EQ(t.sensors[0].name, "M1");
    if (t.group == "patient") {
      EXPECT_EQ(c.truth[i].cluster, "patient_" + t.affected_side);
    } else {
      EXPECT_EQ(t.affected_side, "");
      EXPECT_EQ(c.truth[i].cluster, t.target == "FR" ? "control_FR" : "control_A");
    }
  }
  // Affected sides follow the thesis's Table 13: P01 R, P02 L, P03 R.
  EXPECT_EQ(c.recording.trials.front().subject, "P01");
  EXPECT_EQ(c.recording.trials.front().affected_side, "R");
  EXPECT_EQ(c.recording.trials[8].affected_side, "L");
  EXPECT_EQ(c.recording.trials.back().subject, "C02");
  // Shared target rows plus one row per subject and target.
  EXPECT_EQ(c.targets.entries.size(), 4u + 5u * 4u);
  EXPECT_NE(c.targets.find("P02", "FR"), c.targets.find("P01", "FR"));
}

TEST(Cohort, ReproducibleIndependentOfThreadsAndAnExactSubset) {
  CohortSpec a = small_spec();
  CohortSpec b = small_spec();
  b.threads = 3;
  const std::string ta = text_of(generate_cohort(a));
  EXPECT_EQ(ta, text_of(generate_cohort(b)));
  CohortSpec other = small_spec();
  other.seed = 2;
  EXPECT_NE(ta, text_of(generate_cohort(other)));
  // Fewer repetitions: exactly the same trials as in the larger cohort.
  CohortSpec more = small_spec();
  more.repetitions_per_target = 5;
  const SyntheticCohort small = generate_cohort(a), large = generate_cohort(more);
  ASSERT_EQ(large.recording.trials.size(), 5u * 4u * 5u);
  std::size_t matched = 0;
  for (const TrialRecording& t : small.recording.trials) {
    for (const TrialRecording& u : large.recording.trials) {
      if (u.subject != t.subject || u.trial != t.trial) continue;
      ++matched;
      ASSERT_EQ(u.sensors.size(), t.sensors.size());
      for (std::size_t s = 0; s < t.sensors.size(); ++s) {
        EXPECT_EQ(u.sensors[s].frame, t.sensors[s].frame);
        EXPECT_EQ(u.sensors[s].position, t.sensors[s].position);
      }
    }
  }
  EXPECT_EQ(matched, small.recording.trials.size());
}

TEST(Cohort, AnalysisRecoversTheEventsAndPosesPutIn) {
  const SyntheticCohort& c = bundled();
  const TrialAnalysis& a = bundled_analysis();
  ASSERT_EQ(a.trials.size(), 224u);
  std::size_t clean = 0, within3 = 0;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const TrialTruth& t = c.truth[i];
    const TrialResult& r = a.trials[i];
    if (!t.defect.empty()) continue;
    ++clean;
    ASSERT_TRUE(r.accepted()) << t.subject << " trial " << t.trial << ": " << status_code(r.status) << ": " << r.detail;
    const double fs = 120.0;
    const double d_on = std::fabs(r.events.onset_s - t.onset_s) * fs;
    const double d_off = std::fabs(r.events.offset_s - t.offset_s) * fs;
    const double d_cl = std::fabs(r.events.closure_s - t.closure_s) * fs;
    EXPECT_LE(d_on, 3.0 + 1e-6) << t.subject << " " << t.trial;
    EXPECT_LE(d_off, 3.0 + 1e-6) << t.subject << " " << t.trial;
    EXPECT_LE(d_cl, 8.0 + 1e-6) << t.subject << " " << t.trial;
    if (d_cl <= 3.0 + 1e-6) ++within3;
    // The pose at the detected closure: within tracker error of the generated one.
    ASSERT_TRUE(r.target_T_wrist.has_value());
    EXPECT_LT((r.target_T_wrist->position - t.target_T_wrist.position).norm(), 1.0) << t.subject << " " << t.trial;
    EXPECT_LT(garrt::geometry::rotation_angle(r.target_T_wrist->orientation, t.target_T_wrist.orientation),
              2.0 * 3.141592653589793 / 180.0);
  }
  EXPECT_GT(clean, 200u);
  EXPECT_GE(within3, clean * 95 / 100);
}

TEST(Cohort, DefectiveTrialsAreRejectedWithTheirReason) {
  const SyntheticCohort& c = bundled();
  const TrialAnalysis& a = bundled_analysis();
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    const std::string& defect = c.truth[i].defect;
    if (defect.empty()) continue;
    ++seen[defect];
    const TrialStatus s = a.trials[i].status;
    if (defect == "dropout") {
      EXPECT_EQ(s, TrialStatus::gap) << a.trials[i].detail;
    } else if (defect == "no_wait") {
      EXPECT_EQ(s, TrialStatus::no_closure) << a.trials[i].detail;
    } else if (defect == "no_movement") {
      EXPECT_EQ(s, TrialStatus::no_movement) << a.trials[i].detail;
    } else if (defect == "time_glitch") {
      EXPECT_TRUE(s == TrialStatus::time_not_increasing || s == TrialStatus::sampling_mismatch) << a.trials[i].detail;
    } else {
      ADD_FAILURE() << "unknown defect " << defect;
    }
  }
  // Seed 1 happens to contain every kind (the test would not be checking much otherwise).
  EXPECT_EQ(seen.size(), 4u);
}

TEST(Cohort, StructureOfTheFinalPoses) {
  // What the group analysis must find: controls split FR / other targets, patients split by side,
  // patients more variable.
  const SyntheticCohort& c = bundled();
  const TrialAnalysis& a = bundled_analysis();
  std::map<std::string, std::vector<garrt::geometry::Pose>> by_cluster;
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    if (a.trials[i].accepted()) by_cluster[c.truth[i].cluster].push_back(*a.trials[i].target_T_wrist);
  }
  ASSERT_EQ(by_cluster.size(), 4u);
  auto mean = [](const std::vector<garrt::geometry::Pose>& v) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    Eigen::Matrix4d s = Eigen::Matrix4d::Zero();
    for (const auto& p : v) {
      m += p.position;
      s += p.orientation * p.orientation.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(s);
    return garrt::geometry::Pose{m / static_cast<double>(v.size()), garrt::geometry::canonical(eig.eigenvectors().col(3))};
  };
  auto variance = [&](const std::vector<garrt::geometry::Pose>& v) {
    const Eigen::Vector3d m = mean(v).position;
    double s = 0.0;
    for (const auto& p : v) s += (p.position - m).squaredNorm();
    return s / static_cast<double>(v.size());
  };
  const auto ca = mean(by_cluster["control_A"]), cf = mean(by_cluster["control_FR"]);
  const auto pr = mean(by_cluster["patient_R"]), pl = mean(by_cluster["patient_L"]);
  EXPECT_GT((ca.position - cf.position).norm(), 3.0);
  EXPECT_GT(garrt::geometry::rotation_angle(ca.orientation, cf.orientation), 30.0 * 3.141592653589793 / 180.0);
  EXPECT_GT((pr.position - pl.position).norm(), 10.0);
  EXPECT_GT(garrt::geometry::rotation_angle(pr.orientation, pl.orientation), 50.0 * 3.141592653589793 / 180.0);
  EXPECT_GT(variance(by_cluster["patient_R"]), 3.0 * variance(by_cluster["control_A"]));
  EXPECT_GT(variance(by_cluster["patient_L"]), 3.0 * variance(by_cluster["control_FR"]));
  // Patients are slower, less smooth and use the trunk more.
  double mt[2] = {0, 0}, mu[2] = {0, 0}, trunk[2] = {0, 0};
  int n[2] = {0, 0};
  for (const TrialResult& r : a.trials) {
    if (!r.accepted()) continue;
    const int g = r.group == "patient" ? 1 : 0;
    mt[g] += r.measures.movement_time_s;
    mu[g] += r.measures.movement_units;
    trunk[g] += r.measures.trunk_displacement;
    ++n[g];
  }
  EXPECT_GT(mt[1] / n[1], 1.5 * mt[0] / n[0]);
  EXPECT_GT(mu[1] / n[1], 1.5 * mu[0] / n[0]);
  EXPECT_GT(trunk[1] / n[1], 3.0 * trunk[0] / n[0]);
}

TEST(Cohort, BundledFilesAreTheGeneratorsOutput) {
  const std::filesystem::path dir = std::filesystem::path(GARRT_DATA_DIR) / "recordings";
  const Recording file = read_recording(dir / "recordings.csv");
  const Recording& gen = bundled().recording;
  ASSERT_EQ(file.trials.size(), gen.trials.size());
  for (std::size_t i = 0; i < gen.trials.size(); ++i) {
    const TrialRecording& f = file.trials[i];
    const TrialRecording& g = gen.trials[i];
    ASSERT_EQ(f.subject + "/" + f.trial + "/" + f.target, g.subject + "/" + g.trial + "/" + g.target);
    ASSERT_EQ(f.sensors.size(), g.sensors.size());
    for (std::size_t s = 0; s < g.sensors.size(); ++s) {
      ASSERT_EQ(f.sensors[s].frame, g.sensors[s].frame) << g.subject << " " << g.trial;
      for (std::size_t k = 0; k < g.sensors[s].size(); ++k) {
        // Written to 0.01 cm and 1e-4: equal to the rounding (a last-digit tie may round either way).
        ASSERT_LE((f.sensors[s].position[k] - g.sensors[s].position[k]).cwiseAbs().maxCoeff(), 0.01);
        ASSERT_LE((f.sensors[s].orientation[k] - g.sensors[s].orientation[k]).cwiseAbs().maxCoeff(), 2e-4);
      }
    }
  }
  const TargetTable targets = read_targets(dir / "targets.csv");
  ASSERT_EQ(targets.entries.size(), bundled().targets.entries.size());
  for (std::size_t i = 0; i < targets.entries.size(); ++i) {
    EXPECT_EQ(targets.entries[i].subject, bundled().targets.entries[i].subject);
    EXPECT_EQ(targets.entries[i].world_T_target.position, bundled().targets.entries[i].world_T_target.position);
  }
}

TEST(Cohort, TruthCsv) {
  std::ostringstream os;
  write_truth_csv(os, generate_cohort(small_spec()).truth);
  const garrt::io::CsvTable t = garrt::io::parse_csv(os.str(), "truth.csv");
  EXPECT_EQ(t.rows.size(), 40u);
  EXPECT_EQ(t.header.front(), "subject");
  EXPECT_EQ(t.header.back(), "qz");
  EXPECT_THAT(os.str(), ::testing::HasSubstr("SYNTHETIC"));
}

TEST(Cohort, BadSpecsThrow) {
  CohortSpec s = small_spec();
  s.repetitions_per_target = 21;
  EXPECT_THROW(generate_cohort(s), garrt::InvalidArgument);
  s = small_spec();
  s.sensors = {"M2", "M9"};
  EXPECT_THROW(generate_cohort(s), garrt::InvalidArgument);
  s = small_spec();
  s.patients = 0;
  s.controls = 0;
  EXPECT_THROW(generate_cohort(s), garrt::InvalidArgument);
}

// A subject that throws in a worker thread used to end the process (std::terminate: garrt-cohort
// died of SIGABRT on std::bad_alloc); now every worker is joined and the exception rethrown, the
// same one as with one thread. A rate of 1e18 Hz asks each trial for 3e18 samples: vectors longer
// than max_size() throw before allocating, whatever the machine's memory.
TEST(Cohort, WhatAWorkerThrowsIsRethrownAsWithOneThread) {
  CohortSpec s = small_spec();
  s.sampling_rate_hz = 1e18;
  std::string one;
  s.threads = 1;
  try {
    generate_cohort(s);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    one = e.what();
  }
  for (const int threads : {2, 5}) {
    s.threads = threads;
    try {
      generate_cohort(s);
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::exception& e) {
      EXPECT_EQ(e.what(), one) << threads << " threads";
    }
  }
}

// Subjects are handed over one at a time in subject order, whatever the threads; together with the
// frame they are generate_cohort()'s cohort.
TEST(Cohort, SubjectsAreHandedOverInOrderAndMakeTheCohort) {
  CohortSpec s = small_spec();
  const std::string whole = text_of(generate_cohort(s));
  for (const int threads : {1, 2, 4}) {
    s.threads = threads;
    SyntheticCohort c = cohort_frame(s);
    EXPECT_TRUE(c.recording.trials.empty());
    std::vector<std::string> order;
    generate_cohort_subjects(s, [&](std::vector<TrialRecording>& trials, std::vector<TrialTruth>& truth) {
      ASSERT_FALSE(trials.empty());
      ASSERT_EQ(trials.size(), truth.size());
      for (const TrialRecording& t : trials) EXPECT_EQ(t.subject, trials.front().subject);
      order.push_back(trials.front().subject);
      for (TrialRecording& t : trials) c.recording.trials.push_back(std::move(t));
    });
    EXPECT_EQ(order, (std::vector<std::string>{"P01", "P02", "P03", "C01", "C02"})) << threads << " threads";
    EXPECT_EQ(text_of(c), whole) << threads << " threads";
  }
}

}  // namespace
