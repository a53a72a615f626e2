#pragma once
/// @file
/// Graspability maps: candidate TCP poses around the mug, graded by GraspQuality
/// (docs/graspmap.md, "Candidate generation").
///
/// Candidates are, per target, approach directions × rolls × standoffs:
///  - targets: `body_heights` points on the body axis (evenly between 20 % and 80 % of the height),
///    `handle_points` points on the handle's centre line (evenly over the middle 80 % of its arc) and
///    `rim_points` points on the rim's mid-wall circle (z = height, r = R − wall/2, azimuths
///    2π(k + ½)/rim_points);
///  - approach directions a (the TCP's +z, pointing from the gripper at the target), from
///    equal-area Fibonacci lattices: for body targets `approaches` points over the whole sphere,
///    turned by a random rotation per target, kept when the elevation of −a (where the gripper
///    comes from; +90° = from straight above) is in [elevation_min_deg, elevation_max_deg]; for
///    handle targets `handle_approaches` points over the cone of `handle_cone_deg` about the arc's
///    inward normal (the gripper comes from outside the loop), turned by a random angle about it and
///    filtered by the same elevation band; for rim targets `rim_approaches` points over the cone of
///    `rim_cone_deg` about −z, with no elevation band (the inner jaw only fits into the cup from
///    above);
///  - rolls about a, measured from each target's natural closing direction projected onto the plane
///    ⊥ a: horizontal (z × a) for the body, ±y (across the tube) for the handle, radial (across the
///    wall) for the rim. roll_span_deg = 180 gives k·180°/rolls, k = 0..rolls−1 — [0°, 180°) is
///    every roll, since the jaws are identical and roll + 180° is the same grasp; a smaller span
///    spreads the rolls evenly over [−span/2, span/2] (the expert's near-aligned demonstrations);
///  - standoffs s: the TCP is put at target − s·a (s > 0 backs the gripper off).
/// Candidates are listed target by target (body, handle, rim), then direction, roll, standoff. The
/// list depends only on the options and the seed (one stream stats::make_engine(seed, target index)
/// per target turns its lattice), and grading is split over `threads` without changing any result.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "garrt/grasp/grasp_quality.hpp"
#include "garrt/io/pose_csv.hpp"

namespace garrt::grasp {

/// Candidate generation (see the file comment). Lengths in metres, angles in degrees.
struct GraspMapOptions {
  int approaches = 40;               ///< body: Fibonacci lattice size over the whole sphere, before the elevation band
  int handle_approaches = 30;        ///< handle: lattice size over the handle's cone
  int rim_approaches = 12;           ///< rim: lattice size over the rim's cone
  double elevation_min_deg = -45.0;  ///< elevation band of the gripper's side (−a), body and handle targets
  double elevation_max_deg = 45.0;
  double handle_cone_deg = 60.0;     ///< handle approaches within this of the arc's inward normal
  double rim_cone_deg = 10.0;        ///< rim approaches within this of −z (from above; no elevation band)
  int rolls = 9;                     ///< rolls per direction
  double roll_span_deg = 40.0;       ///< 180: rolls k·180°/rolls over [0°, 180°); less: evenly over [−span/2, span/2]
  std::vector<double> standoffs = {0.0, 0.01};  ///< m, TCP backed off along −a
  int body_heights = 3;              ///< targets on the body axis
  int handle_points = 6;             ///< targets on the handle's centre line
  int rim_points = 12;               ///< targets on the rim's mid-wall circle
  std::uint64_t seed = 1;
  int threads = 1;                   ///< grading threads (≥ 1); results do not depend on it
};

/// Candidate generation for a mesh object (docs/graspmap.md, "Any mesh"): antipodal sampling.
///  - `surface_samples` points p uniform by area on the surface (stream stats::make_engine(seed, i)
///    for sample i), each with its triangle's outward normal n;
///  - per point `closing_directions` closing directions d: the first is −n, the others uniform in
///    the cone of half-angle cone_fraction · atan μ about −n (μ the measure's friction);
///  - the ray p + t·d meets the surface again at q (the first hit), the contact pair (p, q): kept when
///    min_width ≤ |q − p| ≤ opening − width_margin (the pre-grasp opening of the measure) and q's
///    outward normal lies within the friction cone about d (angle ≤ atan μ);
///  - per pair `rolls` approach directions a ⊥ d, evenly over 360° from a random offset, with the
///    TCP's y axis along d, z along a, and the TCP at the pair's midpoint backed off by each standoff
///    s along −a.
/// Listed sample by sample, then direction, roll, standoff.
struct MeshGraspMapOptions {
  int surface_samples = 300;
  int closing_directions = 2;
  double cone_fraction = 0.5;        ///< in [0, 1]: share of the friction cone the closing directions spread over
  int rolls = 12;
  std::vector<double> standoffs = {0.0, 0.01};  ///< m
  double width_margin = 0.004;       ///< m
  double min_width = 0.002;          ///< m
  std::uint64_t seed = 1;
  int threads = 1;
};

/// One graded candidate.
struct GraspMapEntry {
  Eigen::Isometry3d object_T_tcp = Eigen::Isometry3d::Identity();  ///< metres, object frame
  GraspGrade grade;
};

/// The candidate poses of `options` for `mug` (metres, object frame), in map order.
/// @throws InvalidArgument "garrt::grasp::graspmap_candidates: <field>: ..." for target counts < 0
///         or all 0, any approaches count < 1, rolls < 1, a roll span outside (0, 180], an empty
///         standoff list or a standoff not finite or beyond 1 m, an elevation range outside
///         [−90, 90] or with min > max, cones outside (0, 180].
std::vector<Eigen::Isometry3d> graspmap_candidates(const Mug& mug, const GraspMapOptions& options);

/// Grades every candidate of graspmap_candidates() with `quality`; one entry per candidate, failures
/// (quality 0) included. @throws InvalidArgument as graspmap_candidates(), or threads < 1.
std::vector<GraspMapEntry> generate_graspmap(const GraspQuality& quality, const GraspMapOptions& options);

/// The candidates of `options` for the mesh object of `quality` (metres, object frame).
/// @throws InvalidArgument when the measure's object is the mug, for counts < 1, a cone fraction
///         outside [0, 1], an empty standoff list, a standoff not finite or beyond 1 m, widths < 0.
std::vector<Eigen::Isometry3d> mesh_graspmap_candidates(const GraspQuality& quality, const MeshGraspMapOptions& options);

/// Grades every candidate of mesh_graspmap_candidates(); one entry per candidate, failures included.
std::vector<GraspMapEntry> generate_mesh_graspmap(const GraspQuality& quality, const MeshGraspMapOptions& options);

/// Demonstration-style candidates (docs/graspmap.md, "Demonstrations"): the way an expert's map is
/// made — a few canonical grasps, each demonstrated many times with the small variations of a hand
/// placing the gripper.
struct JitterOptions {
  std::size_t per_pose = 200;       ///< candidates per canonical pose, the canonical pose itself first
  double position_sigma = 0.3;      ///< standard deviation of each position coordinate, in the poses' unit (cm)
  double angle_sigma_deg = 3.0;     ///< standard deviation of each rotation-vector component, TCP frame, degrees
  std::uint64_t seed = 1;
};

/// For canonical pose k (in any length unit), `per_pose` candidates: the pose itself, then
/// p = p_k + σ_p·n₁ and R = R_k·exp([σ_r·n₂]×) with n₁, n₂ ~ N(0, I₃) drawn from the stream
/// stats::make_engine(seed, k) — so a candidate depends only on its canonical pose, its index and the
/// seed. Listed pose by pose. @throws InvalidArgument for per_pose < 1 or a σ that is negative or
/// not finite.
std::vector<geometry::Pose> jittered_poses(const std::vector<geometry::Pose>& canonical, const JitterOptions& options);

/// jittered_poses() of a table's poses, with every column but quality and type of canonical row k
/// carried to its copies (e.g. a `name` column naming the canonical grasp).
io::PoseTable jittered_table(const io::PoseTable& canonical, const JitterOptions& options);

/// Replaces the table's quality column by the grades and sets (or adds) its `type` column.
/// @throws InvalidArgument unless there is one grade per row.
void set_grades(io::PoseTable& table, const std::vector<GraspGrade>& grades);

/// Grades poses given in centimetres (a pose table as read from a CSV) on `threads` threads.
/// @returns one grade per pose, in order. @throws InvalidArgument if threads < 1.
std::vector<GraspGrade> grade_poses_cm(const GraspQuality& quality, const std::vector<geometry::Pose>& poses_cm,
                                       int threads = 1);

/// The entries as a pose table: positions in cm, orientations with w ≥ 0, a quality column and an
/// extra column `type` ("none" for quality 0; a mesh object's grade names its surface region).
io::PoseTable to_pose_table(const std::vector<GraspMapEntry>& entries);

/// Per-type counts of a map, for summaries and docs.
struct GraspMapTypeSummary {
  GraspType type = GraspType::kNone;
  std::size_t count = 0;          ///< rows of this type
  std::size_t good = 0;           ///< rows with quality ≥ the threshold
  double mean_quality = 0.0;      ///< over the rows of this type
  std::vector<std::size_t> histogram;  ///< counts per quality bin [k/bins, (k+1)/bins), 1.0 in the last
};
/// The `type` column's text of a grade: "none" for quality 0, the region for a mesh object, else
/// to_string(type).
std::string type_text(const GraspGrade& grade);

/// Summaries for none, handle, body and rim (in that order). @throws InvalidArgument if bins < 1.
std::vector<GraspMapTypeSummary> summarise_graspmap(const std::vector<GraspGrade>& grades, double good_threshold = 0.7,
                                                    int bins = 10);

}  // namespace garrt::grasp
