// grasp::GraspQuality: the mug's SDF, hand-built grasps with known outcomes, the measure's
// invariants (range, reasons, mirror symmetry, friction monotonicity) and option checks.

#include "garrt/grasp/grasp_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::grasp {
namespace {

const Mug& bundled_mug() {
  static const Mug mug = read_mug(GARRT_DATA_DIR "/objects/mug/mug.yaml");
  return mug;
}
const Gripper& bundled_gripper() {
  static const Gripper gripper = read_gripper(GARRT_DATA_DIR "/robots/up6/gripper.yaml");
  return gripper;
}
const GraspQuality& measure() {
  static const GraspQuality q(bundled_mug(), bundled_gripper());
  return q;
}

/// TCP pose at `p` with approach `a` (TCP +z) and closing direction `y` (TCP ±y).
Eigen::Isometry3d tcp_pose(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& y) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = a.normalized();
  const Eigen::Vector3d yy = (y - y.dot(z) * z).normalized();
  t.linear().col(0) = yy.cross(z);
  t.linear().col(1) = yy;
  t.linear().col(2) = z;
  t.translation() = p;
  return t;
}

/// A random pose near one of four designed grasps (body from the side, body from above, handle,
/// rim), perturbed by up to ±15 mm and a rotation of up to ~30°, or (one in four) anywhere near
/// the mug with any orientation: a mix of successes and every kind of failure.
Eigen::Isometry3d random_pose(stats::Engine& g) {
  static const Eigen::Isometry3d designed[4] = {
      tcp_pose({0.0, 0.0, 0.0475}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()),
      tcp_pose({0.0, 0.0, 0.11}, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()),
      tcp_pose({0.069, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()),
      tcp_pose({-0.039, 0.0, 0.095}, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX())};
  const std::uint64_t pick = stats::uniform_index(g, 5);
  Eigen::Vector4d q;
  for (int k = 0; k < 4; ++k) q[k] = stats::standard_normal(g);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (pick == 4) {
    q.normalize();
    t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    t.translation() = Eigen::Vector3d(stats::uniform(g, -0.12, 0.15), stats::uniform(g, -0.12, 0.12), stats::uniform(g, -0.05, 0.17));
    return t;
  }
  const Eigen::Vector3d axis(q[1], q[2], q[3]);
  const double angle = stats::uniform(g, 0.0, 0.5);
  t = designed[pick];
  t.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix() * t.linear();
  for (int k = 0; k < 3; ++k) t.translation()[k] += stats::uniform(g, -0.015, 0.015);
  return t;
}

TEST(GraspQuality, SignedDistanceAtKnownPoints) {
  const GraspQuality& m = measure();
  EXPECT_NEAR(m.signed_distance({-0.041, 0.0, 0.05}), 0.0, 1e-15);        // outer wall, away from the handle
  EXPECT_NEAR(m.signed_distance({-0.050, 0.0, 0.05}), 0.009, 1e-15);      // 9 mm outside it
  EXPECT_NEAR(m.signed_distance({0.0, 0.0, 0.05}), -0.0 + 0.037, 1e-15);  // cavity centre: 37 mm to the inner wall
  EXPECT_NEAR(m.signed_distance({0.0, 0.0, 0.2}), std::hypot(0.037, 0.105), 1e-15);  // above: to the rim's inner edge
  EXPECT_NEAR(m.signed_distance({0.0, 0.0, -0.01}), 0.01, 1e-15);         // below the bottom
  EXPECT_NEAR(m.signed_distance({-0.039, 0.0, 0.05}), -0.002, 1e-15);     // mid-wall
  EXPECT_NEAR(m.signed_distance({0.074, 0.0, 0.05}), 0.0, 1e-15);         // outermost handle point
  EXPECT_NEAR(m.signed_distance({0.080, 0.0, 0.05}), 0.006, 1e-15);
  EXPECT_NEAR(m.signed_distance({0.069, 0.0, 0.05}), -0.005, 1e-15);      // handle centre line
  EXPECT_NEAR(m.signed_distance({0.069, 0.02, 0.05}), 0.015, 1e-15);      // beside the handle
}

TEST(GraspQuality, SignedDistanceAgreesWithMugContains) {
  const GraspQuality& m = measure();
  stats::Engine g = stats::make_engine(11);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(stats::uniform(g, -0.05, 0.08), stats::uniform(g, -0.05, 0.05), stats::uniform(g, -0.01, 0.1));
    const double d = m.signed_distance(p);
    if (std::abs(d) < 1e-9) continue;  // on the boundary
    EXPECT_EQ(d < 0.0, bundled_mug().contains(p)) << p.transpose() << " d=" << d;
    inside += d < 0.0;
  }
  EXPECT_GT(inside, 1000);  // the sample did reach the material
}

TEST(GraspQuality, NormalsPointOutOfTheMaterial) {
  const GraspQuality& m = measure();
  EXPECT_TRUE(m.normal({-0.0415, 0.0, 0.05}).isApprox(-Eigen::Vector3d::UnitX(), 1e-6));
  EXPECT_TRUE(m.normal({-0.0365, 0.0, 0.05}).isApprox(Eigen::Vector3d::UnitX(), 1e-6));   // inner wall, towards the axis
  EXPECT_TRUE(m.normal({0.069, 0.0055, 0.05}).isApprox(Eigen::Vector3d::UnitY(), 1e-6));  // side of the handle tube
  EXPECT_TRUE(m.normal({0.0, 0.0, -0.001}).isApprox(-Eigen::Vector3d::UnitZ(), 1e-6));
}

TEST(GraspQuality, CentredSideGraspOfTheBodyGradesHigh) {
  // TCP on the axis at mid-height, approaching horizontally from the side opposite the handle,
  // the jaws closing horizontally across the body.
  const GraspGrade g = measure().grade(tcp_pose({0.0, 0.0, 0.0475}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  EXPECT_GE(g.quality, 0.9) << g.reason;
  EXPECT_EQ(g.type, GraspType::kBody);
  EXPECT_TRUE(g.reason.empty());
  EXPECT_NEAR(g.closed_opening, 0.082, 1e-5);
  // The contact point is the mean of the patch (hits within patch_tolerance of the first one).
  EXPECT_NEAR(g.contact_left.y(), 0.041, measure().options().patch_tolerance);
  EXPECT_NEAR(g.contact_right.y(), -0.041, measure().options().patch_tolerance);
  EXPECT_NEAR(g.contact_left.z(), 0.0475, 1e-9);
  EXPECT_NEAR(g.contact_left.x(), 0.0, 1e-9);
  EXPECT_TRUE(g.normal_left.isApprox(Eigen::Vector3d::UnitY(), 1e-6));
  EXPECT_TRUE(g.normal_right.isApprox(-Eigen::Vector3d::UnitY(), 1e-6));
  EXPECT_NEAR(g.antipodal, 1.0, 1e-6);
}

TEST(GraspQuality, CentredHandleGraspGradesAtLeast07) {
  const GraspGrade g = measure().grade(tcp_pose({0.069, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  EXPECT_GE(g.quality, 0.7) << g.reason;
  EXPECT_EQ(g.type, GraspType::kHandle);
  EXPECT_NEAR(g.closed_opening, 0.010, 2e-4);
  EXPECT_NEAR(std::abs(g.contact_left.y()), 0.005, measure().options().patch_tolerance);
  // The tube curves within the pad, so the pressure-weighted normal leans slightly along x.
  EXPECT_LT(std::acos(g.normal_left.dot(Eigen::Vector3d::UnitY())), 2.0 * 3.14159265358979 / 180.0);
}

TEST(GraspQuality, RimGraspFromAbovePinchesTheWall) {
  // Above the rim opposite the handle, approaching straight down, closing radially (along x):
  // one jaw inside the cup, one outside.
  const GraspGrade g = measure().grade(tcp_pose({-0.039, 0.0, 0.095}, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
  EXPECT_GT(g.quality, 0.7) << g.reason;
  EXPECT_EQ(g.type, GraspType::kRim);
  EXPECT_GT(g.closed_opening, 0.004 - 1e-6);
  EXPECT_LT(g.closed_opening, 0.006);
}

TEST(GraspQuality, PosesInsideTheMugGradeZero) {
  // The palm centre (105 mm behind the TCP) in the cavity, in the wall, in the bottom.
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Vector3d(-0.039, 0.0, 0.05), Eigen::Vector3d(0.0, 0.0, 0.003)}) {
    for (const Eigen::Vector3d& a : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 1, 1).normalized()}) {
      const GraspGrade g = measure().grade(tcp_pose(c + 0.105 * a, a, a.unitOrthogonal()));
      EXPECT_EQ(g.quality, 0.0) << c.transpose();
      EXPECT_EQ(g.type, GraspType::kNone);
      EXPECT_NE(g.reason.find("collides"), std::string::npos) << g.reason;
    }
  }
  // The fingers through the wall: TCP at the cavity centre, jaws closing along the axis direction
  // x while approaching along y (the fingers cut the wall at x = ±50 mm... beyond R: they cut the
  // handle on +x).
  const GraspGrade g = measure().grade(tcp_pose({0.0, 0.0, 0.05}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()));
  EXPECT_EQ(g.quality, 0.0);
  EXPECT_NE(g.reason.find("collides"), std::string::npos) << g.reason;
}

TEST(GraspQuality, JawsThatMissGradeZero) {
  // 30 cm away along the approach axis: nothing under either pad.
  const GraspGrade far = measure().grade(tcp_pose({-0.30, 0.0, 0.05}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  EXPECT_EQ(far.quality, 0.0);
  EXPECT_NE(far.reason.find("miss"), std::string::npos) << far.reason;
  // Off to the side of the handle: the left pad's sweep (to the TCP's y = 0) crosses the tube,
  // the right one's does not.
  const GraspGrade beside = measure().grade(tcp_pose({0.069, -0.02, 0.05}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  EXPECT_EQ(beside.quality, 0.0);
  EXPECT_EQ(beside.reason, "a jaw misses the mug");
}

TEST(GraspQuality, RollingTheJawsOffTheSurfaceNormalCostsFriction) {
  // The centred side grasp with its closing line rolled by β about the approach axis: the contact
  // normals stay horizontal, so α = β at both contacts and antipodal = 1 − tan β / μ.
  double previous = 2.0;
  for (double deg : {0.0, 4.0, 8.0, 12.0, 16.0}) {
    const double b = deg * 3.14159265358979323846 / 180.0;
    const GraspGrade g = measure().grade(
        tcp_pose({0.0, 0.0, 0.0475}, Eigen::Vector3d::UnitX(), Eigen::Vector3d(0.0, std::cos(b), std::sin(b))));
    ASSERT_GT(g.quality, 0.0) << deg << ": " << g.reason;
    EXPECT_NEAR(g.antipodal, 1.0 - std::tan(b) / 0.5, 0.03) << deg;
    EXPECT_LT(g.quality, previous);
    previous = g.quality;
  }
  // Closing along z across the handle: the pads meet the arc's curved top and bottom near the
  // fingertips, with normals far from the closing line.
  const GraspGrade h = measure().grade(tcp_pose({0.069, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(h.type, GraspType::kHandle);
  EXPECT_LT(h.quality, 0.3);
  EXPECT_GT(h.closed_opening, 0.03);
}

TEST(GraspQuality, GradesLieInUnitIntervalAndZeroHasAReason) {
  stats::Engine g = stats::make_engine(5);
  int positive = 0, zero = 0;
  for (int i = 0; i < 4000; ++i) {
    const GraspGrade gr = measure().grade(random_pose(g));
    ASSERT_GE(gr.quality, 0.0);
    ASSERT_LE(gr.quality, 1.0);
    EXPECT_EQ(gr.quality == 0.0, !gr.reason.empty()) << gr.reason;
    EXPECT_EQ(gr.quality == 0.0, gr.type == GraspType::kNone);
    if (gr.quality > 0.0) {
      ++positive;
      EXPECT_NEAR(gr.quality, gr.antipodal * gr.centring, 1e-15);
      EXPECT_GE(gr.closed_opening, 0.0);
      EXPECT_LE(gr.closed_opening, measure().opening());
      EXPECT_NEAR(gr.normal_left.norm(), 1.0, 1e-12);
    } else {
      ++zero;
    }
  }
  EXPECT_GT(positive, 20);
  EXPECT_GT(zero, 20);
}

TEST(GraspQuality, GradesRespectTheMugsMirrorSymmetry) {
  const Eigen::Matrix3d s = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  stats::Engine g = stats::make_engine(7);
  int positive = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Isometry3d t = random_pose(g);
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.linear() = s * t.linear() * s;
    m.translation() = s * t.translation();
    const GraspGrade a = measure().grade(t), b = measure().grade(m);
    ASSERT_NEAR(a.quality, b.quality, 1e-9) << "pose " << i << ": " << a.reason << " / " << b.reason;
    EXPECT_EQ(a.type, b.type);
    if (a.quality > 0.0) {
      ++positive;
      EXPECT_NEAR(a.closed_opening, b.closed_opening, 1e-9);
      EXPECT_TRUE((s * a.contact_left - b.contact_right).norm() < 1e-9);
    }
  }
  EXPECT_GT(positive, 20);
  // And the hand-built ones: the handle grasp mirrored is itself with the jaws swapped.
  const Eigen::Isometry3d h = tcp_pose({0.069, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d hm = tcp_pose({0.069, 0.0, 0.05}, -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY());
  EXPECT_NEAR(measure().quality(h), measure().quality(hm), 1e-9);
}

TEST(GraspQuality, MoreFrictionNeverLowersAGrade) {
  QualityOptions o;
  o.friction = 1.0;
  const GraspQuality grippy(bundled_mug(), bundled_gripper(), o);
  stats::Engine g = stats::make_engine(9);
  int raised = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Isometry3d t = random_pose(g);
    const double a = measure().quality(t), b = grippy.quality(t);
    EXPECT_GE(b, a - 1e-15);
    raised += b > a + 1e-6;
  }
  EXPECT_GT(raised, 5);
}

TEST(GraspQuality, RejectsBadOptionsAndPoses) {
  auto make = [](auto&& edit) {
    QualityOptions o;
    edit(o);
    return GraspQuality(bundled_mug(), bundled_gripper(), o);
  };
  EXPECT_THROW(make([](QualityOptions& o) { o.friction = 0.0; }), InvalidArgument);
  EXPECT_THROW(make([](QualityOptions& o) { o.friction = std::nan(""); }), InvalidArgument);
  EXPECT_THROW(make([](QualityOptions& o) { o.pre_grasp_opening = 0.2; }), InvalidArgument);
  EXPECT_THROW(make([](QualityOptions& o) { o.centring_width = -1.0; }), InvalidArgument);
  EXPECT_THROW(make([](QualityOptions& o) { o.pad_margin = 0.011; }), InvalidArgument);
  EXPECT_THROW(make([](QualityOptions& o) { o.ray_spacing = 0.0; }), InvalidArgument);
  EXPECT_NO_THROW(make([](QualityOptions& o) { o.pre_grasp_opening = 0.09; }));
  EXPECT_DOUBLE_EQ(measure().opening(), 0.1);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(measure().grade(bad), InvalidArgument);
}

TEST(GraspQuality, TypeNamesRoundTrip) {
  for (GraspType t : {GraspType::kNone, GraspType::kHandle, GraspType::kBody, GraspType::kRim}) {
    EXPECT_EQ(grasp_type_from_string(to_string(t)), t);
  }
  EXPECT_EQ(to_string(GraspType::kRim), "rim");
  EXPECT_THROW(grasp_type_from_string("cup"), InvalidArgument);
}

}  // namespace
}  // namespace garrt::grasp
