#include "garrt/motion/euler.hpp"

#include <Eigen/Core>
#include <cmath>

#include "garrt/constants.hpp"

namespace garrt::motion {

geometry::Quaternion quaternion_from_az_el_ro(double az_deg, double el_deg, double ro_deg) {
  constexpr double kHalfRad = kPi / 360.0;  // radians per degree, halved
  const double ca = std::cos(az_deg * kHalfRad), sa = std::sin(az_deg * kHalfRad);
  const double ce = std::cos(el_deg * kHalfRad), se = std::sin(el_deg * kHalfRad);
  const double cr = std::cos(ro_deg * kHalfRad), sr = std::sin(ro_deg * kHalfRad);
  return geometry::Quaternion(ca * ce * cr + sa * se * sr, ca * ce * sr - sa * se * cr, ca * se * cr + sa * ce * sr,
                              sa * ce * cr - ca * se * sr);
}

EulerAzElRo az_el_ro_from_quaternion(const geometry::Quaternion& q) {
  const Eigen::Matrix3d r = geometry::to_rotation_matrix(q.normalized());
  EulerAzElRo e;
  const double horizontal = std::hypot(r(0, 0), r(1, 0));
  e.el = std::atan2(-r(2, 0), horizontal) * kDegPerRad;
  if (horizontal > 1e-12) {
    e.az = std::atan2(r(1, 0), r(0, 0)) * kDegPerRad;
    e.ro = std::atan2(r(2, 1), r(2, 2)) * kDegPerRad;
  } else {
    e.az = std::atan2(-r(0, 1), r(1, 1)) * kDegPerRad;
    e.ro = 0.0;
  }
  return e;
}

}  // namespace garrt::motion
