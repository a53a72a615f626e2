#pragma once
/// @file
/// Rigid poses: a position and a unit quaternion [w, x, y, z]. Names carry frames,
/// `world_T_wrist = world_T_object * object_T_wrist`.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "garrt/geometry/quaternion.hpp"

namespace garrt::geometry {

/// A rigid transform a_T_b: maps coordinates in frame b to frame a.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Quaternion orientation = identity_quaternion();

  /// Composition (a_T_b * b_T_c = a_T_c).
  Pose operator*(const Pose& rhs) const {
    return {position + to_rotation_matrix(orientation) * rhs.position, multiply(orientation, rhs.orientation)};
  }
  /// Transform a point from frame b to frame a.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return position + to_rotation_matrix(orientation) * p; }
  /// b_T_a.
  Pose inverse() const {
    const Quaternion qi = conjugate(orientation);
    return {-(to_rotation_matrix(qi) * position), qi};
  }
  Eigen::Isometry3d to_isometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = to_rotation_matrix(orientation);
    t.translation() = position;
    return t;
  }
  static Pose from_isometry(const Eigen::Isometry3d& t) {
    return {t.translation(), from_rotation_matrix(t.rotation())};
  }
};

/// Distance on SE(3) used for look-ups: |Δp| + weight·rotation_angle (q ≡ −q).
inline double se3_distance(const Pose& a, const Pose& b, double rotation_weight) {
  return (a.position - b.position).norm() + rotation_weight * rotation_angle(a.orientation, b.orientation);
}

}  // namespace garrt::geometry
