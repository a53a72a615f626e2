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
#include <vector>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/motion/butterworth.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Derivative of uniformly sampled x, as numpy.gradient(x, 1/fs) (edge_order 1).
/// @throws InvalidArgument if x has fewer than 2 samples or fs ≤ 0.
std::vector<double> derivative(const std::vector<double>& x, double sampling_rate_hz);

/// Velocity of a sampled position track (derivative() of each coordinate).
/// @throws InvalidArgument if p has fewer than 2 samples or fs ≤ 0.
std::vector<Eigen::Vector3d> velocity(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz);

/// Tangential speed |dp/dt| of a sampled position track, in position units per second.
/// @throws InvalidArgument as velocity().
std::vector<double> tangential_speed(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz);

/// Rotation vector (axis · angle, radians, angle in [0, π]) of a unit quaternion; q and −q give
/// the same vector. Accurate for small angles (atan2 form, no acos).
Eigen::Vector3d rotation_vector(const geometry::Quaternion& q);

/// Copy of q with signs flipped where needed so that consecutive quaternions have a non-negative
/// dot product (the same rotations, continuous as 4-vectors: required before filtering).
std::vector<geometry::Quaternion> sign_continuous(std::vector<geometry::Quaternion> q);

/// Angular velocity (world frame, rad/s) of a sampled orientation track: ω_i = log(q_{i+1} ⊗
/// q_{i−1}*)·fs/2 inside, log(q_1 ⊗ q_0*)·fs and log(q_{n−1} ⊗ q_{n−2}*)·fs at the ends.
/// @throws InvalidArgument if q has fewer than 2 samples or fs ≤ 0.
std::vector<Eigen::Vector3d> angular_velocity(const std::vector<geometry::Quaternion>& q,
                                              double sampling_rate_hz);

/// |ω| of angular_velocity(), rad/s.
/// @throws InvalidArgument as angular_velocity().
std::vector<double> angular_speed(const std::vector<geometry::Quaternion>& q, double sampling_rate_hz);

/// Zero-phase filtering of each coordinate of a position track (filtfilt()).
/// @throws InvalidArgument as filtfilt() (e.g. too few samples).
std::vector<Eigen::Vector3d> filter_positions(const std::vector<Eigen::Vector3d>& p, const IirCoefficients& f,
                                              FiltfiltPadding padding = FiltfiltPadding::scipy);

/// Zero-phase filtering of an orientation track: signs made continuous (sign_continuous()), each
/// quaternion component filtered (filtfilt()), the results renormalised. For the small rotations
/// between neighbouring samples of a motion track this is a close approximation of filtering on
/// the rotation group, and it keeps the mean orientation of a still segment.
/// @throws InvalidArgument as filtfilt().
std::vector<geometry::Quaternion> filter_orientations(const std::vector<geometry::Quaternion>& q,
                                                      const IirCoefficients& f,
                                                      FiltfiltPadding padding = FiltfiltPadding::scipy);

}  // namespace garrt::motion
