#pragma once
/// @file
/// Unit quaternions as 4-vectors in [w, x, y, z] order, the order of every file in the project.
///
/// Invariant: q and −q are the same orientation. Functions that report a quaternion (means, fitted
/// components) return it in canonical form, w ≥ 0 (see canonical()).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "garrt/error.hpp"

namespace garrt::geometry {

/// A quaternion stored as [w, x, y, z].
using Quaternion = Eigen::Vector4d;

/// The identity rotation [1, 0, 0, 0].
inline Quaternion identity_quaternion() { return Quaternion(1.0, 0.0, 0.0, 0.0); }

/// Unit-length copy of q.
/// @throws InvalidArgument if q has zero length or a non-finite component.
inline Quaternion normalized(const Quaternion& q) {
  const double n = q.norm();
  check_arg(std::isfinite(n) && n > 0.0, "garrt::geometry::normalized", "quaternion has zero length or is not finite");
  return q / n;
}

/// The representative of {q, −q} with w > 0; when w = 0 the first non-zero of x, y, z is positive.
inline Quaternion canonical(const Quaternion& q) {
  for (int i = 0; i < 4; ++i) {
    if (q[i] > 0.0) return q;
    if (q[i] < 0.0) return -q;
  }
  return q;
}

/// Angle between q1 and q2 as vectors on S³, acos⟨q1, q2⟩ in radians, in [0, π]; computed as
/// 2·atan2(|q1 − q2|, |q1 + q2|), which stays accurate for nearly equal or opposite vectors.
/// Inputs are assumed unit length.
inline double vector_angle(const Quaternion& q1, const Quaternion& q2) {
  return 2.0 * std::atan2((q1 - q2).norm(), (q1 + q2).norm());
}

/// Rotation angle between two orientations, 2·acos|⟨q1, q2⟩| in radians, in [0, π]; q ≡ −q.
/// Inputs are assumed unit length.
inline double rotation_angle(const Quaternion& q1, const Quaternion& q2) {
  const Quaternion q2s = q1.dot(q2) < 0.0 ? Quaternion(-q2) : q2;
  return 4.0 * std::atan2((q1 - q2s).norm(), (q1 + q2s).norm());
}

/// Spherical linear interpolation from a (t = 0) to b (t = 1) along the shorter arc (b is negated
/// when ⟨a, b⟩ < 0), for unit a and b:
///
///     θ = vector_angle(a, b),    slerp = normalise(sin((1 − t)θ)/sin θ · a + sin(tθ)/sin θ · b).
///
/// When θ < 1e-9 (sin θ is then all rounding), the normalised linear interpolation
/// normalise((1 − t)·a + t·b) is returned instead.
inline Quaternion slerp(const Quaternion& a, Quaternion b, double t) {
  if (a.dot(b) < 0.0) b = -b;
  const double angle = vector_angle(a, b);
  if (angle < 1e-9) return ((1.0 - t) * a + t * b).normalized();
  const double s = std::sin(angle);
  return ((std::sin((1.0 - t) * angle) / s) * a + (std::sin(t * angle) / s) * b).normalized();
}

/// Hamilton product a ⊗ b (apply b, then a).
inline Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return Quaternion(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

/// Conjugate [w, −x, −y, −z]: the inverse rotation of a unit quaternion.
inline Quaternion conjugate(const Quaternion& q) { return Quaternion(q[0], -q[1], -q[2], -q[3]); }

/// Eigen quaternion of a [w, x, y, z] vector (no normalisation).
inline Eigen::Quaterniond to_eigen(const Quaternion& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

/// [w, x, y, z] vector of an Eigen quaternion.
inline Quaternion from_eigen(const Eigen::Quaterniond& q) { return Quaternion(q.w(), q.x(), q.y(), q.z()); }

/// Rotation matrix of a unit quaternion.
inline Eigen::Matrix3d to_rotation_matrix(const Quaternion& q) { return to_eigen(q).toRotationMatrix(); }

/// Unit quaternion (canonical, w ≥ 0) of a rotation matrix.
inline Quaternion from_rotation_matrix(const Eigen::Matrix3d& r) {
  return canonical(from_eigen(Eigen::Quaterniond(r).normalized()));
}

/// Rotation from roll, pitch, yaw in radians, URDF convention: R = Rz(yaw)·Ry(pitch)·Rx(roll).
inline Quaternion from_rpy(double roll, double pitch, double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return from_eigen(q);
}

/// Rotation of angle `angle` (radians) about the unit axis `axis`.
inline Quaternion from_axis_angle(const Eigen::Vector3d& axis, double angle) {
  return from_eigen(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
}

}  // namespace garrt::geometry
