#include "garrt/grasp/grade_lookup.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"

namespace {

using garrt::geometry::Pose;
using garrt::geometry::Quaternion;
using garrt::grasp::GradeLookup;

Quaternion random_quaternion(garrt::stats::Engine& g) {
  Quaternion q;
  garrt::stats::standard_normals(g, q, 4);
  return q.normalized();
}

Pose random_pose(garrt::stats::Engine& g, double half_width) {
  Pose p;
  for (int k = 0; k < 3; ++k) p.position[k] = garrt::stats::uniform(g, -half_width, half_width);
  p.orientation = random_quaternion(g);
  return p;
}

/// A pose near `p`: position within ±`dp` per axis, rotated by up to about `angle` radians.
Pose perturbed(garrt::stats::Engine& g, const Pose& p, double dp, double angle) {
  Pose q = p;
  for (int k = 0; k < 3; ++k) q.position[k] += garrt::stats::uniform(g, -dp, dp);
  Eigen::Vector3d axis;
  garrt::stats::standard_normals(g, axis, 3);
  q.orientation = garrt::geometry::multiply(
      p.orientation, garrt::geometry::from_axis_angle(axis, garrt::stats::uniform(g, 0.0, angle)));
  return q;
}

struct Map {
  std::vector<Pose> poses;
  std::vector<double> quality;
};

Map random_map(std::size_t n, std::uint64_t seed, double half_width = 10.0) {
  auto g = garrt::stats::make_engine(seed);
  Map m;
  for (std::size_t i = 0; i < n; ++i) {
    m.poses.push_back(random_pose(g, half_width));
    m.quality.push_back(garrt::stats::uniform01(g));
  }
  return m;
}

/// The tree answer equals the linear scan's: same distance (to rounding) and, unless two entries
/// are at the same distance, the same index.
::testing::AssertionResult same_answer(const GradeLookup& lookup, const Pose& query) {
  const auto tree = lookup.nearest(query);
  const auto scan = lookup.nearest_linear(query);
  const double d_tree = garrt::geometry::se3_distance(query, lookup.poses()[tree.index], lookup.rotation_weight());
  if (tree.index == scan.index && tree.distance == scan.distance && tree.quality == scan.quality) {
    return ::testing::AssertionSuccess();
  }
  if (std::abs(d_tree - scan.distance) <= 1e-12 * (1.0 + scan.distance)) return ::testing::AssertionSuccess();  // a tie
  return ::testing::AssertionFailure() << "tree found entry " << tree.index << " at " << tree.distance
                                       << ", linear scan entry " << scan.index << " at " << scan.distance;
}

TEST(GradeLookup, EveryMapEntryFindsItself) {
  const Map m = random_map(3000, 11);
  const GradeLookup lookup(m.poses, m.quality);
  ASSERT_EQ(lookup.size(), 3000u);
  for (std::size_t i = 0; i < m.poses.size(); ++i) {
    const auto match = lookup.nearest(m.poses[i]);
    ASSERT_EQ(match.index, i);
    ASSERT_EQ(match.distance, 0.0);
    ASSERT_EQ(match.quality, m.quality[i]);
    // −q is the same orientation.
    Pose flipped = m.poses[i];
    flipped.orientation = -flipped.orientation;
    const auto match_flipped = lookup.nearest(flipped);
    ASSERT_EQ(match_flipped.index, i);
    ASSERT_EQ(match_flipped.distance, 0.0);
  }
}

TEST(GradeLookup, MatchesTheLinearScanOnRandomQueries) {
  const Map m = random_map(4000, 12);
  const GradeLookup lookup(m.poses, m.quality);
  auto g = garrt::stats::make_engine(99);
  for (int i = 0; i < 3000; ++i) {
    // Queries near entries (small and large perturbations) and anywhere, also outside the map's box.
    const Pose& base = m.poses[garrt::stats::uniform_index(g, m.poses.size())];
    ASSERT_TRUE(same_answer(lookup, perturbed(g, base, 0.3, 0.05))) << "query " << i;
    ASSERT_TRUE(same_answer(lookup, perturbed(g, base, 3.0, 1.0))) << "query " << i;
    ASSERT_TRUE(same_answer(lookup, random_pose(g, 15.0))) << "query " << i;
  }
}

// nearest_within(r) is nearest() when that lies within r, else nothing: radii around the typical
// nearest distances, queries near entries and far from them; an entry exactly at the radius counts.
TEST(GradeLookup, NearestWithinIsNearestUpToTheRadius) {
  const Map m = random_map(3000, 13);
  const GradeLookup lookup(m.poses, m.quality);
  auto g = garrt::stats::make_engine(98);
  int within = 0, beyond = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose& base = m.poses[garrt::stats::uniform_index(g, m.poses.size())];
    const Pose query = i % 2 ? perturbed(g, base, 1.0, 0.2) : random_pose(g, 15.0);
    const double radius = garrt::stats::uniform(g, 0.0, 4.0);
    const auto all = lookup.nearest(query);
    const auto near = lookup.nearest_within(query, radius);
    ASSERT_EQ(near.has_value(), all.distance <= radius) << "query " << i;
    if (near) {
      ASSERT_EQ(near->index, all.index);
      ASSERT_EQ(near->distance, all.distance);
      ASSERT_EQ(near->quality, all.quality);
    }
    ++(near ? within : beyond);
    const auto at = lookup.nearest_within(query, all.distance);
    ASSERT_TRUE(at.has_value());
    ASSERT_EQ(at->index, all.index);
  }
  EXPECT_GT(within, 300);
  EXPECT_GT(beyond, 300);
  EXPECT_FALSE(lookup.nearest_within(m.poses[0], std::numeric_limits<double>::infinity()) == std::nullopt);
  EXPECT_THROW(lookup.nearest_within(m.poses[0], -1.0), garrt::InvalidArgument);
  EXPECT_THROW(lookup.nearest_within(m.poses[0], std::nan("")), garrt::InvalidArgument);
}

TEST(GradeLookup, ExactForEveryRotationWeight) {
  const Map m = random_map(1500, 13);
  auto g = garrt::stats::make_engine(100);
  for (const double w : {0.0, 0.1, GradeLookup::kDefaultRotationWeight, 50.0, 1000.0}) {
    const GradeLookup lookup(m.poses, m.quality, w);
    EXPECT_EQ(lookup.rotation_weight(), w);
    for (int i = 0; i < 1000; ++i) {
      const Pose& base = m.poses[garrt::stats::uniform_index(g, m.poses.size())];
      ASSERT_TRUE(same_answer(lookup, perturbed(g, base, 2.0, 0.7))) << "w = " << w << ", query " << i;
    }
  }
}

TEST(GradeLookup, DistanceIsTheSe3Distance) {
  const Map m = random_map(500, 14);
  const GradeLookup lookup(m.poses, m.quality);
  auto g = garrt::stats::make_engine(101);
  for (int i = 0; i < 200; ++i) {
    const Pose q = random_pose(g, 10.0);
    const auto match = lookup.nearest(q);
    EXPECT_DOUBLE_EQ(match.distance,
                     garrt::geometry::se3_distance(q, m.poses[match.index], GradeLookup::kDefaultRotationWeight));
    EXPECT_EQ(match.quality, m.quality[match.index]);
  }
}

TEST(GradeLookup, RotationDecidesWhenPositionsAreEqual) {
  // Two entries at the same position, 20° and 90° about z from the query: the 20° one is nearer,
  // and a 1 cm offset is worth 10° at the default weight.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  std::vector<Pose> poses = {{Eigen::Vector3d(0, 0, 0), garrt::geometry::from_axis_angle(z, 90 * kDeg)},
                             {Eigen::Vector3d(0, 0, 0), garrt::geometry::from_axis_angle(z, 20 * kDeg)},
                             {Eigen::Vector3d(2.5, 0, 0), garrt::geometry::identity_quaternion()}};
  const GradeLookup lookup(poses, {0.1, 0.9, 0.5});
  const auto m = lookup.nearest(Pose{});
  EXPECT_EQ(m.index, 1u);
  EXPECT_NEAR(m.distance, 2.0, 1e-12);  // 20° ≡ 2 cm
  EXPECT_EQ(m.quality, 0.9);
  // From (2, 0, 0): 0.5 cm to entry 2 beats 2 cm + 20° (≡ 4 cm) to entry 1.
  const auto m2 = lookup.nearest(Pose{Eigen::Vector3d(2.0, 0, 0), garrt::geometry::identity_quaternion()});
  EXPECT_EQ(m2.index, 2u);
  EXPECT_NEAR(m2.distance, 0.5, 1e-12);
}

TEST(GradeLookup, TiesGoToTheLowestIndex) {
  Map m = random_map(300, 15);
  // Entry 250 duplicates entry 40, entry 260 duplicates 250.
  m.poses[250] = m.poses[40];
  m.poses[260] = m.poses[40];
  const GradeLookup lookup(m.poses, m.quality);
  EXPECT_EQ(lookup.nearest(m.poses[260]).index, 40u);
  EXPECT_EQ(lookup.nearest_linear(m.poses[260]).index, 40u);
  auto g = garrt::stats::make_engine(102);
  const Pose near = perturbed(g, m.poses[40], 0.01, 0.01);
  EXPECT_EQ(lookup.nearest(near).index, lookup.nearest_linear(near).index);
}

TEST(GradeLookup, NormalisesQuaternions) {
  Map m = random_map(200, 16);
  const Pose original = m.poses[7];
  m.poses[7].orientation *= 3.0;
  const GradeLookup lookup(m.poses, m.quality);
  EXPECT_NEAR(lookup.poses()[7].orientation.norm(), 1.0, 1e-15);
  Pose q = original;
  q.orientation *= 0.25;
  const auto match = lookup.nearest(q);
  EXPECT_EQ(match.index, 7u);
  EXPECT_NEAR(match.distance, 0.0, 1e-6);
}

TEST(GradeLookup, FromTableNeedsQuality) {
  garrt::io::PoseTable table;
  const Map m = random_map(50, 17);
  table.poses = m.poses;
  EXPECT_THROW(GradeLookup::from_table(table), garrt::InvalidArgument);
  table.quality = m.quality;
  const GradeLookup lookup = GradeLookup::from_table(table, 2.0);
  EXPECT_EQ(lookup.size(), 50u);
  EXPECT_EQ(lookup.rotation_weight(), 2.0);
  EXPECT_EQ(lookup.nearest(m.poses[33]).index, 33u);
}

TEST(GradeLookup, RejectsBadInput) {
  const Map m = random_map(10, 18);
  EXPECT_THROW(GradeLookup({}, {}), garrt::InvalidArgument);
  EXPECT_THROW(GradeLookup(m.poses, std::vector<double>(9, 0.5)), garrt::InvalidArgument);
  std::vector<double> bad_quality = m.quality;
  bad_quality[3] = 1.5;
  EXPECT_THROW(GradeLookup(m.poses, bad_quality), garrt::InvalidArgument);
  EXPECT_THROW(GradeLookup(m.poses, m.quality, -1.0), garrt::InvalidArgument);
  EXPECT_THROW(GradeLookup(m.poses, m.quality, std::nan("")), garrt::InvalidArgument);
  std::vector<Pose> bad_poses = m.poses;
  bad_poses[2].orientation.setZero();
  EXPECT_THROW(GradeLookup(bad_poses, m.quality), garrt::InvalidArgument);
  bad_poses = m.poses;
  bad_poses[4].position[1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(GradeLookup(bad_poses, m.quality), garrt::InvalidArgument);

  const GradeLookup lookup(m.poses, m.quality);
  Pose q;
  q.position[0] = std::nan("");
  EXPECT_THROW(lookup.nearest(q), garrt::InvalidArgument);
  q = Pose{};
  q.orientation.setZero();
  EXPECT_THROW(lookup.nearest(q), garrt::InvalidArgument);
}

TEST(GradeLookup, CopiesAndMovesAnswerTheSame) {
  const Map m = random_map(800, 19);
  const GradeLookup original(m.poses, m.quality);
  GradeLookup copy(original);
  GradeLookup assigned(random_map(5, 1).poses, std::vector<double>(5, 0.0));
  assigned = original;
  auto g = garrt::stats::make_engine(103);
  std::vector<Pose> queries;
  for (int i = 0; i < 300; ++i) queries.push_back(random_pose(g, 10.0));
  std::vector<std::size_t> expected;
  for (const Pose& q : queries) expected.push_back(original.nearest(q).index);
  GradeLookup moved(std::move(copy));
  for (std::size_t i = 0; i < queries.size(); ++i) {
    ASSERT_EQ(moved.nearest(queries[i]).index, expected[i]);
    ASSERT_EQ(assigned.nearest(queries[i]).index, expected[i]);
  }
}

TEST(GradeLookup, ConcurrentConstQueriesAgree) {
  const Map m = random_map(5000, 20);
  const GradeLookup lookup(m.poses, m.quality);
  auto g = garrt::stats::make_engine(104);
  std::vector<Pose> queries;
  for (int i = 0; i < 4000; ++i) queries.push_back(random_pose(g, 10.0));
  std::vector<std::size_t> expected;
  for (const Pose& q : queries) expected.push_back(lookup.nearest(q).index);
  std::vector<std::size_t> a(queries.size()), b(queries.size());
  std::thread ta([&] {
    for (std::size_t i = 0; i < queries.size(); ++i) a[i] = lookup.nearest(queries[i]).index;
  });
  std::thread tb([&] {
    for (std::size_t i = queries.size(); i-- > 0;) b[i] = lookup.nearest(queries[i]).index;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(a, expected);
  EXPECT_EQ(b, expected);
}

}  // namespace
