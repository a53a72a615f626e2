#pragma once
/// @file
/// Kinematic measures of a segmented reach (the window [begin, end) is usually onset..offset):
/// velocity peaks, movement units, path length and its ratio to the straight line, and the
/// largest displacement of a sensor from its starting point (trunk compensation, M5).

#include <Eigen/Core>
#include <cstddef>
#include <vector>
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Indices of the local maxima of v inside [begin, end): samples higher than the previous one and
/// not lower than the next, a flat top counted once (at its middle, as scipy.signal.find_peaks);
/// the two window ends are never peaks. With min_prominence > 0 only peaks whose topographic
/// prominence within the window (height above the higher of the two lowest points that separate
/// it from higher ground, as scipy.signal.peak_prominences) reaches it are kept.
/// @throws InvalidArgument if the window does not fit v, or min_prominence < 0.
std::vector<std::size_t> find_peaks(const std::vector<double>& v, std::size_t begin, std::size_t end,
                                    double min_prominence = 0.0);

/// Number of velocity peaks in [begin, end): find_peaks(v, begin, end, min_prominence).size().
/// @throws InvalidArgument as find_peaks().
std::size_t count_velocity_peaks(const std::vector<double>& speed, std::size_t begin, std::size_t end,
                                 double min_prominence = 0.0);

/// Movement units in [begin, end) (after von Hofsten 1991 and Alt Murphy et al. 2011): a unit is
/// a rise of the speed by at least `min_rise` above the lowest value since the previous unit (or
/// the window start) up to a peak that is followed by a fall of at least `min_rise` (or by the end
/// of the window); a unit whose peak is less than `min_separation_s` after the previous unit's
/// peak is merged into it. With clinical data: min_rise = 20 mm/s, min_separation = 150 ms.
/// @param speed speed profile; @param sampling_rate_hz samples per second.
/// @throws InvalidArgument if the window does not fit, min_rise ≤ 0, or the rate ≤ 0.
std::size_t count_movement_units(const std::vector<double>& speed, std::size_t begin, std::size_t end,
                                 double sampling_rate_hz, double min_rise, double min_separation_s = 0.15);

/// Length of the polyline p[begin], …, p[end − 1].
/// @throws InvalidArgument if the window does not fit p.
double path_length(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end);

/// Path length over the straight-line distance |p[end − 1] − p[begin]|: 1 for a straight path,
/// larger for curved or corrected ones; NaN when the end points coincide.
/// @throws InvalidArgument if the window does not fit p.
double path_length_ratio(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end);

/// Largest distance of p[i], i ∈ [begin, end), from p[begin] (e.g. trunk displacement during a
/// reach, thesis §2.5: patients compensate with the trunk).
/// @throws InvalidArgument if the window does not fit p.
double max_displacement(const std::vector<Eigen::Vector3d>& p, std::size_t begin, std::size_t end);

}  // namespace garrt::motion
