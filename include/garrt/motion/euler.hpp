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

#include "garrt/geometry/quaternion.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Azimuth, elevation and roll in degrees.
struct EulerAzElRo {
  double az = 0.0;
  double el = 0.0;
  double ro = 0.0;
};

/// Unit quaternion [w, x, y, z] of Polhemus angles (degrees): q_z(az) ⊗ q_y(el) ⊗ q_x(ro).
geometry::Quaternion quaternion_from_az_el_ro(double az_deg, double el_deg, double ro_deg);

/// Polhemus angles (degrees) of a unit quaternion; q and −q give the same angles. At gimbal lock
/// (|el| = 90°) only az − ro (el = 90°) or az + ro (el = −90°) is defined: roll is set to 0.
EulerAzElRo az_el_ro_from_quaternion(const geometry::Quaternion& q);

}  // namespace garrt::motion
