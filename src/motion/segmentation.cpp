#include "garrt/motion/segmentation.hpp"

#include <algorithm>
#include <cmath>

#include "garrt/error.hpp"
#include "garrt/motion/detail/format.hpp"

namespace garrt::motion {

namespace {

std::size_t samples_for(double seconds, double sampling_rate_hz) {
  const double n = std::round(seconds * sampling_rate_hz);
  return n < 1.0 ? 1 : static_cast<std::size_t>(n);
}

/// First index from which `speed` stays >= threshold for n_above samples.
bool find_onset(const std::vector<double>& speed, double threshold, std::size_t n_above, std::size_t& onset) {
  std::size_t run = 0;
  for (std::size_t i = 0; i < speed.size(); ++i) {
    if (speed[i] >= threshold) {
      if (++run >= n_above) {
        onset = i + 1 - run;
        return true;
      }
    } else {
      run = 0;
    }
  }
  return false;
}

/// First index after `peak` from which `speed` stays < threshold for n_below samples (or to the end).
bool find_offset(const std::vector<double>& speed, double threshold, std::size_t peak, std::size_t n_below,
                 std::size_t& offset) {
  const std::size_t n = speed.size();
  for (std::size_t i = peak + 1; i < n; ++i) {
    if (speed[i] >= threshold) continue;
    const std::size_t end = std::min(n, i + n_below);
    bool stays = true;
    for (std::size_t j = i; j < end; ++j) stays = stays && speed[j] < threshold;
    if (stays) {
      offset = i;
      return true;
    }
  }
  return false;
}

}  // namespace

MovementSegmentation detect_movement(const std::vector<double>& speed, double sampling_rate_hz,
                                     const MovementOptions& options) {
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
  const std::size_t n_above = samples_for(options.min_above_s, sampling_rate_hz);
  const std::size_t n_below = samples_for(options.min_below_s, sampling_rate_hz);

  const bool found_onset = find_onset(speed, e.threshold, n_above, e.onset);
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
  if (find_offset(speed, e.threshold, e.peak, n_below, e.offset)) {
    r.status = MovementStatus::ok;
    return r;
  }
  r.status = MovementStatus::no_offset;
  r.detail = garrt::detail::concat("the speed does not fall and stay below ",
                                   detail::short_number(options.threshold_fraction * 100),
                                   " % of its peak before the recording ends");
  return r;
}

ClosureDetection detect_closure(const std::vector<double>& angular_speed, const MovementEvents& movement,
                                double sampling_rate_hz, const ClosureOptions& options) {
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
