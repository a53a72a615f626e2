#include "garrt/grasp/grade_lookup.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "garrt/error.hpp"

namespace garrt::grasp {

namespace {

constexpr int kDim = 7;                   // (p, 2w·q̂)
constexpr std::size_t kLeafSize = 6;      // callgrind: 4–8 within 3 % of each other, 12 +10 % instructions
constexpr double kRadiusSlack = 1e-9;     // relative, see the header

/// Normalised copy of a quaternion, or an error naming the function and the entry.
geometry::Quaternion checked_unit(const geometry::Quaternion& q, const char* where, const char* what,
                                  std::size_t index) {
  const double n = q.norm();
  check_arg(q.allFinite() && n > 0.0, where, what, index, " has a zero or non-finite quaternion");
  return q / n;
}

}  // namespace

struct GradeLookup::Impl {
  std::vector<geometry::Pose> poses;
  std::vector<double> quality;
  double weight = kDefaultRotationWeight;
  std::vector<double> points;  // e(p_i, q̂_i), q̂_i canonical (w ≥ 0); kDim per entry, entry order

  // nanoflann's dataset interface (used while the tree is built).
  std::size_t kdtree_get_point_count() const { return points.size() / kDim; }
  double kdtree_get_pt(std::uint32_t index, std::size_t dim) const {
    return points[static_cast<std::size_t>(index) * kDim + dim];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }

  using Metric = nanoflann::L2_Simple_Adaptor<double, Impl, double, std::uint32_t>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<Metric, Impl, kDim, std::uint32_t>;
  using Node = Tree::Node;
  // The tree keeps a reference to this Impl, which lives behind a unique_ptr and never moves.
  std::unique_ptr<Tree> tree;
  // The points again, in the tree's leaf order (tree->vAcc), so a leaf is one contiguous block.
  std::vector<double> leaf_points;
  std::vector<std::uint32_t> leaf_entries;

  void build() {
    const std::size_t n = poses.size();
    points.resize(n * kDim);
    for (std::size_t i = 0; i < n; ++i) {
      double* a = points.data() + i * kDim;
      const geometry::Quaternion q = geometry::canonical(poses[i].orientation);
      for (int k = 0; k < 3; ++k) a[k] = poses[i].position[k];
      for (int k = 0; k < 4; ++k) a[3 + k] = 2.0 * weight * q[k];
    }
    tree = std::make_unique<Tree>(kDim, *this, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
    leaf_points.resize(n * kDim);
    leaf_entries.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t e = tree->vAcc[i];
      leaf_entries[i] = e;
      for (int k = 0; k < kDim; ++k) leaf_points[i * kDim + k] = points[static_cast<std::size_t>(e) * kDim + k];
    }
  }
};

namespace {

/// Branch-and-bound search of the exact nearest entry on nanoflann's tree (its nodes, split
/// values and bounding box), with a bound tighter than the tree's own Euclidean one.
///
/// For an embedded query ẽ = (p, 2w·s·q̂), s = ±1, and a cell of the tree, let P and R be the
/// squared distances from ẽ to the cell's box over the position axes and over the quaternion
/// axes. Every entry (p_i, q̂_i) in the cell has |Δp| ≥ √P and 2w·|s·q̂ − q̂_i| ≥ √R, so when s is
/// the sign of ⟨q, q_i⟩ (the one that gives θ), d_i ≥ |Δp| + 2w·c_i ≥ √P + √R (header). The search
/// skips cells and points whose bound is ≥ d* (the best exact d so far, with slack). Entries of
/// the other sign are covered by the second pass, with s = −1, which is skipped when it cannot
/// help: for those entries d_i ≥ 2w·|q̂_i + q̂| ≥ 2w·q̂_w (both w ≥ 0).
/// (A template only because GradeLookup::Impl is private: the member function that instantiates
/// it may name it.)
template <class Impl>
class ExactSearch {
  using Node = typename Impl::Node;

 public:
  // `limit`: only entries closer than it are looked for (+∞: all).
  ExactSearch(const Impl& impl, const geometry::Pose& query, double limit) : impl_(impl), query_(query), limit_(limit) {}

  void run(const double* embedded) {
    embedded_ = embedded;
    double p = 0.0, r = 0.0;
    const auto& box = impl_.tree->root_bbox;
    for (int k = 0; k < kDim; ++k) {
      double d = 0.0;
      if (embedded[k] < box[k].low) d = box[k].low - embedded[k];
      if (embedded[k] > box[k].high) d = embedded[k] - box[k].high;
      cut_[k] = d * d;
      (k < 3 ? p : r) += cut_[k];
    }
    if (std::sqrt(p) + std::sqrt(r) < limit_) search(impl_.tree->root_node, p, r);
  }

  double limit() const { return limit_; }
  std::size_t index() const { return best_index_; }
  double distance() const { return best_distance_; }

 private:
  void leaf(const Node* node) {
    const double limit_squared = limit_ * limit_;
    for (std::size_t i = node->node_type.lr.left; i < node->node_type.lr.right; ++i) {
      const double* pt = impl_.leaf_points.data() + i * kDim;
      double dp2 = 0.0, dq2 = 0.0;
      for (int k = 0; k < 3; ++k) dp2 += (pt[k] - embedded_[k]) * (pt[k] - embedded_[k]);
      if (dp2 >= limit_squared) continue;
      for (int k = 3; k < kDim; ++k) dq2 += (pt[k] - embedded_[k]) * (pt[k] - embedded_[k]);
      if (dp2 + dq2 >= limit_squared) continue;  // √(a + b) ≤ √a + √b: cheap first tests
      if (std::sqrt(dp2) + std::sqrt(dq2) >= limit_) continue;
      const std::size_t entry = impl_.leaf_entries[i];
      const double d = geometry::se3_distance(query_, impl_.poses[entry], impl_.weight);
      if (d < best_distance_ || (d == best_distance_ && entry < best_index_)) {
        best_distance_ = d;
        best_index_ = entry;
        limit_ = d * (1.0 + kRadiusSlack) + std::numeric_limits<double>::min();
      }
    }
  }

  void search(const Node* node, double p, double r) {
    if (node->child1 == nullptr && node->child2 == nullptr) {
      leaf(node);
      return;
    }
    const int axis = node->node_type.sub.divfeat;
    const double value = embedded_[axis];
    const double below = value - node->node_type.sub.divlow;
    const double above = value - node->node_type.sub.divhigh;
    const Node* first;
    const Node* second;
    double cut;
    if (below + above < 0.0) {
      first = node->child1;
      second = node->child2;
      cut = above * above;
    } else {
      first = node->child2;
      second = node->child1;
      cut = below * below;
    }
    search(first, p, r);
    const double old = cut_[axis];
    double& part = axis < 3 ? p : r;
    part = std::max(0.0, part + cut - old);  // rounding must not leave a negative (√ of it is NaN)
    // √(P + R) ≤ √P + √R: the cheap test first.
    if (p + r < limit_ * limit_ && std::sqrt(p) + std::sqrt(r) < limit_) {
      cut_[axis] = cut;
      search(second, p, r);
      cut_[axis] = old;
    }
  }

  const Impl& impl_;
  const geometry::Pose& query_;
  const double* embedded_ = nullptr;
  double cut_[kDim] = {};
  std::size_t best_index_ = std::numeric_limits<std::size_t>::max();
  double best_distance_ = std::numeric_limits<double>::infinity();
  double limit_ = std::numeric_limits<double>::infinity();
};

geometry::Pose checked_query(const geometry::Pose& q, const char* where) {
  check_arg(q.position.allFinite(), where, "query position is not finite");
  const double n = q.orientation.norm();
  check_arg(q.orientation.allFinite() && n > 0.0, where, "query has a zero or non-finite quaternion");
  return {q.position, q.orientation / n};
}

}  // namespace

GradeLookup::GradeLookup(std::vector<geometry::Pose> poses, std::vector<double> quality, double rotation_weight)
    : impl_(std::make_unique<Impl>()) {
  constexpr const char* kWhere = "garrt::grasp::GradeLookup";
  check_arg(!poses.empty(), kWhere, "the map has no entries");
  check_arg(quality.size() == poses.size(), kWhere, "quality has ", quality.size(), " values for ", poses.size(),
            " poses");
  check_arg(poses.size() < static_cast<std::size_t>(std::numeric_limits<std::uint32_t>::max()), kWhere,
            "too many entries: ", poses.size());
  check_arg(std::isfinite(rotation_weight) && rotation_weight >= 0.0, kWhere, "rotation_weight must be finite and >= 0, got ",
            rotation_weight);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    check_arg(poses[i].position.allFinite(), kWhere, "entry ", i, " has a non-finite position");
    poses[i].orientation = checked_unit(poses[i].orientation, kWhere, "entry ", i);
    check_arg(quality[i] >= 0.0 && quality[i] <= 1.0, kWhere, "quality ", i, " is ", quality[i], ", not in [0, 1]");
  }
  impl_->poses = std::move(poses);
  impl_->quality = std::move(quality);
  impl_->weight = rotation_weight;
  impl_->build();
}

GradeLookup GradeLookup::from_table(const io::PoseTable& table, double rotation_weight) {
  check_arg(table.has_quality() || table.size() == 0, "garrt::grasp::GradeLookup::from_table",
            "the table has no quality column");
  return GradeLookup(table.poses, table.quality, rotation_weight);
}

GradeLookup::GradeLookup(const GradeLookup& other) : impl_(std::make_unique<Impl>()) {
  impl_->poses = other.impl_->poses;
  impl_->quality = other.impl_->quality;
  impl_->weight = other.impl_->weight;
  impl_->build();
}

GradeLookup& GradeLookup::operator=(const GradeLookup& other) {
  if (this != &other) *this = GradeLookup(other);
  return *this;
}

GradeLookup::GradeLookup(GradeLookup&& other) noexcept = default;
GradeLookup& GradeLookup::operator=(GradeLookup&& other) noexcept = default;
GradeLookup::~GradeLookup() = default;

namespace {

// The nearest entry closer than `limit` (index = size_t max when there is none): both sign passes.
template <class Impl>
GradeLookup::Match search_below(const Impl& impl, const geometry::Pose& query, double limit) {
  const geometry::Quaternion q = geometry::canonical(query.orientation);
  const double scale = 2.0 * impl.weight;
  double embedded[kDim] = {query.position[0], query.position[1], query.position[2],
                           scale * q[0],      scale * q[1],      scale * q[2],      scale * q[3]};
  ExactSearch<Impl> search(impl, query, limit);
  search.run(embedded);
  if (scale * q[0] < search.limit()) {
    for (int k = 3; k < kDim; ++k) embedded[k] = -embedded[k];
    search.run(embedded);
  }
  const bool found = search.index() < impl.poses.size();
  return {search.index(), search.distance(), found ? impl.quality[search.index()] : 0.0};
}

}  // namespace

GradeLookup::Match GradeLookup::nearest(const geometry::Pose& object_T_tcp) const {
  const geometry::Pose query = checked_query(object_T_tcp, "garrt::grasp::GradeLookup::nearest");
  const Match m = search_below(*impl_, query, std::numeric_limits<double>::infinity());
  GARRT_ASSERT(m.index < impl_->poses.size());
  return m;
}

std::optional<GradeLookup::Match> GradeLookup::nearest_within(const geometry::Pose& object_T_tcp, double radius) const {
  const geometry::Pose query = checked_query(object_T_tcp, "garrt::grasp::GradeLookup::nearest_within");
  check_arg(radius >= 0.0, "garrt::grasp::GradeLookup::nearest_within", "radius must be >= 0, got ", radius);
  // Entries just beyond the radius may be found (the slack); they are not within it.
  const Match m = search_below(*impl_, query, radius * (1.0 + kRadiusSlack) + std::numeric_limits<double>::min());
  if (m.index >= impl_->poses.size() || !(m.distance <= radius)) return std::nullopt;
  return m;
}

GradeLookup::Match GradeLookup::nearest_linear(const geometry::Pose& object_T_tcp) const {
  const geometry::Pose query = checked_query(object_T_tcp, "garrt::grasp::GradeLookup::nearest_linear");
  Match best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < impl_->poses.size(); ++i) {
    const double d = geometry::se3_distance(query, impl_->poses[i], impl_->weight);
    if (d < best.distance) {
      best.index = i;
      best.distance = d;
    }
  }
  best.quality = impl_->quality[best.index];
  return best;
}

std::size_t GradeLookup::size() const { return impl_->poses.size(); }
double GradeLookup::rotation_weight() const { return impl_->weight; }
const std::vector<geometry::Pose>& GradeLookup::poses() const { return impl_->poses; }
const std::vector<double>& GradeLookup::quality() const { return impl_->quality; }

}  // namespace garrt::grasp
