// grasp::generate_graspmap and friends: candidate geometry, determinism, thread independence,
// the pose-table form, summaries, option checks, and the shipped maps.

#include "garrt/constants.hpp"
#include "garrt/grasp/graspmap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "garrt/error.hpp"
#include "garrt/io/pose_csv.hpp"

namespace garrt::grasp {
namespace {

const GraspQuality& measure() {
  static const GraspQuality q(read_mug(GARRT_DATA_DIR "/objects/mug/mug.yaml"),
                              read_gripper(GARRT_DATA_DIR "/robots/up6/gripper.yaml"));
  return q;
}

GraspMapOptions small_options() {
  GraspMapOptions o;
  o.approaches = 120;
  o.rolls = 4;
  o.standoffs = {0.0, 0.01};
  o.body_heights = 2;
  o.handle_points = 2;
  o.rim_points = 2;
  o.seed = 3;
  return o;
}


TEST(GraspMap, CandidatesAreRotationsWithinTheElevationBand) {
  GraspMapOptions o = small_options();
  o.rim_points = 0;  // rim targets are exempt from the band (tested below)
  const auto poses = graspmap_candidates(measure().mug(), o);
  ASSERT_FALSE(poses.empty());
  for (const auto& t : poses) {
    EXPECT_TRUE((t.linear().transpose() * t.linear()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
    const double elevation = std::asin(-t.linear()(2, 2)) * 180.0 / kPi;
    EXPECT_GE(elevation, o.elevation_min_deg - 1e-9);
    EXPECT_LE(elevation, o.elevation_max_deg + 1e-9);
  }
  // Count: a multiple of rolls × standoffs.
  EXPECT_EQ(poses.size() % (o.rolls * o.standoffs.size()), 0u);
}

TEST(GraspMap, RimCandidatesComeFromAboveWithinTheirCone) {
  GraspMapOptions o = small_options();
  o.body_heights = 0;
  o.handle_points = 0;
  o.rim_points = 3;
  o.rim_approaches = 10;
  o.rim_cone_deg = 12.0;
  o.standoffs = {0.0};
  const auto poses = graspmap_candidates(measure().mug(), o);
  ASSERT_EQ(poses.size(), static_cast<std::size_t>(3 * 10 * o.rolls));
  const double h = measure().mug().dimensions().height;
  const double r = measure().mug().dimensions().outer_radius - 0.5 * measure().mug().dimensions().wall;
  for (const auto& t : poses) {
    EXPECT_NEAR(t.translation().z(), h, 1e-15);
    EXPECT_NEAR(t.translation().head<2>().norm(), r, 1e-15);
    EXPECT_GE(-t.linear()(2, 2), std::cos(12.0 * kPi / 180.0) - 1e-12);  // approach within 12° of straight down
  }
}

TEST(GraspMap, HandleCandidatesComeFromOutsideTheLoop) {
  GraspMapOptions o = small_options();
  o.body_heights = 0;
  o.handle_points = 1;  // the outermost point, arc normal +x
  o.rim_points = 0;
  o.handle_approaches = 40;
  o.handle_cone_deg = 30.0;
  o.rolls = 1;
  o.standoffs = {0.0};
  const auto poses = graspmap_candidates(measure().mug(), o);
  ASSERT_FALSE(poses.empty());
  for (const auto& t : poses) {
    EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.069, 0.0, 0.05), 1e-12));
    EXPECT_GE(-t.linear()(0, 2), std::cos(30.0 * kPi / 180.0) - 1e-12);  // approaching along −x
    // Roll 0 closes along the projection of ±y: across the tube.
    const Eigen::Vector3d a = t.linear().col(2);
    const Eigen::Vector3d y = (Eigen::Vector3d::UnitY() - a.y() * a).normalized();
    EXPECT_NEAR(std::abs(t.linear().col(1).dot(y)), 1.0, 1e-12);
  }
}

TEST(GraspMap, RollsSpanHalfATurnAndStandoffsBackOff) {
  GraspMapOptions o = small_options();
  o.body_heights = 1;
  o.handle_points = 0;
  o.rim_points = 0;
  o.rolls = 3;
  o.roll_span_deg = 180.0;
  o.standoffs = {0.0, 0.02};
  const auto poses = graspmap_candidates(measure().mug(), o);
  ASSERT_GE(poses.size(), 6u);
  const Eigen::Vector3d target(0.0, 0.0, 0.5 * measure().mug().dimensions().height);
  // First direction: rolls k = 0, 1, 2 each with standoffs 0 and 0.02.
  for (int k = 0; k < 3; ++k) {
    const auto& at = poses[2 * k];
    const auto& back = poses[2 * k + 1];
    EXPECT_TRUE(at.translation().isApprox(target, 1e-15));
    EXPECT_NEAR((back.translation() - (target - 0.02 * back.linear().col(2))).norm(), 0.0, 1e-15);
    EXPECT_TRUE(at.linear().col(2).isApprox(poses[0].linear().col(2), 1e-15));
    // Consecutive rolls differ by 60° about the approach axis.
    const double c = poses[0].linear().col(1).dot(at.linear().col(1));
    EXPECT_NEAR(std::acos(std::clamp(c, -1.0, 1.0)), k * kPi / 3.0, 1e-9);
  }
}

TEST(GraspMap, NarrowRollSpanIsCentredOnTheReferenceClosing) {
  GraspMapOptions o = small_options();
  o.body_heights = 1;
  o.handle_points = 0;
  o.rim_points = 0;
  o.rolls = 5;
  o.roll_span_deg = 40.0;
  o.standoffs = {0.0};
  const auto poses = graspmap_candidates(measure().mug(), o);
  ASSERT_EQ(poses.size() % 5, 0u);
  for (std::size_t d = 0; d < poses.size(); d += 5) {
    // The middle roll closes horizontally (z × a); the others are ±10°, ±20° from it.
    EXPECT_NEAR(poses[d + 2].linear()(2, 1), 0.0, 1e-12);
    for (int k = 0; k < 5; ++k) {
      const double c = poses[d + 2].linear().col(1).dot(poses[d + k].linear().col(1));
      EXPECT_NEAR(std::acos(std::clamp(c, -1.0, 1.0)), std::abs(k - 2) * 10.0 * kPi / 180.0, 1e-7);
    }
  }
}

TEST(GraspMap, SameSeedSameMapAndThreadCountDoesNotMatter) {
  GraspMapOptions o = small_options();
  const auto a = generate_graspmap(measure(), o);
  o.threads = 3;
  const auto b = generate_graspmap(measure(), o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].object_T_tcp.matrix() == b[i].object_T_tcp.matrix()) << i;
    ASSERT_EQ(a[i].grade.quality, b[i].grade.quality) << i;
    ASSERT_EQ(a[i].grade.type, b[i].grade.type) << i;
  }
  o.seed = 4;
  const auto c = generate_graspmap(measure(), o);
  bool differs = c.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = !(a[i].object_T_tcp.matrix() == c[i].object_T_tcp.matrix());
  EXPECT_TRUE(differs);
}

TEST(GraspMap, PoseTableIsInCentimetresWithQualityAndType) {
  const auto entries = generate_graspmap(measure(), small_options());
  const io::PoseTable table = to_pose_table(entries);
  ASSERT_EQ(table.size(), entries.size());
  ASSERT_EQ(table.extra_names, std::vector<std::string>{"type"});
  std::size_t good = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_TRUE(table.poses[i].position.isApprox(100.0 * entries[i].object_T_tcp.translation(), 1e-14));
    EXPECT_GE(table.poses[i].orientation[0], 0.0);
    EXPECT_TRUE(geometry::to_rotation_matrix(table.poses[i].orientation).isApprox(entries[i].object_T_tcp.linear(), 1e-12));
    EXPECT_EQ(table.quality[i], entries[i].grade.quality);
    const std::string& type = table.extra_values[i][0];
    if (table.quality[i] == 0.0) {
      EXPECT_EQ(type, "none");
    } else {
      EXPECT_EQ(type, to_string(entries[i].grade.type));
      EXPECT_NE(type, "none");
    }
    good += table.quality[i] >= 0.7;
  }
  EXPECT_GT(good, 0u);
  // Written and read back, the grades and types survive exactly.
  std::ostringstream os;
  io::write_pose_csv(os, table);
  const io::PoseTable back = io::parse_pose_csv(os.str(), "map.csv");
  EXPECT_EQ(back.quality, table.quality);
  EXPECT_EQ(back.extra_values, table.extra_values);
}

TEST(GraspMap, GradingCentimetrePosesMatchesTheMap) {
  const auto entries = generate_graspmap(measure(), small_options());
  const io::PoseTable table = to_pose_table(entries);
  const auto grades = grade_poses_cm(measure(), table.poses, 2);
  ASSERT_EQ(grades.size(), entries.size());
  for (std::size_t i = 0; i < grades.size(); ++i) {
    // The cm round trip and the quaternion change the pose in the last bits only.
    EXPECT_NEAR(grades[i].quality, entries[i].grade.quality, 1e-6) << i;
  }
}

TEST(GraspMap, SummaryCountsEveryRowOnce) {
  const auto entries = generate_graspmap(measure(), small_options());
  std::vector<GraspGrade> grades;
  for (const auto& e : entries) grades.push_back(e.grade);
  const auto s = summarise_graspmap(grades, 0.7, 5);
  ASSERT_EQ(s.size(), 4u);
  std::size_t total = 0;
  for (const auto& t : s) {
    total += t.count;
    std::size_t h = 0;
    for (auto c : t.histogram) h += c;
    EXPECT_EQ(h, t.count);
    EXPECT_LE(t.good, t.count);
  }
  EXPECT_EQ(total, grades.size());
  EXPECT_EQ(s[0].type, GraspType::kNone);
  EXPECT_EQ(s[0].good, 0u);
  EXPECT_EQ(s[0].mean_quality, 0.0);
  EXPECT_GT(s[0].count, 0u);
}

TEST(GraspMap, RejectsBadOptions) {
  auto bad = [](auto&& edit) {
    GraspMapOptions o = small_options();
    edit(o);
    return o;
  };
  const Mug& mug = measure().mug();
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.approaches = 0; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.rolls = 0; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.rim_approaches = 0; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.roll_span_deg = 0.0; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.standoffs = {std::nan("")}; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.standoffs.clear(); })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.elevation_min_deg = 50; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) { o.elevation_max_deg = 91; })), InvalidArgument);
  EXPECT_THROW(graspmap_candidates(mug, bad([](GraspMapOptions& o) {
                 o.body_heights = 0;
                 o.handle_points = 0;
                 o.rim_points = 0;
               })),
               InvalidArgument);
  EXPECT_THROW(generate_graspmap(measure(), bad([](GraspMapOptions& o) { o.threads = 0; })), InvalidArgument);
}

TEST(GraspMap, JitteredPosesScatterAroundTheirCanonicalPose) {
  const geometry::Pose a{Eigen::Vector3d(1, 2, 3), geometry::identity_quaternion()};
  const geometry::Pose b{Eigen::Vector3d(-4, 0, 9), geometry::from_rotation_matrix(
                                                        Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix())};
  JitterOptions o;
  o.per_pose = 4000;
  o.position_sigma = 0.5;
  o.angle_sigma_deg = 4.0;
  o.seed = 7;
  const auto poses = jittered_poses({a, b}, o);
  ASSERT_EQ(poses.size(), 8000u);
  for (std::size_t k = 0; k < 2; ++k) {
    const geometry::Pose& c = k == 0 ? a : b;
    // The canonical pose itself comes first, unchanged (w >= 0).
    EXPECT_EQ(poses[k * o.per_pose].position, c.position);
    EXPECT_LT(geometry::rotation_angle(poses[k * o.per_pose].orientation, c.orientation), 1e-12);
    // Position offsets ~ N(0, 0.25 I): mean within 5 standard errors, variance within 5 of its own.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double sq = 0.0, angle_sq = 0.0;
    const double n = static_cast<double>(o.per_pose - 1);
    for (std::size_t i = 1; i < o.per_pose; ++i) {
      const geometry::Pose& p = poses[k * o.per_pose + i];
      EXPECT_GE(p.orientation[0], 0.0);
      const Eigen::Vector3d d = p.position - c.position;
      sum += d;
      sq += d.squaredNorm();
      const double t = geometry::rotation_angle(p.orientation, c.orientation);
      angle_sq += t * t;
    }
    EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 5.0 * 0.5 / std::sqrt(n));
    // E|d|² = 3σ² = 0.75, sd of |d|² = σ²·sqrt(6) per draw.
    EXPECT_NEAR(sq / n, 0.75, 5.0 * 0.25 * std::sqrt(6.0 / n));
    // The rotation angle is |σ_r n₂|: E θ² = 3σ_r², sd of θ² = σ_r²·sqrt(6).
    const double s2 = std::pow(4.0 * kPi / 180.0, 2);
    EXPECT_NEAR(angle_sq / n, 3.0 * s2, 5.0 * s2 * std::sqrt(6.0 / n));
  }
  // Pose k's copies come from stream k: they do not depend on the poses after it.
  const auto alone = jittered_poses({a}, o);
  for (std::size_t i = 0; i < o.per_pose; ++i) EXPECT_EQ(alone[i].position, poses[i].position);
  o.per_pose = 0;
  EXPECT_THROW(jittered_poses({a}, o), InvalidArgument);
  o.per_pose = 2;
  o.position_sigma = -1.0;
  EXPECT_THROW(jittered_poses({a}, o), InvalidArgument);
}

TEST(GraspMap, JitteredTableCarriesColumnsAndSetGradesAddsTheType) {
  io::PoseTable canonical;
  canonical.poses = {{Eigen::Vector3d(6.9, 0, 5), geometry::from_rotation_matrix(
                                                     Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix())},
                     {Eigen::Vector3d(-30, 0, 5), geometry::identity_quaternion()}};
  canonical.extra_names = {"name", "type"};
  canonical.extra_values = {{"handle", "stale"}, {"far", "stale"}};
  JitterOptions o;
  o.per_pose = 3;
  io::PoseTable t = jittered_table(canonical, o);
  ASSERT_EQ(t.size(), 6u);
  ASSERT_EQ(t.extra_names, (std::vector<std::string>{"name"}));
  EXPECT_EQ(t.extra_values[2][0], "handle");
  EXPECT_EQ(t.extra_values[3][0], "far");
  set_grades(t, grade_poses_cm(measure(), t.poses));
  ASSERT_EQ(t.extra_names, (std::vector<std::string>{"name", "type"}));
  ASSERT_TRUE(t.has_quality());
  EXPECT_GE(t.quality[0], 0.7);  // the canonical handle grasp itself
  EXPECT_EQ(t.extra_values[0][1], "handle");
  for (std::size_t i = 3; i < 6; ++i) {
    EXPECT_EQ(t.quality[i], 0.0);
    EXPECT_EQ(t.extra_values[i][1], "none");
  }
  EXPECT_THROW(set_grades(t, {}), InvalidArgument);
}

io::PoseTable regenerate(const char* canonical, std::size_t per_pose) {
  // data/objects/mug/make_graspmaps.sh: --around <canonical> --per-pose N --jitter 0.3,3 --seed 1.
  JitterOptions o;
  o.per_pose = per_pose;
  o.position_sigma = 0.3;
  o.angle_sigma_deg = 3.0;
  o.seed = 1;
  io::PoseTable t = jittered_table(io::read_pose_csv(std::string(GARRT_DATA_DIR "/objects/mug/") + canonical), o);
  set_grades(t, grade_poses_cm(measure(), t.poses, 2));
  return t;
}

void expect_same_map(const io::PoseTable& table, const io::PoseTable& again) {
  ASSERT_EQ(again.size(), table.size());
  ASSERT_EQ(again.extra_names, table.extra_names);
  for (std::size_t i = 0; i < table.size(); ++i) {
    // Bit-identical with the same compiler and flags; the tolerances allow another libm or FMA.
    ASSERT_LT((again.poses[i].position - table.poses[i].position).norm(), 1e-12) << "row " << i;
    ASSERT_LT((again.poses[i].orientation - table.poses[i].orientation).norm(), 1e-12) << "row " << i;
    ASSERT_NEAR(again.quality[i], table.quality[i], 1e-9) << "row " << i;
    if (table.quality[i] > 1e-9) {
      ASSERT_EQ(again.extra_values[i], table.extra_values[i]) << "row " << i;
    }
  }
}

TEST(GraspMap, ShippedStandardMapIsReproducibleAndHasEveryType) {
  const io::PoseTable table = io::read_pose_csv(GARRT_DATA_DIR "/objects/mug/graspmap.csv");
  ASSERT_TRUE(table.has_quality());
  const auto type_column = table.extra_index("type");
  ASSERT_TRUE(type_column.has_value());
  std::map<std::string, std::size_t> good;
  std::size_t positive = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    positive += table.quality[i] > 0.0;
    if (table.quality[i] >= 0.7) ++good[table.extra_values[i][*type_column]];
  }
  EXPECT_GE(positive, 1500u);
  for (const char* type : {"handle", "body", "rim"}) EXPECT_GE(good[type], 50u) << type;
  expect_same_map(table, regenerate("canonical_grasps.csv", 300));
}

TEST(GraspMap, ShippedRichMapIsReproducibleAndReachesStraightFromAbove) {
  const io::PoseTable table = io::read_pose_csv(GARRT_DATA_DIR "/objects/mug/graspmap_rich.csv");
  ASSERT_TRUE(table.has_quality());
  std::size_t from_above = 0, good = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const Eigen::Matrix3d r = geometry::to_rotation_matrix(table.poses[i].orientation);
    if (table.quality[i] >= 0.7) {
      ++good;
      from_above += -r(2, 2) > std::cos(15.0 * kPi / 180.0);  // approach within 15° of straight down
    }
  }
  EXPECT_GE(good, 3000u);
  EXPECT_GE(from_above, 500u);
  expect_same_map(table, regenerate("canonical_grasps_rich.csv", 300));
}

}  // namespace
}  // namespace garrt::grasp
