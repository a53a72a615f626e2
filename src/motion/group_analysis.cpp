#include "garrt/motion/group_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "csv_fields.hpp"
#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/trials_csv.hpp"

namespace garrt::motion {

namespace {

const std::string& group_key(const TrialResult& t, const std::string& by) {
  if (by == "group") return t.group;
  if (by == "affected_side") return t.affected_side;
  if (by == "target") return t.target;
  return t.subject;
}

int max_clusters(const GroupAnalysis& g) {
  int k = 0;
  for (const auto& s : g.subjects) k = std::max(k, static_cast<int>(s.counts.size()));
  return k;
}

constexpr int kFewPoses = 4;  // a cluster of fewer poses has no estimable 3-D covariance

std::string fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

// A label in summary.md: the characters Markdown would read as markup — '|' (it split the table's
// row), '\\', '`', '*', '_', '[', ']', '<', '>', '&', '~', '#' — backslash-escaped (CommonMark escapes
// any ASCII punctuation so), each line break a space (one ended the row or the list item), other
// control bytes as io::escape_control_bytes writes them; the CSV files quote instead.
std::string md(const std::string& label) {
  std::string out;
  for (std::size_t i = 0; i < label.size(); ++i) {
    const char c = label[i];
    if (c == '\r' && i + 1 < label.size() && label[i + 1] == '\n') continue;  // CR LF: one space
    if (std::string_view("|\\`*_[]<>&~#").find(c) != std::string_view::npos)
      out.append({'\\', c});
    else
      out += c == '\r' || c == '\n' ? std::string(" ") : io::escape_control_bytes(std::string_view(&c, 1));
  }
  return out;
}

// A group label in summary.md: md(label), or "(none)" for an empty one (in every list and table).
std::string md_label(const std::string& label) { return label.empty() ? std::string("(none)") : md(label); }

// A file name in summary.md as a code span (its text shown as it is, '\' too): control bytes
// escaped, fenced by one backtick more than its longest run of them, spaced when it starts or ends
// with one; an empty name is "(none)".
std::string md_code(const std::string& path) {
  if (path.empty()) return "(none)";
  std::string text;
  for (const char c : path) {
    const bool control = static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    text += control ? io::escape_control_bytes(std::string_view(&c, 1)) : std::string(1, c);
  }
  std::size_t longest = 0, run = 0;
  for (const char c : text) longest = std::max(longest, run = c == '`' ? run + 1 : 0);
  const std::string fence(longest + 1, '`');
  const bool pad = !text.empty() && (text.front() == '`' || text.back() == '`');
  return fence + (pad ? " " : "") + text + (pad ? " " : "") + fence;
}

// Decimals of a length and of a squared length in summary.md, the same relative precision for
// every unit (in m, two decimals showed every covariance as 0.00).
int length_digits(LengthUnit u) { return u == LengthUnit::m ? 4 : (u == LengthUnit::mm ? 1 : 2); }
int area_digits(LengthUnit u) { return u == LengthUnit::m ? 6 : (u == LengthUnit::mm ? 0 : 2); }

// summary.md's dominant cell: the cluster with most trials, every one of them on a tie.
std::string dominant_text(const SubjectRow& s) {
  if (s.dominant <= 0) return "–";
  const std::size_t top = s.counts[static_cast<std::size_t>(s.dominant - 1)];
  std::string tied;
  for (std::size_t j = 0; j < s.counts.size(); ++j)
    if (s.counts[j] == top && static_cast<int>(j) + 1 != s.dominant) tied += ", " + std::to_string(j + 1);
  return tied.empty() ? std::to_string(s.dominant) : "tie: " + std::to_string(s.dominant) + tied;
}

// summary.md's note on TrialAnalysis::unused_target_rows (the first 10 listed).
std::string unused_targets_note(const TrialAnalysis& a) {
  constexpr std::size_t kListed = 10;
  const std::vector<TargetEntry>& rows = a.unused_target_rows;
  std::string out = std::to_string(rows.size()) + (rows.size() == 1 ? " row" : " rows") + " of " + md_code(a.targets_source) +
                    " used by no trial (subject, target, line): ";
  for (std::size_t i = 0; i < rows.size() && i < kListed; ++i)
    out += (i > 0 ? "; " : "") + md(rows[i].subject) + ", " + md(rows[i].target) + ", line " + std::to_string(rows[i].line);
  if (rows.size() > kListed) out += "; and " + std::to_string(rows.size() - kListed) + " more";
  return out + " (a subject spelt otherwise in the recordings had the shared row)";
}

// Lines of summary.md's notes: groups with no accepted trial, target rows no trial used, subjects
// under two groups or sides.
std::vector<std::string> report_notes(const TrialAnalysis& a, const GroupAnalysis& g) {
  std::vector<std::string> notes;
  std::map<std::string, std::size_t> all, fitted;
  for (const TrialResult& t : a.trials) ++all[group_key(t, g.group_by)];
  for (const GroupFit& gf : g.groups) fitted[gf.group] = 1;
  for (const auto& [group, n] : all)
    if (!fitted.count(group))
      notes.push_back(g.group_by + " **" + md_label(group) + "**: no accepted trial of " + std::to_string(n) +
                      " (reasons in `trials.csv`), no density");
  if (!a.unused_target_rows.empty()) notes.push_back(unused_targets_note(a));
  std::map<std::string, std::set<std::string>> groups_of, sides_of;
  for (const TrialResult& t : a.trials) {
    groups_of[t.subject].insert(t.group);
    sides_of[t.subject].insert(t.affected_side);
  }
  auto list = [](const std::set<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + md_label(x);
    return out;
  };
  for (const auto& [subject, v] : groups_of)
    if (v.size() > 1) notes.push_back("subject " + md(subject) + " has trials in more than one group: " + list(v));
  for (const auto& [subject, v] : sides_of)
    if (v.size() > 1) notes.push_back("subject " + md(subject) + " has trials with more than one affected side: " + list(v));
  return notes;
}

template <class Write>
void write_atomic(const std::filesystem::path& path, Write&& write) {
  io::AtomicFile file(path);
  write(file.stream());
  file.commit();
}

/// The clusters of one group's fit, with their spread, and the distances between them.
void add_clusters(const GroupFit& gf, const std::vector<geometry::Pose>& poses, GroupAnalysis& out) {
  const density::Mixture& m = gf.fit.summary.mixture;
  const int K = static_cast<int>(m.size());
  for (int j = 0; j < K; ++j) {
    const auto& c = m.component(static_cast<std::size_t>(j));
    ClusterSummary s;
    s.group = gf.group;
    s.cluster = j + 1;
    s.weight = c.weight();
    s.mean = c.position().mean();
    s.covariance = c.position().covariance();
    s.kappa = c.kappa();
    s.orientation = geometry::canonical(c.orientation().mean());
    s.position_variance = s.covariance.trace();
    double angle_sum = 0.0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (gf.clusters[k] != s.cluster) continue;
      ++s.count;
      angle_sum += geometry::rotation_angle(poses[k].orientation, s.orientation);
    }
    s.mean_angle_deg = s.count > 0 ? angle_sum / static_cast<double>(s.count) * kDegPerRad
                                   : std::numeric_limits<double>::quiet_NaN();
    out.clusters.push_back(s);
  }
  const std::size_t first = out.clusters.size() - static_cast<std::size_t>(K);
  for (int a = 0; a < K; ++a) {
    for (int b = a + 1; b < K; ++b) {
      const ClusterSummary& ca = out.clusters[first + static_cast<std::size_t>(a)];
      const ClusterSummary& cb = out.clusters[first + static_cast<std::size_t>(b)];
      out.distances.push_back({gf.group, a + 1, b + 1, (ca.mean - cb.mean).norm(),
                               geometry::rotation_angle(ca.orientation, cb.orientation) * kDegPerRad});
    }
  }
}

/// Composition of one group by target, targets in order of first appearance.
void add_composition(const GroupFit& gf, const TrialAnalysis& analysis, int K, GroupAnalysis& out) {
  std::vector<std::string> targets;
  for (std::size_t i : gf.trials) {
    const std::string& tg = analysis.trials[i].target;
    if (std::find(targets.begin(), targets.end(), tg) == targets.end()) targets.push_back(tg);
  }
  for (int j = 0; j <= K; ++j) {
    for (const std::string& tg : targets) {
      CompositionRow row{gf.group, j, tg, 0};
      for (std::size_t k = 0; k < gf.trials.size(); ++k)
        if (gf.clusters[k] == j && analysis.trials[gf.trials[k]].target == tg) ++row.count;
      if (j > 0 || row.count > 0) out.composition.push_back(row);  // unassigned rows only when present
    }
  }
}

/// One group's subjects, in order of first appearance.
void add_subjects(const GroupFit& gf, const TrialAnalysis& analysis, int K, GroupAnalysis& out) {
  std::vector<std::string> subjects;
  for (std::size_t i : gf.trials) {
    const std::string& s = analysis.trials[i].subject;
    if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) subjects.push_back(s);
  }
  for (const std::string& s : subjects) {
    SubjectRow row;
    row.subject = s;
    row.group = gf.group;
    row.counts.assign(static_cast<std::size_t>(K), 0);
    std::set<std::string> sides;
    for (std::size_t k = 0; k < gf.trials.size(); ++k) {
      const TrialResult& t = analysis.trials[gf.trials[k]];
      if (t.subject != s) continue;
      sides.insert(t.affected_side);
      ++row.trials;
      if (gf.clusters[k] == 0) {
        ++row.unassigned;
      } else {
        ++row.counts[static_cast<std::size_t>(gf.clusters[k] - 1)];
      }
    }
    for (const std::string& side : sides) row.affected_side += (row.affected_side.empty() ? "" : "/") + side;
    std::size_t best = 0;
    for (int j = 0; j < K; ++j) {
      if (row.counts[static_cast<std::size_t>(j)] > best) {
        best = row.counts[static_cast<std::size_t>(j)];
        row.dominant = j + 1;
      }
    }
    out.subjects.push_back(row);
  }
}

/// A row with trials = 0 for each subject with trials in a group but none accepted there, after
/// the group's other rows (at the end for a group with no density); cluster counts 0.
void add_unaccepted_subjects(const TrialAnalysis& analysis, GroupAnalysis& out) {
  for (const TrialResult& t : analysis.trials) {
    const std::string& g = group_key(t, out.group_by);
    auto in_group = [&](const SubjectRow& r) { return r.group == g; };
    if (std::any_of(out.subjects.begin(), out.subjects.end(),
                    [&](const SubjectRow& r) { return in_group(r) && r.subject == t.subject; }))
      continue;
    SubjectRow row{t.subject, g, {}, 0, {}, 0, 0};
    std::set<std::string> sides;
    for (const TrialResult& u : analysis.trials)
      if (u.subject == t.subject && group_key(u, out.group_by) == g) sides.insert(u.affected_side);
    for (const std::string& side : sides) row.affected_side += (row.affected_side.empty() ? "" : "/") + side;
    for (const GroupFit& gf : out.groups)
      if (gf.group == g) row.counts.assign(gf.fit.summary.mixture.size(), 0);
    const auto last = std::find_if(out.subjects.rbegin(), out.subjects.rend(), in_group);
    out.subjects.insert(last.base(), std::move(row));
  }
}

}  // namespace

GroupAnalysis analyse_groups(const TrialAnalysis& analysis, const GroupAnalysisOptions& options,
                             const dpmm::ProgressCallback& progress) {
  constexpr const char* kWhere = "garrt::motion::analyse_groups";
  const std::string& by = options.group_by;
  check_arg(by == "group" || by == "affected_side" || by == "target" || by == "subject", kWhere,
            "group_by must be group, affected_side, target or subject, got '", by, "'");
  GroupAnalysis out;
  out.group_by = by;
  std::vector<std::string> names;
  for (const TrialResult& t : analysis.trials) {
    if (!t.accepted() || !t.target_T_wrist) continue;
    const std::string& g = group_key(t, by);
    if (std::find(names.begin(), names.end(), g) == names.end()) names.push_back(g);
  }
  check_arg(!names.empty(), kWhere, "no accepted trial to fit (", analysis.trials.size(), " trials, all rejected)");
  const std::string units = unit_name(analysis.units);

  for (const std::string& g : names) {
    std::vector<std::size_t> indices;
    std::vector<geometry::Pose> poses;
    for (std::size_t i = 0; i < analysis.trials.size(); ++i) {
      const TrialResult& t = analysis.trials[i];
      if (!t.accepted() || !t.target_T_wrist || group_key(t, by) != g) continue;
      indices.push_back(i);
      poses.push_back(*t.target_T_wrist);
    }
    GroupFit gf{g, std::move(indices), {}, dpmm::fit(poses, options.fit, units, progress)};
    const auto& labels = gf.fit.summary.labels;
    for (std::size_t k = 0; k < poses.size(); ++k) gf.clusters.push_back(k < labels.size() && labels[k] >= 0 ? labels[k] + 1 : 0);
    const int K = static_cast<int>(gf.fit.summary.mixture.size());
    add_clusters(gf, poses, out);
    add_composition(gf, analysis, K, out);
    add_subjects(gf, analysis, K, out);
    out.groups.push_back(std::move(gf));
  }
  add_unaccepted_subjects(analysis, out);
  return out;
}

const std::vector<std::string>& clusters_csv_columns() {
  static const std::vector<std::string> c = {"group",  "cluster", "weight", "n",      "mean_x", "mean_y", "mean_z",
                                             "cov_xx", "cov_xy",  "cov_xz", "cov_yy", "cov_yz", "cov_zz", "kappa",
                                             "qw",     "qx",      "qy",     "qz",     "position_variance",
                                             "mean_angle_deg"};
  return c;
}

const std::vector<std::string>& composition_csv_columns() {
  static const std::vector<std::string> c = {"group", "cluster", "target", "count"};
  return c;
}

const std::vector<std::string>& distances_csv_columns() {
  static const std::vector<std::string> c = {"group", "cluster_a", "cluster_b", "position_distance", "orientation_angle_deg"};
  return c;
}

std::vector<std::string> subjects_csv_columns(int max_clusters) {
  std::vector<std::string> c = {"subject", "group", "affected_side", "trials"};
  for (int j = 1; j <= max_clusters; ++j) c.push_back("cluster_" + std::to_string(j));
  c.emplace_back("unassigned");
  c.emplace_back("dominant_cluster");
  return c;
}

void write_clusters_csv(std::ostream& os, const GroupAnalysis& g, const std::string& units) {
  os << "# garrt clusters: one DP Gaussian x vMF density per " << g.group_by << " (target-centred final wrist poses)\n";
  os << "# units: " << units << " (mean), " << units << "^2 (cov, position_variance = trace), deg (mean_angle_deg)\n";
  io::write_csv_row(os, clusters_csv_columns());
  for (const ClusterSummary& c : g.clusters) {
    std::vector<std::string> f = {c.group, std::to_string(c.cluster), io::format_double(c.weight), std::to_string(c.count)};
    for (int i = 0; i < 3; ++i) f.push_back(io::format_double(c.mean[i]));
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) f.push_back(io::format_double(c.covariance(i, j)));
    f.push_back(io::format_double(c.kappa));
    for (int i = 0; i < 4; ++i) f.push_back(io::format_double(c.orientation[i]));
    f.push_back(io::format_double(c.position_variance));
    f.push_back(detail::number_or_empty(c.mean_angle_deg));
    io::write_csv_row(os, f);
  }
}

void write_composition_csv(std::ostream& os, const GroupAnalysis& g) {
  os << "# garrt composition: accepted trials per " << g.group_by << ", cluster (0 = unassigned) and target\n";
  io::write_csv_row(os, composition_csv_columns());
  for (const CompositionRow& r : g.composition)
    io::write_csv_row(os, std::vector<std::string>{r.group, std::to_string(r.cluster), r.target, std::to_string(r.count)});
}

void write_subjects_csv(std::ostream& os, const GroupAnalysis& g) {
  const int K = max_clusters(g);
  os << "# garrt subjects: accepted trials per cluster of the subject's " << g.group_by
     << " density (empty: the group has fewer clusters)\n";
  io::write_csv_row(os, subjects_csv_columns(K));
  for (const SubjectRow& s : g.subjects) {
    std::vector<std::string> f = {s.subject, s.group, s.affected_side, std::to_string(s.trials)};
    for (int j = 0; j < K; ++j)
      f.push_back(j < static_cast<int>(s.counts.size()) ? std::to_string(s.counts[static_cast<std::size_t>(j)]) : std::string());
    f.push_back(std::to_string(s.unassigned));
    f.push_back(s.dominant > 0 ? std::to_string(s.dominant) : std::string());
    io::write_csv_row(os, f);
  }
}

void write_distances_csv(std::ostream& os, const GroupAnalysis& g, const std::string& units) {
  os << "# garrt distances between cluster means within a " << g.group_by << "; position in " << units
     << ", orientation as rotation angle in deg (q = -q)\n";
  io::write_csv_row(os, distances_csv_columns());
  for (const ClusterDistance& d : g.distances)
    io::write_csv_row(os, std::vector<std::string>{d.group, std::to_string(d.a), std::to_string(d.b),
                                                   io::format_double(d.position), io::format_double(d.orientation_deg)});
}

void write_summary_md(std::ostream& os, const TrialAnalysis& a, const GroupAnalysis& g) {
  const std::string u = unit_name(a.units);
  os << "# Stroke report\n\n";
  os << "Recordings: " << md_code(a.recordings_source) << ", targets: " << md_code(a.targets_source) << ". " << a.trials.size()
     << " trials, " << a.accepted_count() << " accepted (" << fmt(100.0 * static_cast<double>(a.accepted_count()) /
                                                                               static_cast<double>(std::max<std::size_t>(a.trials.size(), 1)), 1)
     << " %). One DP Gaussian × vMF density per " << g.group_by << " of the final wrist poses (target-centred, " << u
     << ").\n\n";
  std::map<std::string, std::size_t> rejected;
  for (const TrialResult& t : a.trials)
    if (!t.accepted()) ++rejected[status_code(t.status)];
  if (!rejected.empty()) {
    os << "Rejected trials by reason:";
    for (const auto& [k, v] : rejected) os << " " << k << " " << v << ";";
    os << " details in `trials.csv`.\n\n";
  }
  for (const GroupFit& gf : g.groups) {
    os << "- " << g.group_by << " **" << md_label(gf.group) << "**: " << gf.trials.size() << " poses, K = "
       << gf.fit.summary.mixture.size() << ", " << gf.fit.iterations << " iterations per chain"
       << (gf.fit.converged ? "" : " (did **not** converge: split R̂ ≥ target)") << "\n";
  }
  for (const std::string& note : report_notes(a, g)) os << "- **Note**: " << note << "\n";
  os << "\n## Clusters\n\n| " << g.group_by << " | cluster | weight | n | mean (" << u << ") | cov diag (" << u
     << "²) | trace | κ | mean q [w,x,y,z] | mean angle to q̄ (deg) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const int ld = length_digits(a.units), ad = area_digits(a.units);
  std::size_t few = 0;
  for (const ClusterSummary& c : g.clusters) {
    few += c.count < kFewPoses;
    os << "| " << md_label(c.group) << " | " << c.cluster << " | " << fmt(c.weight, 3) << " | " << c.count << " | ["
       << fmt(c.mean[0], ld) << ", " << fmt(c.mean[1], ld) << ", " << fmt(c.mean[2], ld) << "] | "
       << fmt(c.covariance(0, 0), ad) << ", " << fmt(c.covariance(1, 1), ad) << ", "
       << fmt(c.covariance(2, 2), ad) << " | " << fmt(c.position_variance, ad) << " | "
       << fmt(c.kappa, 1) << " | [" << fmt(c.orientation[0], 3) << ", " << fmt(c.orientation[1], 3)
       << ", " << fmt(c.orientation[2], 3) << ", " << fmt(c.orientation[3], 3) << "] | "
       << fmt(c.mean_angle_deg, 1) << " |\n";
  }
  if (few > 0) {
    os << "\n" << few << " cluster(s) hold fewer than " << kFewPoses
       << " poses: their covariance and κ are not estimates (one pose gives covariance 0 and κ at its cap, 1e6).\n";
  }
  os << "\n## Distances between cluster means\n\n| " << g.group_by << " | clusters | position (" << u
     << ") | orientation (deg) |\n|---|---|---|---|\n";
  for (const ClusterDistance& d : g.distances)
    os << "| " << md_label(d.group) << " | " << d.a << "–" << d.b << " | " << fmt(d.position, ld) << " | "
       << fmt(d.orientation_deg, 1) << " |\n";
  os << "\n## Composition by target\n\n| " << g.group_by << " | cluster | target | trials |\n|---|---|---|---|\n";
  for (const CompositionRow& r : g.composition)
    os << "| " << md_label(r.group) << " | " << (r.cluster > 0 ? std::to_string(r.cluster) : "unassigned") << " | " << md(r.target)
       << " | " << r.count << " |\n";
  const int K = max_clusters(g);
  os << "\n## Subjects\n\n| subject | " << g.group_by << " | affected side | trials |";
  for (int j = 1; j <= K; ++j) os << " cluster " << j << " |";
  os << " unassigned | dominant |\n|---|---|---|---|";
  for (int j = 0; j <= K + 1; ++j) os << "---|";
  os << "\n";
  for (const SubjectRow& s : g.subjects) {
    os << "| " << md(s.subject) << " | " << md_label(s.group) << " | " << md(s.affected_side) << " | " << s.trials << " |";
    for (int j = 0; j < K; ++j)
      os << " " << (j < static_cast<int>(s.counts.size()) ? std::to_string(s.counts[static_cast<std::size_t>(j)]) : "") << " |";
    os << " " << s.unassigned << " | " << dominant_text(s) << " |\n";
  }
}

void write_profiles_csv(std::ostream& os, const Recording& recording, const TargetTable& targets,
                        const TrialAnalysis& a, const std::string& group_by) {
  os << "# garrt profiles: one accepted trial per " << group_by << " and target; wrist_speed in "
     << unit_name(a.units) << "/s, hand angular speed in deg/s\n";
  io::write_csv_row(os, std::vector<std::string>{"group", "subject", "target", "trial", "time_s", "wrist_speed",
                                                 "hand_angular_speed_deg_s"});
  std::set<std::pair<std::string, std::string>> done;
  for (std::size_t i = 0; i < a.trials.size() && i < recording.trials.size(); ++i) {
    const TrialResult& t = a.trials[i];
    const std::string& g = group_key(t, group_by);
    if (!t.accepted() || !done.insert({g, t.target}).second) continue;
    TrialSignals s;
    analyse_trial(recording.trials[i], recording.header, targets, a.options, &s);
    for (std::size_t k = 0; k < s.time_s.size(); ++k)
      io::write_csv_row(os, std::vector<std::string>{g, t.subject, t.target, t.trial, io::format_double(s.time_s[k]),
                                                     io::format_double(s.wrist_speed[k]),
                                                     io::format_double(s.hand_angular_speed_deg_s[k])});
  }
}

void write_group_report(const std::filesystem::path& dir, const TrialAnalysis& a, const GroupAnalysis& g,
                        const Recording* recording, const TargetTable* targets) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(garrt::detail::concat(dir.string(), ": cannot create directory: ", ec.message()));
  const std::string u = unit_name(a.units);
  write_trials_csv(dir / "trials.csv", a);
  write_atomic(dir / "clusters.csv", [&](std::ostream& os) { write_clusters_csv(os, g, u); });
  write_atomic(dir / "composition.csv", [&](std::ostream& os) { write_composition_csv(os, g); });
  write_atomic(dir / "subjects.csv", [&](std::ostream& os) { write_subjects_csv(os, g); });
  write_atomic(dir / "distances.csv", [&](std::ostream& os) { write_distances_csv(os, g, u); });
  if (recording != nullptr && targets != nullptr)
    write_atomic(dir / "profiles.csv", [&](std::ostream& os) { write_profiles_csv(os, *recording, *targets, a, g.group_by); });
  write_atomic(dir / "summary.md", [&](std::ostream& os) { write_summary_md(os, a, g); });
}

}  // namespace garrt::motion
