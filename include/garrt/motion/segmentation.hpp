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

#include <cstddef>
#include <limits>
#include <string>
#include <vector>
#include "garrt/error.hpp"  // the exceptions documented here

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

/// Movement onset, peak and offset of a wrist speed profile (rules in the file comment).
/// @param speed tangential speed, one value per sample (filtered).
/// @param sampling_rate_hz samples per second (turns the minimum durations into samples).
/// @throws InvalidArgument for a non-positive sampling rate, fractions outside (0, 1) or negative
///         durations. Never throws for the profile itself: every outcome is a status.
MovementSegmentation detect_movement(const std::vector<double>& speed, double sampling_rate_hz,
                                     const MovementOptions& options = {});

/// Hand closure from the hand's angular speed (rules in the file comment).
/// @param angular_speed hand angular speed, one value per sample (filtered), any unit.
/// @param movement the events from detect_movement() on the same samples (must be ok).
/// @param sampling_rate_hz samples per second.
/// @throws InvalidArgument for a non-positive sampling rate, bad fractions, or events outside the
///         profile.
ClosureDetection detect_closure(const std::vector<double>& angular_speed, const MovementEvents& movement,
                                double sampling_rate_hz, const ClosureOptions& options = {});

}  // namespace garrt::motion
