#pragma once
/// @file
/// Kinematics of sampled sensor tracks: filtering of positions and orientations, derivatives,
/// tangential speed, angular velocity from quaternions.
///
/// Derivatives follow numpy.gradient: central differences (x[i+1] − x[i−1])·fs/2 inside, one-sided
/// first differences at the two ends. Angular velocity uses the same stencil on the rotation
/// group: ω_i = log(q_{i+1} ⊗ q_{i−1}*)·fs/2, the rotation vector of the relative rotation, which
/// is exact for a rotation at constant rate about a fixed axis and ignores the sign of q.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/motion/butterworth.hpp"

namespace garrt::motion {

/// Derivative of uniformly sampled x, as numpy.gradient(x, 1/fs) (edge_order 1).
/// @throws InvalidArgument if x has fewer than 2 samples or fs ≤ 0.
inline std::vector<double> derivative(const std::vector<double>& x, double sampling_rate_hz) {
  check_arg(x.size() >= 2, "garrt::motion::derivative", "need at least 2 samples, got ", x.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::derivative", "sampling rate must be positive");
  const std::size_t n = x.size();
  std::vector<double> d(n);
  d[0] = (x[1] - x[0]) * sampling_rate_hz;
  d[n - 1] = (x[n - 1] - x[n - 2]) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) * (0.5 * sampling_rate_hz);
  return d;
}

/// Velocity of a sampled position track (derivative() of each coordinate).
/// @throws InvalidArgument if p has fewer than 2 samples or fs ≤ 0.
inline std::vector<Eigen::Vector3d> velocity(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz) {
  check_arg(p.size() >= 2, "garrt::motion::velocity", "need at least 2 samples, got ", p.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::velocity", "sampling rate must be positive");
  const std::size_t n = p.size();
  std::vector<Eigen::Vector3d> v(n);
  v[0] = (p[1] - p[0]) * sampling_rate_hz;
  v[n - 1] = (p[n - 1] - p[n - 2]) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) v[i] = (p[i + 1] - p[i - 1]) * (0.5 * sampling_rate_hz);
  return v;
}

/// Tangential speed |dp/dt| of a sampled position track, in position units per second.
/// @throws InvalidArgument as velocity().
inline std::vector<double> tangential_speed(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz) {
  const std::vector<Eigen::Vector3d> v = velocity(p, sampling_rate_hz);
  std::vector<double> s(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s[i] = v[i].norm();
  return s;
}

/// Rotation vector (axis · angle, radians, angle in [0, π]) of a unit quaternion; q and −q give
/// the same vector. Accurate for small angles (atan2 form, no acos).
inline Eigen::Vector3d rotation_vector(const geometry::Quaternion& q) {
  const geometry::Quaternion c = q[0] < 0.0 ? geometry::Quaternion(-q) : q;
  const Eigen::Vector3d v = c.tail<3>();
  const double s = v.norm();
  if (s == 0.0) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(s, c[0]);
  return v * (angle / s);
}

/// Copy of q with signs flipped where needed so that consecutive quaternions have a non-negative
/// dot product (the same rotations, continuous as 4-vectors: required before filtering).
inline std::vector<geometry::Quaternion> sign_continuous(std::vector<geometry::Quaternion> q) {
  if (!q.empty() && q[0][0] < 0.0) q[0] = -q[0];
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i].dot(q[i - 1]) < 0.0) q[i] = -q[i];
  }
  return q;
}

/// Angular velocity (world frame, rad/s) of a sampled orientation track: ω_i = log(q_{i+1} ⊗
/// q_{i−1}*)·fs/2 inside, log(q_1 ⊗ q_0*)·fs and log(q_{n−1} ⊗ q_{n−2}*)·fs at the ends.
/// @throws InvalidArgument if q has fewer than 2 samples or fs ≤ 0.
inline std::vector<Eigen::Vector3d> angular_velocity(const std::vector<geometry::Quaternion>& q,
                                                     double sampling_rate_hz) {
  check_arg(q.size() >= 2, "garrt::motion::angular_velocity", "need at least 2 samples, got ", q.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::angular_velocity", "sampling rate must be positive");
  const std::size_t n = q.size();
  auto rel = [&](std::size_t later, std::size_t earlier) {
    return rotation_vector(geometry::multiply(q[later], geometry::conjugate(q[earlier])));
  };
  std::vector<Eigen::Vector3d> w(n);
  w[0] = rel(1, 0) * sampling_rate_hz;
  w[n - 1] = rel(n - 1, n - 2) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) w[i] = rel(i + 1, i - 1) * (0.5 * sampling_rate_hz);
  return w;
}

/// |ω| of angular_velocity(), rad/s.
/// @throws InvalidArgument as angular_velocity().
inline std::vector<double> angular_speed(const std::vector<geometry::Quaternion>& q, double sampling_rate_hz) {
  const std::vector<Eigen::Vector3d> w = angular_velocity(q, sampling_rate_hz);
  std::vector<double> s(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) s[i] = w[i].norm();
  return s;
}

/// Zero-phase filtering of each coordinate of a position track (filtfilt()).
/// @throws InvalidArgument as filtfilt() (e.g. too few samples).
inline std::vector<Eigen::Vector3d> filter_positions(const std::vector<Eigen::Vector3d>& p, const IirCoefficients& f,
                                                     FiltfiltPadding padding = FiltfiltPadding::scipy) {
  std::vector<Eigen::Vector3d> out(p.size());
  std::vector<double> c(p.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < p.size(); ++i) c[i] = p[i][k];
    const std::vector<double> y = filtfilt(f, c, padding);
    for (std::size_t i = 0; i < p.size(); ++i) out[i][k] = y[i];
  }
  return out;
}

/// Zero-phase filtering of an orientation track: signs made continuous (sign_continuous()), each
/// quaternion component filtered (filtfilt()), the results renormalised. For the small rotations
/// between neighbouring samples of a motion track this is a close approximation of filtering on
/// the rotation group, and it keeps the mean orientation of a still segment.
/// @throws InvalidArgument as filtfilt().
inline std::vector<geometry::Quaternion> filter_orientations(const std::vector<geometry::Quaternion>& q,
                                                             const IirCoefficients& f,
                                                             FiltfiltPadding padding = FiltfiltPadding::scipy) {
  const std::vector<geometry::Quaternion> s = sign_continuous(q);
  std::vector<geometry::Quaternion> out(s.size());
  std::vector<double> c(s.size());
  for (int k = 0; k < 4; ++k) {
    for (std::size_t i = 0; i < s.size(); ++i) c[i] = s[i][k];
    const std::vector<double> y = filtfilt(f, c, padding);
    for (std::size_t i = 0; i < s.size(); ++i) out[i][k] = y[i];
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double n = out[i].norm();
    // A norm near zero would need a half turn between neighbouring samples: not a motion track.
    // Keep the unfiltered sample rather than divide by ~0.
    if (n > 1e-6) {
      out[i] /= n;
    } else {
      out[i] = s[i];
    }
  }
  return out;
}

}  // namespace garrt::motion
