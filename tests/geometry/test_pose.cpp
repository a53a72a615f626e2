#include "garrt/geometry/pose.hpp"

#include <gtest/gtest.h>

namespace {

using garrt::geometry::Pose;

Pose some_pose() {
  return {Eigen::Vector3d(0.9, 0.1, 0.8), garrt::geometry::from_rpy(0.1, -0.4, 1.2)};
}

TEST(Pose, CompositionAndInverse) {
  const Pose world_T_object = some_pose();
  const Pose object_T_wrist{Eigen::Vector3d(0.0, -0.05, 0.1), garrt::geometry::from_rpy(M_PI / 2, 0, 0)};
  const Pose world_T_wrist = world_T_object * object_T_wrist;
  const Eigen::Vector3d p(0.01, 0.02, 0.03);
  EXPECT_LT((world_T_wrist * p - world_T_object * (object_T_wrist * p)).norm(), 1e-15);
  const Pose back = world_T_object.inverse() * world_T_wrist;
  EXPECT_LT((back.position - object_T_wrist.position).norm(), 1e-15);
  EXPECT_LT(garrt::geometry::rotation_angle(back.orientation, object_T_wrist.orientation), 1e-7);
  const Pose id = world_T_object * world_T_object.inverse();
  EXPECT_LT(id.position.norm(), 1e-15);
}

TEST(Pose, IsometryRoundTrip) {
  const Pose a = some_pose();
  const Pose b = Pose::from_isometry(a.to_isometry());
  EXPECT_LT((a.position - b.position).norm(), 1e-15);
  EXPECT_LT(garrt::geometry::rotation_angle(a.orientation, b.orientation), 1e-7);
}

TEST(Pose, Se3Distance) {
  const Pose a = some_pose();
  Pose b = a;
  b.position += Eigen::Vector3d(0.03, 0.04, 0.0);
  b.orientation = -garrt::geometry::multiply(a.orientation, garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 0.2));
  EXPECT_NEAR(garrt::geometry::se3_distance(a, b, 0.5), 0.05 + 0.1, 1e-12);
}

}  // namespace
