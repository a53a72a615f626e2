#pragma once
/// @file
/// Segmentation of a reach-to-grasp trial (thesis §5.2.4): movement onset and offset from the
/// wrist's tangential speed, hand closure from the hand's angular speed.
///
/// - Onset: the first sample from which the speed is at least 10 % of its peak and stays so for
///   `min_above_s` ("exceeded and remained above").
/// - Offset: the first sample after the peak at which the speed is below 10 % of the peak and
///   stays so for `min_below_s`, or until the recording ends ("decreased and remained below").
/// - Hand closure: the first sample at or after the time of peak wrist speed at which the hand's
///   angular speed is below 1 % of its peak (the peak taken over onset..offset); when there is none
///   before `offset + search_after_offset_s`, the threshold is raised by 1 % of the peak and the
///   search repeated, up to `max_fraction`.
/// Events are sample indices (reported times are those of the samples: no interpolation).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/motion/detail/format.hpp"

namespace garrt::motion {

/// Parameters of detect_movement().
struct MovementOptions {
  double threshold_fraction = 0.10;  ///< of the peak speed, for onset and offset
  double min_above_s = 0.10;         ///< the speed must stay above the threshold this long after onset
  double min_below_s = 0.10;         ///< the speed must stay below the threshold this long after offset
  double min_peak_speed = 0.0;       ///< peak speeds below this (speed units) are "no movement"
};

/// Parameters of detect_closure().
struct ClosureOptions {
  double start_fraction = 0.01;         ///< first threshold, fraction of the peak angular speed
  double step_fraction = 0.01;          ///< increase of the threshold when nothing was found
  double max_fraction = 0.10;           ///< last threshold tried
  double search_after_offset_s = 1.0;   ///< the search ends this long after the movement offset
};

/// Outcome of detect_movement().
enum class MovementStatus {
  ok,
  no_movement,        ///< empty or flat profile, peak below min_peak_speed, or never above long enough
  movement_at_start,  ///< the speed is above threshold at the first sample: the recording began late
  no_offset,          ///< the speed never falls and stays below threshold after the peak
};

/// Sample indices of the movement events.
struct MovementEvents {
  std::size_t onset = 0;
  std::size_t peak = 0;    ///< index of the peak speed (first one if repeated)
  std::size_t offset = 0;
  double peak_speed = 0.0;
  double threshold = 0.0;  ///< threshold_fraction · peak_speed
};

/// Result of detect_movement(): status, events (valid when ok; onset and peak may be set when
/// the offset is missing) and a sentence saying what went wrong.
struct MovementSegmentation {
  MovementStatus status = MovementStatus::no_movement;
  MovementEvents events;
  std::string detail;
  explicit operator bool() const { return status == MovementStatus::ok; }
};

/// Result of detect_closure().
struct ClosureDetection {
  bool found = false;
  std::size_t index = 0;                ///< closure sample (valid when found)
  double threshold_fraction = std::numeric_limits<double>::quiet_NaN();  ///< the threshold that found it
  double peak_angular_speed = 0.0;      ///< max over onset..offset, units of the input
  std::size_t peak_index = 0;
  std::string detail;                   ///< why nothing was found
  explicit operator bool() const { return found; }
};

namespace detail {
inline std::size_t samples_for(double seconds, double sampling_rate_hz) {
  const double n = std::round(seconds * sampling_rate_hz);
  return n < 1.0 ? 1 : static_cast<std::size_t>(n);
}
}  // namespace detail

/// Movement onset, peak and offset of a wrist speed profile (rules in the file comment).
/// @param speed tangential speed, one value per sample (filtered).
/// @param sampling_rate_hz samples per second (turns the minimum durations into samples).
/// @throws InvalidArgument for a non-positive sampling rate, fractions outside (0, 1) or negative
///         durations. Never throws for the profile itself: every outcome is a status.
inline MovementSegmentation detect_movement(const std::vector<double>& speed, double sampling_rate_hz,
                                            const MovementOptions& options = {}) {
  constexpr const char* kWhere = "garrt::motion::detect_movement";
  check_arg(sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  check_arg(options.threshold_fraction > 0.0 && options.threshold_fraction < 1.0, kWhere,
            "threshold_fraction must lie in (0, 1), got ", options.threshold_fraction);
  check_arg(options.min_above_s >= 0.0 && options.min_below_s >= 0.0, kWhere, "durations must be non-negative");
  MovementSegmentation r;
  const std::size_t n = speed.size();
  if (n == 0) {
    r.detail = "empty speed profile";
    return r;
  }
  const auto peak_it = std::max_element(speed.begin(), speed.end());
  MovementEvents& e = r.events;
  e.peak = static_cast<std::size_t>(peak_it - speed.begin());
  e.peak_speed = *peak_it;
  e.threshold = options.threshold_fraction * e.peak_speed;
  if (!(e.peak_speed > 0.0) || !(e.peak_speed >= options.min_peak_speed)) {
    r.detail = garrt::detail::concat("peak speed ", detail::short_number(e.peak_speed), " is below the minimum ",
                                     detail::short_number(options.min_peak_speed));
    return r;
  }
  const std::size_t n_above = detail::samples_for(options.min_above_s, sampling_rate_hz);
  const std::size_t n_below = detail::samples_for(options.min_below_s, sampling_rate_hz);

  bool found_onset = false;
  std::size_t run = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (speed[i] >= e.threshold) {
      if (++run >= n_above) {
        e.onset = i + 1 - run;
        found_onset = true;
        break;
      }
    } else {
      run = 0;
    }
  }
  if (!found_onset || e.onset > e.peak) {
    r.detail = garrt::detail::concat("the speed never stays above ", detail::short_number(options.threshold_fraction * 100),
                                     " % of its peak for ", detail::short_number(options.min_above_s), " s before the peak");
    return r;
  }
  if (e.onset == 0) {
    r.status = MovementStatus::movement_at_start;
    r.detail = "the speed is above the onset threshold at the first sample: the movement began before the recording";
    return r;
  }
  for (std::size_t i = e.peak + 1; i < n; ++i) {
    if (speed[i] >= e.threshold) continue;
    const std::size_t end = std::min(n, i + n_below);
    bool stays = true;
    for (std::size_t j = i; j < end; ++j) stays = stays && speed[j] < e.threshold;
    if (stays) {
      e.offset = i;
      r.status = MovementStatus::ok;
      return r;
    }
  }
  r.status = MovementStatus::no_offset;
  r.detail = garrt::detail::concat("the speed does not fall and stay below ",
                                   detail::short_number(options.threshold_fraction * 100),
                                   " % of its peak before the recording ends");
  return r;
}

/// Hand closure from the hand's angular speed (rules in the file comment).
/// @param angular_speed hand angular speed, one value per sample (filtered), any unit.
/// @param movement the events from detect_movement() on the same samples (must be ok).
/// @param sampling_rate_hz samples per second.
/// @throws InvalidArgument for a non-positive sampling rate, bad fractions, or events outside the
///         profile.
inline ClosureDetection detect_closure(const std::vector<double>& angular_speed, const MovementEvents& movement,
                                       double sampling_rate_hz, const ClosureOptions& options = {}) {
  constexpr const char* kWhere = "garrt::motion::detect_closure";
  check_arg(sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  check_arg(options.start_fraction > 0.0 && options.step_fraction > 0.0 &&
                options.max_fraction >= options.start_fraction && options.max_fraction < 1.0,
            kWhere, "need 0 < start_fraction <= max_fraction < 1 and step_fraction > 0");
  check_arg(options.search_after_offset_s >= 0.0, kWhere, "search_after_offset_s must be non-negative");
  const std::size_t n = angular_speed.size();
  check_arg(movement.onset <= movement.peak && movement.peak <= movement.offset && movement.offset < n, kWhere,
            "events (", movement.onset, ", ", movement.peak, ", ", movement.offset, ") do not fit a profile of ", n,
            " samples");
  ClosureDetection c;
  const auto first = angular_speed.begin() + static_cast<std::ptrdiff_t>(movement.onset);
  const auto last = angular_speed.begin() + static_cast<std::ptrdiff_t>(movement.offset) + 1;
  const auto peak_it = std::max_element(first, last);
  c.peak_index = static_cast<std::size_t>(peak_it - angular_speed.begin());
  c.peak_angular_speed = *peak_it;
  const double window = std::round(options.search_after_offset_s * sampling_rate_hz);
  const std::size_t end = std::min(n - 1, movement.offset + static_cast<std::size_t>(window));
  // Integer steps, so that 1 %, 2 %, ... are exact multiples rather than accumulated sums.
  for (int k = 0;; ++k) {
    const double fraction = options.start_fraction + k * options.step_fraction;
    if (fraction > options.max_fraction * (1.0 + 1e-12)) break;
    const double threshold = fraction * c.peak_angular_speed;
    for (std::size_t i = movement.peak; i <= end; ++i) {
      if (angular_speed[i] < threshold) {
        c.found = true;
        c.index = i;
        c.threshold_fraction = fraction;
        return c;
      }
    }
  }
  c.detail = garrt::detail::concat("the hand's angular speed does not fall below ",
                                   detail::short_number(options.max_fraction * 100), " % of its peak (",
                                   detail::short_number(c.peak_angular_speed), ") within ",
                                   detail::short_number(options.search_after_offset_s), " s after the movement offset");
  return c;
}

}  // namespace garrt::motion
