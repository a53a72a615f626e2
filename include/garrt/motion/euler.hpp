#pragma once
/// @file
/// Polhemus Euler angles (azimuth, elevation, roll) and quaternions.
///
/// Convention implemented (Polhemus G4 / Liberty / Fastrak manuals, "orientation angles"): the
/// sensor frame is obtained from the source (or world) frame by a rotation of `az` about Z, then of
/// `el` about the rotated Y, then of `ro` about the twice-rotated X (intrinsic Z-Y'-X''), so the
/// attitude matrix, whose columns are the sensor axes in source coordinates, is
///
///     R = Rz(az) · Ry(el) · Rx(ro)
///       = | cA·cE   cA·sE·sR − sA·cR   cA·sE·cR + sA·sR |
///         | sA·cE   sA·sE·sR + cA·cR   sA·sE·cR − cA·sR |
///         | −sE     cE·sR              cE·cR            |
///
/// and the quaternion is q = q_z(az) ⊗ q_y(el) ⊗ q_x(ro) (the same as URDF rpy with roll = ro,
/// pitch = el, yaw = az). Angles are in degrees; az and ro lie in (−180, 180], el in [−90, 90].
/// Positive angles turn counter-clockwise about the axis (right-hand rule) in whatever handedness
/// the source frame has; the Polhemus source frame is X forward, Y right, Z down.

#include <Eigen/Core>
#include <cmath>

#include "garrt/geometry/quaternion.hpp"

namespace garrt::motion {

/// Azimuth, elevation and roll in degrees.
struct EulerAzElRo {
  double az = 0.0;
  double el = 0.0;
  double ro = 0.0;
};

/// Unit quaternion [w, x, y, z] of Polhemus angles (degrees): q_z(az) ⊗ q_y(el) ⊗ q_x(ro).
inline geometry::Quaternion quaternion_from_az_el_ro(double az_deg, double el_deg, double ro_deg) {
  constexpr double kHalfRad = 3.141592653589793 / 360.0;
  const double ca = std::cos(az_deg * kHalfRad), sa = std::sin(az_deg * kHalfRad);
  const double ce = std::cos(el_deg * kHalfRad), se = std::sin(el_deg * kHalfRad);
  const double cr = std::cos(ro_deg * kHalfRad), sr = std::sin(ro_deg * kHalfRad);
  return geometry::Quaternion(ca * ce * cr + sa * se * sr, ca * ce * sr - sa * se * cr, ca * se * cr + sa * ce * sr,
                              sa * ce * cr - ca * se * sr);
}

/// Polhemus angles (degrees) of a unit quaternion; q and −q give the same angles. At gimbal lock
/// (|el| = 90°) only az − ro (el = 90°) or az + ro (el = −90°) is defined: roll is set to 0.
inline EulerAzElRo az_el_ro_from_quaternion(const geometry::Quaternion& q) {
  constexpr double kDeg = 180.0 / 3.141592653589793;
  const Eigen::Matrix3d r = geometry::to_rotation_matrix(q.normalized());
  EulerAzElRo e;
  const double horizontal = std::hypot(r(0, 0), r(1, 0));
  e.el = std::atan2(-r(2, 0), horizontal) * kDeg;
  if (horizontal > 1e-12) {
    e.az = std::atan2(r(1, 0), r(0, 0)) * kDeg;
    e.ro = std::atan2(r(2, 1), r(2, 2)) * kDeg;
  } else {
    e.az = std::atan2(-r(0, 1), r(1, 1)) * kDeg;
    e.ro = 0.0;
  }
  return e;
}

}  // namespace garrt::motion
