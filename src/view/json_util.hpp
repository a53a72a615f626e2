#pragma once
// Private helpers of garrt::view: rounded numbers and flat pose arrays for the page's JSON.

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "garrt/geometry/quaternion.hpp"

namespace garrt::view::detail {

inline constexpr double kLengthStep = 1e-4;      // m: 0.1 mm
inline constexpr double kQuaternionStep = 1e-5;

inline double rounded(double v, double step) {
  const double r = std::round(v / step) * step;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

/// Appends x, y, z, qw, qx, qy, qz of a rigid transform.
inline void append_pose7(std::vector<double>& out, const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.rotation());
  for (int i = 0; i < 3; ++i) out.push_back(rounded(t.translation()[i], kLengthStep));
  for (const double c : {q.w(), q.x(), q.y(), q.z()}) out.push_back(rounded(c, kQuaternionStep));
}

/// Flat `positions` and `orientations` arrays of a set of poses.
struct PoseArrays {
  std::vector<double> positions, orientations;

  void add(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    for (int i = 0; i < 3; ++i) positions.push_back(rounded(p[i], kLengthStep));
    for (const double c : {q.w(), q.x(), q.y(), q.z()}) orientations.push_back(rounded(c, kQuaternionStep));
  }
  void put(nlohmann::json& j) const {
    j["positions"] = positions;
    j["orientations"] = orientations;
  }
};

/// world_T_frame * (p, q) with p in file units scaled to metres.
inline void add_placed(PoseArrays& out, const Eigen::Isometry3d& world_T_frame, double metres_per_unit,
                       const Eigen::Vector3d& p, const geometry::Quaternion& q) {
  const Eigen::Quaterniond local(q[0], q[1], q[2], q[3]);
  out.add(world_T_frame * (p * metres_per_unit), Eigen::Quaterniond(world_T_frame.rotation()) * local.normalized());
}

}  // namespace garrt::view::detail
