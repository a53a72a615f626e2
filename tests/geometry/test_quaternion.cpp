#include "garrt/geometry/quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using garrt::geometry::Quaternion;

TEST(Quaternion, NormalizedAndCanonical) {
  EXPECT_NEAR(garrt::geometry::normalized(Quaternion(1, 2, 3, 4)).norm(), 1.0, 1e-15);
  EXPECT_THROW(garrt::geometry::normalized(Quaternion::Zero()), garrt::InvalidArgument);
  EXPECT_THROW(garrt::geometry::normalized(Quaternion(NAN, 0, 0, 0)), garrt::InvalidArgument);
  EXPECT_EQ(garrt::geometry::canonical(Quaternion(-0.5, 0.5, 0.5, 0.5)), Quaternion(0.5, -0.5, -0.5, -0.5));
  EXPECT_EQ(garrt::geometry::canonical(Quaternion(0, -1, 0, 0)), Quaternion(0, 1, 0, 0));
  EXPECT_EQ(garrt::geometry::canonical(Quaternion(0, 0, -0.6, 0.8)), Quaternion(0, 0, 0.6, -0.8));
}

TEST(Quaternion, RotationAngleTreatsQAndMinusQAlike) {
  const Quaternion a = garrt::geometry::from_axis_angle(Eigen::Vector3d(0, 0, 1), 0.3);
  const Quaternion b = garrt::geometry::from_axis_angle(Eigen::Vector3d(0, 0, 1), 1.0);
  EXPECT_NEAR(garrt::geometry::rotation_angle(a, b), 0.7, 1e-15);
  EXPECT_NEAR(garrt::geometry::rotation_angle(a, -b), 0.7, 1e-15);
  EXPECT_NEAR(garrt::geometry::vector_angle(a, b), 0.35, 1e-15);
  EXPECT_NEAR(garrt::geometry::vector_angle(a, -b), M_PI - 0.35, 1e-15);
  // Accurate for tiny angles, where 2·acos|⟨q1,q2⟩| would lose all digits.
  const Quaternion c = garrt::geometry::from_axis_angle(Eigen::Vector3d(1, 1, 0), 1e-9);
  EXPECT_NEAR(garrt::geometry::rotation_angle(garrt::geometry::identity_quaternion(), c), 1e-9, 1e-22);
  // A rotation by π and its negative.
  const Quaternion d = garrt::geometry::from_axis_angle(Eigen::Vector3d(0, 1, 0), M_PI);
  EXPECT_NEAR(garrt::geometry::rotation_angle(garrt::geometry::identity_quaternion(), d), M_PI, 1e-15);
}

TEST(Quaternion, ProductMatchesEigenAndMatrices) {
  const Quaternion a = garrt::geometry::normalized(Quaternion(0.2, -0.4, 0.7, 0.1));
  const Quaternion b = garrt::geometry::normalized(Quaternion(-0.3, 0.5, 0.1, 0.9));
  const Quaternion ab = garrt::geometry::multiply(a, b);
  const Eigen::Quaterniond e = garrt::geometry::to_eigen(a) * garrt::geometry::to_eigen(b);
  EXPECT_LT((ab - garrt::geometry::from_eigen(e)).norm(), 1e-15);
  const Eigen::Matrix3d r = garrt::geometry::to_rotation_matrix(a) * garrt::geometry::to_rotation_matrix(b);
  EXPECT_LT((garrt::geometry::to_rotation_matrix(ab) - r).norm(), 1e-14);
  EXPECT_LT((garrt::geometry::from_rotation_matrix(r) - garrt::geometry::canonical(ab)).norm(), 1e-14);
  EXPECT_LT((garrt::geometry::multiply(a, garrt::geometry::conjugate(a)) - garrt::geometry::identity_quaternion()).norm(),
            1e-15);
}

TEST(Quaternion, RollPitchYawIsZYX) {
  const Quaternion q = garrt::geometry::from_rpy(0.0, 0.0, M_PI / 2);
  const Eigen::Vector3d x = garrt::geometry::to_rotation_matrix(q) * Eigen::Vector3d::UnitX();
  EXPECT_LT((x - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  const Quaternion r = garrt::geometry::from_rpy(0.1, 0.2, 0.3);
  const Eigen::Matrix3d m = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((garrt::geometry::to_rotation_matrix(r) - m).norm(), 1e-15);
}

TEST(Quaternion, SlerpEndsMiddleAndShorterArc) {
  using garrt::geometry::slerp;
  const Quaternion a = garrt::geometry::identity_quaternion();
  const Quaternion b = garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 1.2);
  EXPECT_LT((slerp(a, b, 0.0) - a).norm(), 1e-15);
  EXPECT_LT((slerp(a, b, 1.0) - b).norm(), 1e-15);
  const Quaternion half = garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 0.6);
  EXPECT_LT((slerp(a, b, 0.5) - half).norm(), 1e-15);
  EXPECT_LT((slerp(a, Quaternion(-b), 0.5) - half).norm(), 1e-15);  // -b is the same rotation
  // Equal inputs (angle below 1e-9): normalised linear interpolation, still unit length.
  EXPECT_NEAR(slerp(b, b, 0.3).norm(), 1.0, 1e-15);
  EXPECT_LT((slerp(b, b, 0.3) - b).norm(), 1e-15);
}

}  // namespace
