#pragma once
/// @file
/// Group analysis of reach-to-grasp recordings (thesis §5.2.5 and §5.3; docs/stroke.md): one
/// Dirichlet-process Gaussian × vMF density per group of the accepted trials' final wrist poses
/// (target-centred frame), then the tables of the stroke report (docs/stroke.md):
///  - clusters.csv    group, cluster, weight, n, mean, covariance, κ, mean orientation, and the
///                    within-cluster spread: trace of the covariance and the mean rotation angle of
///                    the cluster's trials to the cluster's mean orientation;
///  - composition.csv group, cluster, target, count (thesis Figs. 5.7 and 5.10);
///  - subjects.csv    subject, group, affected side, trials, counts per cluster, unassigned,
///                    dominant cluster (thesis Table 13);
///  - distances.csv   group, cluster a, cluster b, distance between position means, rotation
///                    angle between mean orientations (thesis §5.3.1–5.3.2);
///  - profiles.csv    filtered wrist and hand speed of one accepted trial per group and target,
///                    for the figures (events in trials.csv);
///  - summary.md      the tables above in Markdown.
/// Clusters are numbered from 1 within a group, heaviest first (the fit's component order). A
/// trial whose fitted component the fit dropped under min_weight (kept_components) is "unassigned".

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "garrt/dpmm/fit.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/motion/analysis.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Settings of the group analysis.
struct GroupAnalysisOptions {
  /// Trial label that forms the groups: "group" (default), "affected_side", "target" or "subject".
  std::string group_by = "group";
  dpmm::FitOptions fit;  ///< DP fit settings, used for every group (thesis Table 8: --kappa-prior 5,4.7)
};

/// One fitted cluster of a group.
struct ClusterSummary {
  std::string group;
  int cluster = 0;           ///< 1-based within the group, heaviest first
  double weight = 0.0;
  std::size_t count = 0;     ///< trials assigned to it
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double kappa = 0.0;
  geometry::Quaternion orientation = geometry::identity_quaternion();  ///< mean, w ≥ 0
  double position_variance = 0.0;  ///< trace of the covariance (units²)
  double mean_angle_deg = 0.0;     ///< mean rotation angle of its trials to the mean orientation (NaN if none)
};

/// Trials of one group and cluster at one target.
struct CompositionRow {
  std::string group;
  int cluster = 0;  ///< 0 = unassigned
  std::string target;
  std::size_t count = 0;
};

/// One subject's trials by cluster of their group's density.
struct SubjectRow {
  std::string subject, group, affected_side;
  std::size_t trials = 0;           ///< accepted trials (0: the subject's trials in the group were all rejected)
  std::vector<std::size_t> counts;  ///< per cluster 1..K of the group
  std::size_t unassigned = 0;
  int dominant = 0;                 ///< cluster with most trials (lowest number on ties), 0 if none
};

/// Distance between two clusters' means within a group.
struct ClusterDistance {
  std::string group;
  int a = 0, b = 0;
  double position = 0.0;          ///< |μ_a − μ_b| (units)
  double orientation_deg = 0.0;   ///< rotation angle between the mean orientations, q ≡ −q
};

/// The fit of one group.
struct GroupFit {
  std::string group;
  std::vector<std::size_t> trials;  ///< indices into TrialAnalysis::trials of the fitted poses
  std::vector<int> clusters;        ///< per fitted pose: 1-based cluster, 0 = unassigned
  dpmm::FitResult fit;
};

/// Everything in the report.
struct GroupAnalysis {
  std::string group_by;
  std::vector<GroupFit> groups;  ///< in order of first appearance in the recording
  std::vector<ClusterSummary> clusters;
  std::vector<CompositionRow> composition;
  std::vector<SubjectRow> subjects;
  std::vector<ClusterDistance> distances;
};

/// Fits one density per group and computes the report's tables.
/// @param analysis the per-trial analysis (analyse_recording()); only accepted trials are used.
/// @param options grouping and fit settings.
/// @param progress called during each group's fit (may be empty).
/// @throws InvalidArgument for an unknown group_by, invalid fit options, or no accepted trial.
GroupAnalysis analyse_groups(const TrialAnalysis& analysis, const GroupAnalysisOptions& options = {},
                             const dpmm::ProgressCallback& progress = {});

/// Columns of clusters.csv.
const std::vector<std::string>& clusters_csv_columns();
/// Columns of composition.csv.
const std::vector<std::string>& composition_csv_columns();
/// Columns of distances.csv.
const std::vector<std::string>& distances_csv_columns();
/// Columns of subjects.csv for at most `max_clusters` clusters per group: subject, group,
/// affected_side, trials, cluster_1..cluster_K, unassigned, dominant_cluster.
std::vector<std::string> subjects_csv_columns(int max_clusters);

/// clusters.csv (columns clusters_csv_columns()), after a header comment; `units` of the positions.
void write_clusters_csv(std::ostream& os, const GroupAnalysis& g, const std::string& units);

/// composition.csv (columns composition_csv_columns()), after a header comment.
void write_composition_csv(std::ostream& os, const GroupAnalysis& g);

/// subjects.csv (columns subjects_csv_columns()), after a header comment.
void write_subjects_csv(std::ostream& os, const GroupAnalysis& g);

/// distances.csv (columns distances_csv_columns()), after a header comment; `units` of the positions.
void write_distances_csv(std::ostream& os, const GroupAnalysis& g, const std::string& units);

/// summary.md: trial counts, clusters, distances, composition and subjects as Markdown tables.
void write_summary_md(std::ostream& os, const TrialAnalysis& a, const GroupAnalysis& g);

/// profiles.csv: filtered wrist speed and hand angular speed of the first accepted trial of each
/// group and target (events in trials.csv, matched on subject, target and trial).
void write_profiles_csv(std::ostream& os, const Recording& recording, const TargetTable& targets,
                        const TrialAnalysis& a, const std::string& group_by);

/// Writes the report directory (created if missing): trials.csv, clusters.csv, composition.csv,
/// subjects.csv, distances.csv, summary.md, and profiles.csv when `recording` is given; each file
/// through io::AtomicFile.
/// @throws IoError if the directory or a file cannot be written.
void write_group_report(const std::filesystem::path& dir, const TrialAnalysis& a, const GroupAnalysis& g,
                        const Recording* recording = nullptr, const TargetTable* targets = nullptr);

}  // namespace garrt::motion
