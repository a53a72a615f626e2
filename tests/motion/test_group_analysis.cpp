#include "garrt/motion/group_analysis.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "cohort/cohort.hpp"

namespace {

using namespace garrt::motion;
namespace fs = std::filesystem;

/// A small cohort without defects: 6 patients (sides R, L, R, L, R, L), 4 controls, 3 reaches per
/// target; fitted with a short fixed run so that the test stays fast.
struct Fixture {
  SyntheticCohort cohort;
  TrialAnalysis trials;
  GroupAnalysis groups;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    CohortSpec spec;
    spec.seed = 7;
    spec.patients = 6;
    spec.controls = 4;
    spec.repetitions_per_target = 3;
    spec.defects = false;
    Fixture x{generate_cohort(spec), {}, {}};
    x.trials = analyse_recording(x.cohort.recording, x.cohort.targets);
    GroupAnalysisOptions o;
    o.fit.iterations = 400;
    o.fit.chains = 2;
    o.fit.seed = 3;
    x.groups = analyse_groups(x.trials, o);
    return x;
  }();
  return f;
}

/// Cluster holding most of `group`'s trials with the given label value (target or side).
int majority_cluster(const GroupAnalysis& g, const TrialAnalysis& a, const std::string& group,
                     const std::function<bool(const TrialResult&)>& select, double* share = nullptr) {
  for (const GroupFit& gf : g.groups) {
    if (gf.group != group) continue;
    std::map<int, int> count;
    int total = 0;
    for (std::size_t k = 0; k < gf.trials.size(); ++k) {
      if (!select(a.trials[gf.trials[k]])) continue;
      ++count[gf.clusters[k]];
      ++total;
    }
    int best = -1, n = 0;
    for (const auto& [c, m] : count)
      if (m > n) best = c, n = m;
    if (share != nullptr) *share = total > 0 ? static_cast<double>(n) / total : 0.0;
    return best;
  }
  return -1;
}

TEST(GroupAnalysis, FitsOneDensityPerGroupFromTheAcceptedTrials) {
  const Fixture& f = fixture();
  ASSERT_EQ(f.trials.accepted_count(), f.trials.trials.size()) << "no defects were injected";
  ASSERT_EQ(f.groups.groups.size(), 2u);
  std::size_t fitted = 0;
  for (const GroupFit& g : f.groups.groups) {
    EXPECT_TRUE(g.group == "patient" || g.group == "control") << g.group;
    EXPECT_EQ(g.trials.size(), g.clusters.size());
    for (std::size_t i : g.trials) EXPECT_EQ(f.trials.trials[i].group, g.group);
    fitted += g.trials.size();
  }
  EXPECT_EQ(fitted, f.trials.accepted_count());
  EXPECT_EQ(fixture().groups.groups[0].group, "patient") << "groups in order of first appearance";
}

TEST(GroupAnalysis, ControlsSplitFarRightFromTheOtherTargets) {
  const Fixture& f = fixture();
  std::map<std::string, int> cluster;
  for (const char* t : {"NC", "FC", "FL", "FR"}) {
    double share = 0.0;
    cluster[t] = majority_cluster(f.groups, f.trials, "control", [&](const TrialResult& r) { return r.target == t; }, &share);
    EXPECT_GE(share, 0.9) << t << ": its trials should share one cluster";
  }
  EXPECT_EQ(cluster["NC"], cluster["FC"]);
  EXPECT_EQ(cluster["NC"], cluster["FL"]);
  EXPECT_NE(cluster["FR"], cluster["NC"]);
  EXPECT_GT(cluster["FR"], 0);
  EXPECT_GT(cluster["NC"], 0);
}

TEST(GroupAnalysis, PatientsSplitByAffectedSideNotByTarget) {
  const Fixture& f = fixture();
  // No cluster mixes the sides (the generator mirrors the grasp); a side may use several clusters.
  std::map<int, std::set<std::string>> sides;
  for (const GroupFit& g : f.groups.groups) {
    if (g.group != "patient") continue;
    for (std::size_t k = 0; k < g.trials.size(); ++k)
      if (g.clusters[k] > 0) sides[g.clusters[k]].insert(f.trials.trials[g.trials[k]].affected_side);
  }
  ASSERT_GE(sides.size(), 2u);
  for (const auto& [c, s] : sides) EXPECT_EQ(s.size(), 1u) << "patient cluster " << c << " mixes sides";
  // Each subject's dominant cluster carries the subject's side.
  std::map<std::string, std::set<int>> dominant_by_side;
  for (const SubjectRow& s : f.groups.subjects) {
    if (s.group != "patient") continue;
    ASSERT_GT(s.dominant, 0) << s.subject;
    EXPECT_EQ(*sides[s.dominant].begin(), s.affected_side) << s.subject;
    dominant_by_side[s.affected_side].insert(s.dominant);
    std::size_t sum = s.unassigned;
    for (std::size_t c : s.counts) sum += c;
    EXPECT_EQ(sum, s.trials) << s.subject;
  }
  ASSERT_EQ(dominant_by_side.size(), 2u);
  for (int c : dominant_by_side["R"]) EXPECT_EQ(dominant_by_side["L"].count(c), 0u);
}

TEST(GroupAnalysis, PatientClustersAreWiderAndStatisticsAreConsistent) {
  const Fixture& f = fixture();
  double patient_min = 1e300, control_max = 0.0;
  std::map<std::string, double> weight_sum;
  for (const ClusterSummary& c : f.groups.clusters) {
    EXPECT_NEAR(c.position_variance, c.covariance.trace(), 1e-12);
    EXPECT_NEAR(c.orientation.norm(), 1.0, 1e-9);
    EXPECT_GE(c.orientation[0], 0.0);
    weight_sum[c.group] += c.weight;
    if (c.count >= 3) {
      if (c.group == "patient") patient_min = std::min(patient_min, c.position_variance);
      if (c.group == "control") control_max = std::max(control_max, c.position_variance);
    }
  }
  for (const auto& [g, w] : weight_sum) EXPECT_NEAR(w, 1.0, 1e-9) << g;
  EXPECT_GT(patient_min, control_max) << "patients vary more within a cluster (generator: much more)";
  // Composition counts add up to the fitted trials; distances match the cluster means.
  std::map<std::string, std::size_t> composed;
  for (const CompositionRow& r : f.groups.composition) composed[r.group] += r.count;
  for (const GroupFit& g : f.groups.groups) EXPECT_EQ(composed[g.group], g.trials.size());
  for (const ClusterDistance& d : f.groups.distances) {
    const ClusterSummary *a = nullptr, *b = nullptr;
    for (const ClusterSummary& c : f.groups.clusters) {
      if (c.group == d.group && c.cluster == d.a) a = &c;
      if (c.group == d.group && c.cluster == d.b) b = &c;
    }
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(d.position, (a->mean - b->mean).norm(), 1e-12);
    EXPECT_GE(d.orientation_deg, 0.0);
    EXPECT_LE(d.orientation_deg, 180.0);
  }
}

std::string header_row(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') return line;
  return {};
}

TEST(GroupAnalysis, ReportDirectoryHasTheDocumentedColumns) {
  const Fixture& f = fixture();
  const fs::path dir = fs::temp_directory_path() / ("garrt_group_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_group_report(dir / "report", f.trials, f.groups, &f.cohort.recording, &f.cohort.targets);
  const fs::path r = dir / "report";
  EXPECT_EQ(header_row(r / "clusters.csv"),
            "group,cluster,weight,n,mean_x,mean_y,mean_z,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,kappa,qw,qx,qy,qz,"
            "position_variance,mean_angle_deg");
  EXPECT_EQ(header_row(r / "composition.csv"), "group,cluster,target,count");
  EXPECT_EQ(header_row(r / "distances.csv"), "group,cluster_a,cluster_b,position_distance,orientation_angle_deg");
  int k = 0;
  for (const SubjectRow& s : f.groups.subjects) k = std::max(k, static_cast<int>(s.counts.size()));
  std::string want = "subject,group,affected_side,trials";
  for (int j = 1; j <= k; ++j) want += ",cluster_" + std::to_string(j);
  EXPECT_EQ(header_row(r / "subjects.csv"), want + ",unassigned,dominant_cluster");
  EXPECT_EQ(header_row(r / "trials.csv").substr(0, 22), "subject,group,affected");
  EXPECT_EQ(header_row(r / "profiles.csv"), "group,subject,target,trial,time_s,wrist_speed,hand_angular_speed_deg_s");
  std::ifstream md(r / "summary.md");
  std::stringstream ss;
  ss << md.rdbuf();
  for (const char* s : {"# Stroke report", "## Clusters", "## Composition by target", "## Subjects", "| control | 1 |"})
    EXPECT_NE(ss.str().find(s), std::string::npos) << s;
  // Row counts: one per cluster, one per subject; no temporaries left behind.
  auto rows = [](const fs::path& p) {
    std::ifstream in(p);
    std::string line;
    int n = -1;  // header row
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') ++n;
    return n;
  };
  EXPECT_EQ(rows(r / "clusters.csv"), static_cast<int>(f.groups.clusters.size()));
  EXPECT_EQ(rows(r / "subjects.csv"), static_cast<int>(f.groups.subjects.size()));
  EXPECT_EQ(rows(r / "composition.csv"), static_cast<int>(f.groups.composition.size()));
  int files = 0;
  for (const auto& e : fs::directory_iterator(r)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 7);
  fs::remove_all(dir);
}

/// Cells of a Markdown table row: the '|' not escaped by a '\' (a "\\" is an escaped backslash).
int table_cells(const std::string& row) {
  int bars = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\') ++i;
    else bars += row[i] == '|';
  }
  return bars - 1;
}

// Legal labels with '|' or a line break (quoted CSV fields) split summary.md's table rows.
TEST(GroupAnalysis, SummaryTablesKeepTheirShapeWithPipesAndLineBreaksInLabels) {
  const Fixture& f = fixture();
  TrialAnalysis a = f.trials;
  GroupAnalysis g = f.groups;
  auto odd = [](std::string& s) {
    if (!s.empty()) s = s.substr(0, 1) + "|\\x\r\n" + s.substr(1) + "\n|";  // "control": "c|\x<CR LF>ontrol<LF>|"
  };
  for (TrialResult& t : a.trials) odd(t.group), odd(t.subject), odd(t.target), odd(t.affected_side);
  for (GroupFit& x : g.groups) odd(x.group);
  for (ClusterSummary& x : g.clusters) odd(x.group);
  for (ClusterDistance& x : g.distances) odd(x.group);
  for (CompositionRow& x : g.composition) odd(x.group), odd(x.target);
  for (SubjectRow& x : g.subjects) odd(x.subject), odd(x.group), odd(x.affected_side);
  const fs::path dir = fs::temp_directory_path() / ("garrt_group_md_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_group_report(dir, a, g, nullptr, nullptr);
  std::ifstream md(dir / "summary.md");
  std::string line;
  int expected = -1, rows = 0;
  while (std::getline(md, line)) {
    if (line.empty() || line[0] != '|') {
      expected = -1;  // a table ends
      EXPECT_TRUE(line.rfind("- ", 0) == 0 || line.rfind("#", 0) == 0 || line.empty() || std::isdigit(line[0]) ||
                  line.rfind("Recordings:", 0) == 0 || line.rfind("Rejected", 0) == 0)
          << "a label's line break made a stray line: " << line;
      continue;
    }
    ++rows;
    if (expected < 0) expected = table_cells(line);
    EXPECT_EQ(table_cells(line), expected) << line;
  }
  EXPECT_GT(rows, 10);
  std::ifstream again(dir / "summary.md");
  std::stringstream ss;
  ss << again.rdbuf();
  EXPECT_NE(ss.str().find("| c\\|\\\\x ontrol \\| |"), std::string::npos) << "escaped as documented:\n" << ss.str();
  fs::remove_all(dir);
}

// Labels with Markdown's markup ('*', '_', '`', '<') were written as they are: "**a*b**" rendered
// in bold-italic, "<img ...>" as HTML; a file name with a backtick ended its code span early.
TEST(GroupAnalysis, SummaryEscapesMarkupInLabelsAndFencesFileNames) {
  const Fixture& f = fixture();
  TrialAnalysis a = f.trials;
  GroupAnalysis g = f.groups;
  for (GroupFit& x : g.groups) x.group = "*" + x.group + "_<b>`&";
  a.recordings_source = "b\\s/rec`s``.csv";
  a.targets_source = "`t.csv";
  const fs::path dir = fs::temp_directory_path() / ("garrt_group_markup_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_group_report(dir, a, g, nullptr, nullptr);
  std::ifstream in(dir / "summary.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string md = ss.str();
  EXPECT_NE(md.find("Recordings: ```b\\s/rec`s``.csv```, targets: `` `t.csv ``."), std::string::npos) << md;  // '\' as it is
  const std::string label = "**\\*" + f.groups.groups.front().group + "\\_\\<b\\>\\`\\&**";
  EXPECT_NE(md.find("- group " + label + ":"), std::string::npos) << md;
  fs::remove_all(dir);
}

std::string summary_of(const TrialAnalysis& a, const GroupAnalysis& g) {
  std::ostringstream os;
  write_summary_md(os, a, g);
  return os.str();
}

// A subject whose trials were all rejected vanished from subjects.csv and the Subjects table.
TEST(GroupAnalysis, ASubjectWithNoAcceptedTrialIsListedWithZeroTrials) {
  TrialAnalysis a = fixture().trials;
  const std::string gone = a.trials.front().subject;
  for (TrialResult& t : a.trials) {
    if (t.subject != gone) continue;
    t.status = TrialStatus::no_movement;
    t.target_T_wrist.reset();
  }
  GroupAnalysisOptions o;
  o.fit.iterations = 50;
  o.fit.chains = 1;
  const GroupAnalysis g = analyse_groups(a, o);
  std::size_t found = 0;
  for (const SubjectRow& s : g.subjects) {
    if (s.subject != gone) continue;
    ++found;
    EXPECT_EQ(s.trials, 0u);
    EXPECT_EQ(s.group, a.trials.front().group);
    EXPECT_EQ(s.affected_side, a.trials.front().affected_side);
    EXPECT_EQ(s.dominant, 0);
  }
  EXPECT_EQ(found, 1u);
  EXPECT_EQ(g.subjects.size(), fixture().groups.subjects.size());
  std::ostringstream csv;
  write_subjects_csv(csv, g);
  EXPECT_NE(csv.str().find("\n" + gone + "," + a.trials.front().group + "," + a.trials.front().affected_side + ",0,"),
            std::string::npos) << csv.str();
  const std::string md = summary_of(a, g);
  EXPECT_NE(md.find("| " + gone + " | " + a.trials.front().group + " | " + a.trials.front().affected_side + " | 0 |"),
            std::string::npos) << md;
}

// An empty group label was "(none)" in summary.md's list but an empty cell in its tables.
TEST(GroupAnalysis, AnEmptyGroupLabelIsNoneInEveryTable) {
  TrialAnalysis a = fixture().trials;
  GroupAnalysis g = fixture().groups;
  auto blank = [](std::string& s) {
    if (s == "control") s.clear();
  };
  for (TrialResult& t : a.trials) blank(t.group);
  for (GroupFit& x : g.groups) blank(x.group);
  for (ClusterSummary& x : g.clusters) blank(x.group);
  for (ClusterDistance& x : g.distances) blank(x.group);
  for (CompositionRow& x : g.composition) blank(x.group);
  for (SubjectRow& x : g.subjects) blank(x.group);
  const std::string md = summary_of(a, g);
  EXPECT_NE(md.find("- group **(none)**: "), std::string::npos) << md;
  EXPECT_NE(md.find("\n| (none) | 1 | "), std::string::npos) << md;                // Clusters, Composition
  EXPECT_NE(md.find(" | (none) |  | "), std::string::npos) << md;                  // Subjects (controls: no side)
  EXPECT_EQ(md.find("\n|  |"), std::string::npos) << md;
}

// Per-subject target rows no trial used (a subject spelt P1 there, P01 in the recordings).
TEST(GroupAnalysis, SummaryNotesTargetRowsNoTrialUsed) {
  TrialAnalysis a = fixture().trials;
  a.targets_source = "targets.csv";
  a.unused_target_rows = {{"P1", "NC", {}, 7}, {"P1", "FC", {}, 8}};
  EXPECT_NE(summary_of(a, fixture().groups)
                .find("- **Note**: 2 rows of `targets.csv` used by no trial (subject, target, line): P1, NC, line 7; P1, "
                      "FC, line 8 (a subject spelt otherwise in the recordings had the shared row)\n"),
            std::string::npos);
}

TEST(GroupAnalysis, BadOptionsAndNoAcceptedTrialThrow) {
  GroupAnalysisOptions o;
  o.group_by = "colour";
  EXPECT_THROW(analyse_groups(fixture().trials, o), garrt::InvalidArgument);
  TrialAnalysis empty;
  EXPECT_THROW(analyse_groups(empty, {}), garrt::InvalidArgument);
}

}  // namespace
