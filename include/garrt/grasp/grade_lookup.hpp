#pragma once
/// @file
/// Grade look-up on a graspability map (thesis §4.3.3): the grade of a pose is the grade of its
/// nearest map entry under the SE(3) distance
///
///     d(a, b) = |p_a − p_b| + w·θ(q_a, q_b),   θ = 2·acos|⟨q_a, q_b⟩| ∈ [0, π]   (q ≡ −q),
///
/// the distance of geometry::se3_distance(). The search is exact, through a k-d tree (nanoflann,
/// kept out of this header).
///
/// Why the k-d tree search is exact. d is not a Euclidean distance, so the tree indexes an
/// embedding whose distances bound d from below, and the search prunes by that bound and accepts
/// by the exact d. Entry i is stored as e_i = (p_i, 2w·q̂_i) ∈ R⁷ with q̂_i = canonical(q_i)
/// (w ≥ 0). For a query (p, q) with q̂ = canonical(q) let s = ±1 be the sign with ⟨s·q̂, q̂_i⟩ ≥ 0
/// (the one that gives θ). For unit quaternions at angle φ = θ/2 the chord is
/// c = |s·q̂ − q̂_i| = 2·sin(θ/4) ≤ θ/2, hence
///
///     d_i = |Δp| + w·θ ≥ |Δp| + 2w·c = |p − p_i| + |2w·s·q̂ − 2w·q̂_i|.
///
/// Over a box of the tree, with P and R the squared distances from ẽ_s = (p, 2w·s·q̂) to the box
/// over the 3 position axes and over the 4 quaternion axes, every entry inside has
/// d_i ≥ √P + √R (tighter than the tree's own Euclidean bound √(P + R), which would also be
/// valid). The search keeps the best exact distance d* so far and skips every box and point whose
/// bound is ≥ d*; so it misses no entry with d_i < d*. It runs with s = +1 and then s = −1; the
/// second pass is skipped when it cannot help: an entry whose sign is −1 has
/// d_i ≥ 2w·|q̂ + q̂_i| ≥ 2w·q̂_w (both w ≥ 0), so the pass is needed only while 2w·q̂_w < d*.
/// nanoflann (1.4) builds the tree; the branch-and-bound over its nodes is ours, since nanoflann's
/// search accumulates one Euclidean distance only. A relative slack of 1e-9 on d* keeps rounding
/// from ever skipping the answer. Ties (equal d, e.g. duplicated entries) go to the lowest entry
/// index, as in a linear scan.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "garrt/constants.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/io/pose_csv.hpp"

namespace garrt::grasp {

/// Exact nearest-entry look-up of grades on a graspability map.
///
/// Thread safety: nearest() is const, allocates nothing and keeps no state between calls, so any
/// number of threads may call it on the same const GradeLookup.
class GradeLookup {
 public:
  /// Default rotation weight in length units per radian: 18/π ≈ 5.73 cm/rad, so that 10° of
  /// rotation costs as much as 1 cm of translation. Why: turning the gripper by θ about its TCP
  /// moves the finger pads, which reach ≈ 2–9 cm from the TCP and touch the mug at its radius
  /// (4.1 cm), by about r·θ with r ≈ 5.7 cm; with this weight the two terms of d measure comparable
  /// displacements of the contacts. The map's grid (cm steps, ~10° roll steps) has the same ratio.
  /// Valid for maps in centimetres (the thesis's unit); scale it for other units.
  static constexpr double kDefaultRotationWeight = 18.0 / kPi;

  /// A nearest entry.
  struct Match {
    std::size_t index = 0;   ///< entry index (row of the map)
    double distance = 0.0;   ///< d(query, entry), map length units
    double quality = 0.0;    ///< grade of the entry
  };

  /// Builds the tree.
  /// @param poses map entries: object frame, in the map's length unit (cm); orientations are
  ///        normalised (need not be unit length).
  /// @param quality one grade per entry, in [0, 1].
  /// @param rotation_weight w, length units per radian, finite and ≥ 0.
  /// @throws InvalidArgument if poses is empty, quality has a different size, a pose is not
  ///         finite or has a zero quaternion, a grade lies outside [0, 1] or the weight is invalid.
  GradeLookup(std::vector<geometry::Pose> poses, std::vector<double> quality,
              double rotation_weight = kDefaultRotationWeight);

  /// From a graspability-map table (io::read_pose_csv()); positions are taken as they are (cm).
  /// @throws InvalidArgument if the table has no quality column, and as the constructor.
  static GradeLookup from_table(const io::PoseTable& table, double rotation_weight = kDefaultRotationWeight);

  GradeLookup(const GradeLookup& other);  ///< rebuilds the tree
  GradeLookup& operator=(const GradeLookup& other);
  /// A moved-from GradeLookup may only be assigned to or destroyed.
  GradeLookup(GradeLookup&& other) noexcept;
  GradeLookup& operator=(GradeLookup&& other) noexcept;
  ~GradeLookup();

  /// Exact nearest entry under d = |Δp| + w·angle(q_a, q_b) (q ≡ −q; geometry::se3_distance).
  /// @param object_T_tcp query pose in the map's frame and unit; its quaternion is normalised.
  /// Ties go to the lowest index. Allocation-free; O(log n) typical.
  /// @throws InvalidArgument if the query is not finite or its quaternion is zero.
  Match nearest(const geometry::Pose& object_T_tcp) const;

  /// nearest() when the nearest entry lies within `radius` (d ≤ radius), else nothing; faster
  /// than nearest() for queries far from the map (the search prunes at the radius from the start).
  /// @throws InvalidArgument as nearest(), or for a radius below 0 or NaN.
  std::optional<Match> nearest_within(const geometry::Pose& object_T_tcp, double radius) const;

  /// The same answer by a linear scan over all entries (reference for tests and checks), O(n).
  Match nearest_linear(const geometry::Pose& object_T_tcp) const;

  /// Number of entries.
  std::size_t size() const;
  /// w, length units per radian.
  double rotation_weight() const;
  /// The entries (orientations normalised) and their grades.
  const std::vector<geometry::Pose>& poses() const;
  const std::vector<double>& quality() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace garrt::grasp
