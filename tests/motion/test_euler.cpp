#include "garrt/motion/euler.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/random.hpp"

namespace {

using garrt::geometry::Quaternion;
using garrt::motion::az_el_ro_from_quaternion;
using garrt::motion::quaternion_from_az_el_ro;

constexpr double kDeg = 3.141592653589793 / 180.0;

TEST(Euler, SingleAnglesRotateAboutTheDocumentedAxes) {
  // Azimuth about Z: the sensor's X axis turns toward +Y.
  Eigen::Matrix3d r = garrt::geometry::to_rotation_matrix(quaternion_from_az_el_ro(90.0, 0.0, 0.0));
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  // Elevation about Y: X turns toward −Z (nose up when Z points down, as in the Polhemus frame).
  r = garrt::geometry::to_rotation_matrix(quaternion_from_az_el_ro(0.0, 90.0, 0.0));
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  // Roll about X: Y turns toward +Z.
  r = garrt::geometry::to_rotation_matrix(quaternion_from_az_el_ro(0.0, 0.0, 90.0));
  EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
}

TEST(Euler, MatchesThePolhemusAttitudeMatrix) {
  const double az = 30.0 * kDeg, el = -20.0 * kDeg, ro = 110.0 * kDeg;
  const double ca = std::cos(az), sa = std::sin(az), ce = std::cos(el), se = std::sin(el), cr = std::cos(ro),
               sr = std::sin(ro);
  Eigen::Matrix3d want;
  want << ca * ce, ca * se * sr - sa * cr, ca * se * cr + sa * sr,  //
      sa * ce, sa * se * sr + ca * cr, sa * se * cr - ca * sr,     //
      -se, ce * sr, ce * cr;
  const Eigen::Matrix3d got = garrt::geometry::to_rotation_matrix(quaternion_from_az_el_ro(30.0, -20.0, 110.0));
  EXPECT_TRUE(got.isApprox(want, 1e-14)) << got << "\n" << want;
  // Same as URDF rpy with roll = ro, pitch = el, yaw = az.
  const Quaternion rpy = garrt::geometry::from_rpy(ro, el, az);
  EXPECT_LT(garrt::geometry::rotation_angle(rpy, quaternion_from_az_el_ro(30.0, -20.0, 110.0)), 1e-12);
}

TEST(Euler, RoundTripsRandomOrientations) {
  auto g = garrt::stats::make_engine(11);
  for (int i = 0; i < 2000; ++i) {
    Quaternion q(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g), garrt::stats::standard_normal(g),
                 garrt::stats::standard_normal(g));
    q.normalize();
    const auto e = az_el_ro_from_quaternion(q);
    EXPECT_LE(std::fabs(e.az), 180.0);
    EXPECT_LE(std::fabs(e.el), 90.0);
    EXPECT_LE(std::fabs(e.ro), 180.0);
    EXPECT_LT(garrt::geometry::rotation_angle(quaternion_from_az_el_ro(e.az, e.el, e.ro), q), 1e-10) << i;
    // q and −q are the same orientation.
    const auto f = az_el_ro_from_quaternion(-q);
    EXPECT_NEAR(f.az, e.az, 1e-9);
    EXPECT_NEAR(f.el, e.el, 1e-9);
    EXPECT_NEAR(f.ro, e.ro, 1e-9);
  }
}

TEST(Euler, GimbalLockKeepsTheRotation) {
  for (double el : {90.0, -90.0}) {
    const Quaternion q = quaternion_from_az_el_ro(40.0, el, 25.0);
    const auto e = az_el_ro_from_quaternion(q);
    EXPECT_NEAR(e.el, el, 1e-6);
    EXPECT_EQ(e.ro, 0.0);
    EXPECT_LT(garrt::geometry::rotation_angle(quaternion_from_az_el_ro(e.az, e.el, e.ro), q), 1e-6);
  }
}

}  // namespace
