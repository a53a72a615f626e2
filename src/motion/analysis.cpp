#include "garrt/motion/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/detail/format.hpp"
#include "garrt/motion/kinematics.hpp"
#include "garrt/motion/measures.hpp"
#include "garrt/motion/smoothness.hpp"

namespace garrt::motion {

namespace {

using detail::short_number;

/// A sensor resampled onto the frame grid.
struct GridTrack {
  std::vector<Eigen::Vector3d> position;
  std::vector<geometry::Quaternion> orientation;
};

/// Where a trial's analysis stopped: status and message.
struct Rejection {
  TrialStatus status = TrialStatus::accepted;
  std::string detail;
  explicit operator bool() const { return status != TrialStatus::accepted; }
};

std::string line_ref(std::size_t line) {
  return line == 0 ? std::string() : garrt::detail::concat(" (line ", line, ")");
}

/// Frames from a to b as a double: the integer difference rounded once (exact up to 2⁵³ frames,
/// however large the frame numbers), through doubles only where it overflows 64 bits.
double frame_step(std::int64_t a, std::int64_t b) {
  std::int64_t d = 0;
  if (!__builtin_sub_overflow(b, a, &d)) return static_cast<double>(d);
  return static_cast<double>(b) - static_cast<double>(a);
}

/// The limits of step 3 of analysis.hpp's file comment, in the recording's units.
struct TrackLimits {
  double fs = 0.0;
  std::size_t max_gap_frames = 0;
  double max_step = 0.0;        ///< units per second
  double max_angle_step = 0.0;  ///< radians per second
  double max_coordinate = 0.0;  ///< units
  LengthUnit units = LengthUnit::cm;
};

Rejection check_range(const SensorTrack& s, const TrackLimits& k) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.position[i].cwiseAbs().maxCoeff() <= k.max_coordinate)) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " reports a position ", short_number(s.position[i].cwiseAbs().maxCoeff()),
                                    " ", unit_name(k.units), " from the origin", line_ref(s.line[i]),
                                    ", beyond any tracker's range")};
    }
  }
  return {};
}

Rejection check_increasing(const SensorTrack& s) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s.frame[i] <= s.frame[i - 1]) {
      return {TrialStatus::time_not_increasing,
              garrt::detail::concat("sensor ", s.name, ": frame ", s.frame[i], line_ref(s.line[i]), " does not follow frame ",
                                    s.frame[i - 1], line_ref(s.line[i - 1]))};
    }
    if (!(s.time_s[i] > s.time_s[i - 1])) {
      return {TrialStatus::time_not_increasing,
              garrt::detail::concat("sensor ", s.name, ": time ", short_number(s.time_s[i], 8), " s", line_ref(s.line[i]),
                                    " is not after ", short_number(s.time_s[i - 1], 8), " s", line_ref(s.line[i - 1]))};
    }
  }
  return {};
}

/// Largest relative difference between the rate the time stamps show and the header's.
constexpr double kRateTolerance = 0.01;

/// The overall rate of a sensor's time stamps, (last − first frame) / (last − first time), must be
/// the header's within kRateTolerance, or the span within one frame for tracks under 100 frames
/// (half a frame of allowed jitter at either end is more than 1 % there).
Rejection check_rate(const SensorTrack& s, const TrackLimits& k) {
  const double frames = frame_step(s.frame.front(), s.frame.back());
  const double span = s.time_s.back() - s.time_s.front();
  const double nominal = frames / k.fs;
  if (std::abs(span - nominal) <= std::max(kRateTolerance * nominal, 1.0 / k.fs)) return {};
  return {TrialStatus::sampling_mismatch,
          garrt::detail::concat("sensor ", s.name, ": the time stamps show ", short_number(frames / span), " Hz (",
                                short_number(span), " s for frames ", s.frame.front(), line_ref(s.line.front()), " to ",
                                s.frame.back(), line_ref(s.line.back()), "), the header ", short_number(k.fs),
                                " Hz (more than 1 % apart)")};
}

/// Each time stamp within half a frame of the least-squares line through the sensor's (frame, time)
/// pairs: jitter is not accumulated, as it was comparing consecutive steps, and the rate is
/// check_rate()'s.
Rejection check_jitter(const SensorTrack& s, const TrackLimits& k) {
  const auto n = static_cast<double>(s.size());
  auto x = [&](std::size_t i) { return frame_step(s.frame.front(), s.frame[i]); };
  auto y = [&](std::size_t i) { return s.time_s[i] - s.time_s.front(); };
  double mx = 0.0, my = 0.0, sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) mx += x(i) / n, my += y(i) / n;
  for (std::size_t i = 0; i < s.size(); ++i) sxy += (x(i) - mx) * (y(i) - my), sxx += (x(i) - mx) * (x(i) - mx);
  const double slope = sxy / sxx;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double off = (y(i) - my - slope * (x(i) - mx)) * k.fs;
    if (!(std::abs(off) <= 0.5)) {
      return {TrialStatus::sampling_mismatch,
              garrt::detail::concat("sensor ", s.name, ": time ", short_number(s.time_s[i], 8), " s of frame ", s.frame[i],
                                    line_ref(s.line[i]), " is ", short_number(off), " frames from the line fitted to the "
                                    "sensor's time stamps (at most 0.5 at ", short_number(k.fs), " Hz)")};
    }
  }
  return {};
}

Rejection check_sampling(const SensorTrack& s, const TrackLimits& k) {
  if (s.size() < 2) return {};
  if (Rejection why = check_rate(s, k)) return why;
  return check_jitter(s, k);
}

/// "; 3 rows of the sensor dropped for a quaternion length not within 1e-3 of 1, the first (line 12)
/// of length 0", or nothing: why rows behind a gap may be missing.
std::string dropped_rows(const SensorTrack& s) {
  if (s.bad_quaternion == 0) return {};
  return garrt::detail::concat("; ", s.bad_quaternion, s.bad_quaternion == 1 ? " row" : " rows",
                               " of the sensor dropped for a quaternion length not within 1e-3 of 1, the first",
                               line_ref(s.first_bad_quaternion_line), " of length ",
                               short_number(s.first_bad_quaternion_length));
}

Rejection check_gaps(const SensorTrack& s, const TrackLimits& k) {
  const double frame_dt = 1.0 / k.fs;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double missing = frame_step(s.frame[i - 1], s.frame[i]) - 1.0;
    if (missing > static_cast<double>(k.max_gap_frames)) {
      return {TrialStatus::gap, garrt::detail::concat("sensor ", s.name, ": ", short_number(missing, 15), " frames (",
                                                     short_number(missing * frame_dt), " s) missing after t = ",
                                                     short_number(s.time_s[i - 1], 6), " s", line_ref(s.line[i - 1]),
                                                     dropped_rows(s))};
    }
  }
  return {};
}

Rejection check_jumps(const SensorTrack& s, const TrackLimits& k) {
  const double frame_dt = 1.0 / k.fs;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double dt = frame_step(s.frame[i - 1], s.frame[i]) * frame_dt;
    const double d = (s.position[i] - s.position[i - 1]).norm();
    if (d > k.max_step * dt) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " jumps ", short_number(d), " ", unit_name(k.units), " in ",
                                    short_number(dt), " s at t = ", short_number(s.time_s[i], 6), " s",
                                    line_ref(s.line[i]))};
    }
    const double a = geometry::rotation_angle(s.orientation[i], s.orientation[i - 1]);
    if (a > k.max_angle_step * dt) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " turns ", short_number(a * 180.0 / kPi), " deg in ",
                                    short_number(dt), " s at t = ", short_number(s.time_s[i], 6), " s",
                                    line_ref(s.line[i]))};
    }
  }
  return {};
}

/// Step 3 of analysis.hpp's file comment for one sensor.
Rejection check_track(const SensorTrack& s, const TrackLimits& k) {
  if (Rejection why = check_range(s, k)) return why;
  if (Rejection why = check_increasing(s)) return why;
  if (Rejection why = check_sampling(s, k)) return why;
  if (Rejection why = check_gaps(s, k)) return why;
  return check_jumps(s, k);
}

/// Resamples a checked track onto frames [first, first + n), interpolating missing frames and
/// holding the first/last sample beyond the track's ends.
GridTrack resample(const SensorTrack& s, std::int64_t first, std::size_t n) {
  GridTrack g;
  g.position.resize(n);
  g.orientation.resize(n);
  std::size_t j = 0;  // s.frame[j] <= f < s.frame[j + 1] while interpolating
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t f = first + static_cast<std::int64_t>(k);
    if (f <= s.frame.front()) {
      g.position[k] = s.position.front();
      g.orientation[k] = s.orientation.front();
      continue;
    }
    if (f >= s.frame.back()) {
      g.position[k] = s.position.back();
      g.orientation[k] = s.orientation.back();
      continue;
    }
    while (s.frame[j + 1] <= f) ++j;
    if (s.frame[j] == f) {
      g.position[k] = s.position[j];
      g.orientation[k] = s.orientation[j];
      continue;
    }
    const double t = static_cast<double>(f - s.frame[j]) / static_cast<double>(s.frame[j + 1] - s.frame[j]);
    g.position[k] = (1.0 - t) * s.position[j] + t * s.position[j + 1];
    g.orientation[k] = geometry::slerp(s.orientation[j], s.orientation[j + 1], t);
  }
  return g;
}

void check_options(const AnalysisOptions& o) {
  constexpr const char* kWhere = "garrt::motion::analyse_trial";
  check_arg(!o.wrist_sensor.empty() && !o.hand_sensor.empty(), kWhere, "wrist and hand sensor names must be given");
  // One sensor in two roles gives measures of nothing (the hand's rotation taken for the wrist's...).
  check_arg(o.wrist_sensor != o.hand_sensor, kWhere, "wrist_sensor and hand_sensor both name sensor '", o.wrist_sensor,
            "' (each role needs its own sensor)");
  check_arg(o.trunk_sensor != o.wrist_sensor && o.trunk_sensor != o.hand_sensor, kWhere, "trunk_sensor and ",
            o.trunk_sensor == o.wrist_sensor ? "wrist_sensor" : "hand_sensor", " both name sensor '", o.trunk_sensor,
            "' (each role needs its own sensor)");
  // Higher orders are unstable in the transfer-function (b, a) form that scipy's filtfilt and this
  // filter use (order 20 at 120 Hz: "peak speed -nan"; scipy's own poles leave the unit circle).
  check_arg(o.filter_order >= 1 && o.filter_order <= 8, kWhere, "filter_order must lie in [1, 8], got ", o.filter_order);
  check_arg(std::isfinite(o.cutoff_hz) && o.cutoff_hz > 0.0, kWhere, "cutoff_hz must be > 0, got ", o.cutoff_hz);
  check_arg(o.max_gap_s >= 0.0 && o.max_gap_s <= 60.0, kWhere, "max_gap_s must lie in [0, 60] s");
  check_arg(o.max_sensor_speed_m_s > 0.0 && o.max_sensor_angular_speed_deg_s > 0.0, kWhere,
            "maximum sensor speeds must be positive");
  check_arg(o.min_peak_speed_m_s >= 0.0 && o.min_hand_peak_angular_speed_deg_s >= 0.0, kWhere,
            "minimum peak speeds must be non-negative");
  check_arg(o.unit_min_rise_m_s > 0.0 && o.unit_min_separation_s >= 0.0 && o.peak_min_prominence_m_s >= 0.0, kWhere,
            "movement-unit and peak parameters must be positive");
}

/// Step 1: the labels agree and the target is known; sets world_T_target (in header.units).
Rejection check_target(const TrialRecording& trial, const RecordingHeader& header, const TargetTable& targets,
                       geometry::Pose& world_T_target) {
  if (!trial.problem.empty()) return {TrialStatus::inconsistent_metadata, trial.problem};
  const geometry::Pose* target_pose = targets.find(trial.subject, trial.target);
  if (target_pose == nullptr) {
    return {TrialStatus::unknown_target,
            garrt::detail::concat("target ", io::quote_for_message(trial.target), " is not in ",
                                  targets.source.empty() ? std::string("the targets") : targets.source, " for subject ",
                                  io::quote_for_message(trial.subject))};
  }
  world_T_target = *target_pose;
  if (targets.units) world_T_target.position *= unit_factor(*targets.units, header.units);
  return {};
}

/// Step 2: the wrist, hand (and trunk) sensors, each with a valid sample.
Rejection find_tracks(const TrialRecording& trial, const AnalysisOptions& options,
                      std::vector<const SensorTrack*>& tracks) {
  std::vector<std::string> names{options.wrist_sensor, options.hand_sensor};
  if (!options.trunk_sensor.empty()) names.push_back(options.trunk_sensor);
  for (const std::string& name : names) {
    const SensorTrack* s = trial.sensor(name);
    if (s == nullptr) return {TrialStatus::missing_sensor, garrt::detail::concat("sensor ", name, " has no rows")};
    tracks.push_back(s);
  }
  for (const SensorTrack* s : tracks) {
    if (s->size() == 0) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s->name, " has no valid sample (", s->missing,
                                    " rows empty, nan or with a broken quaternion", line_ref(s->first_missing_line), ")")};
    }
  }
  return {};
}

/// Step 3 for all tracks, then their common frame range [first, last] (no track may start later
/// or end earlier than max_gap_frames from it).
Rejection check_tracks(const std::vector<const SensorTrack*>& tracks, const TrackLimits& limits, std::int64_t& first,
                       std::int64_t& last) {
  for (const SensorTrack* s : tracks) {
    if (Rejection why = check_track(*s, limits)) return why;
  }
  first = tracks[0]->frame.front(), last = tracks[0]->frame.back();
  for (const SensorTrack* s : tracks) {
    first = std::min(first, s->frame.front());
    last = std::max(last, s->frame.back());
  }
  const double max_gap = static_cast<double>(limits.max_gap_frames);
  for (const SensorTrack* s : tracks) {
    const double late = frame_step(first, s->frame.front());
    const double early = frame_step(s->frame.back(), last);
    if (late > max_gap || early > max_gap) {
      const bool starts = late > max_gap;
      const double frames = starts ? late : early;
      return {TrialStatus::gap, garrt::detail::concat("sensor ", s->name, starts ? " starts " : " ends ",
                                                     short_number(frames, 15), " frames (", short_number(frames / limits.fs),
                                                     " s) ", starts ? "after" : "before", " the other sensors",
                                                     dropped_rows(*s))};
    }
  }
  return {};
}

/// A header rate that the file's time stamps contradict is refused, not each trial rejected: when
/// more than half of its sensor tracks fail check_rate(), the header is wrong and every time and
/// speed computed from it would be. The message gives the median rate of the tracks.
void check_header_rate(const Recording& rec) {
  TrackLimits limits;
  limits.fs = rec.header.sampling_rate_hz;
  std::vector<double> rates;
  std::size_t failing = 0;
  for (const TrialRecording& t : rec.trials) {
    for (const SensorTrack& s : t.sensors) {
      if (s.size() < 2) continue;
      rates.push_back(frame_step(s.frame.front(), s.frame.back()) / (s.time_s.back() - s.time_s.front()));
      failing += static_cast<bool>(check_rate(s, limits));
    }
  }
  if (2 * failing <= rates.size()) return;
  const auto mid = rates.begin() + static_cast<std::ptrdiff_t>(rates.size() / 2);
  std::nth_element(rates.begin(), mid, rates.end());
  throw ParseError(garrt::detail::concat(rec.source, ": the header's sampling rate, ", short_number(limits.fs),
                                         " Hz, disagrees with the time stamps, which show ", short_number(*mid),
                                         " Hz (median of ", rates.size(), " sensor tracks; ", failing,
                                         " more than 1 % from the header): correct '# sampling_rate_hz'"));
}

/// TrialAnalysis::unused_target_rows: the per-subject rows no trial's lookup returns.
std::vector<TargetEntry> unused_target_rows(const Recording& rec, const TargetTable& targets) {
  std::vector<bool> used(targets.entries.size(), false);
  for (const TrialRecording& t : rec.trials) {
    if (const TargetEntry* e = targets.find_entry(t.subject, t.target)) used[static_cast<std::size_t>(e - targets.entries.data())] = true;
  }
  std::vector<TargetEntry> out;
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (!used[i] && !targets.entries[i].subject.empty()) out.push_back(targets.entries[i]);
  }
  return out;
}

/// The measures over onset..offset (inclusive) of step 5.
void compute_measures(const std::vector<double>& speed, const std::vector<Eigen::Vector3d>& wrist_p,
                      const GridTrack* trunk, const MovementEvents& ev, double fs, double per_metre,
                      const IirCoefficients& filter, const AnalysisOptions& options, TrialMeasures& m) {
  const std::size_t b = ev.onset, e = ev.offset + 1;
  m.movement_time_s = static_cast<double>(ev.offset - ev.onset) / fs;
  m.velocity_peaks = static_cast<int>(count_velocity_peaks(speed, b, e, options.peak_min_prominence_m_s * per_metre));
  m.movement_units = static_cast<int>(
      count_movement_units(speed, b, e, fs, options.unit_min_rise_m_s * per_metre, options.unit_min_separation_s));
  const std::vector<double> window(speed.begin() + static_cast<std::ptrdiff_t>(b), speed.begin() + static_cast<std::ptrdiff_t>(e));
  if (window.size() >= 3) {
    m.sparc = sparc(window, fs, options.sparc);
    m.ldlj = log_dimensionless_jerk(window, fs);
  }
  m.path_length_ratio = path_length_ratio(wrist_p, b, e);
  if (trunk != nullptr) {
    const std::vector<Eigen::Vector3d> trunk_p = filter_positions(trunk->position, filter, options.padding);
    m.trunk_displacement = max_displacement(trunk_p, b, e);
  }
}

/// Step 5 on the frame grid: filtering, differentiation, segmentation, measures, closure and the
/// final pose. Fills r as far as it gets.
Rejection analyse_grid(const std::vector<GridTrack>& grid, const std::vector<double>& time, double fs,
                       double per_metre, LengthUnit units, const IirCoefficients& filter,
                       const geometry::Pose& world_T_target, const AnalysisOptions& options, TrialSignals* signals,
                       TrialResult& r) {
  const std::vector<Eigen::Vector3d> wrist_p = filter_positions(grid[0].position, filter, options.padding);
  const std::vector<geometry::Quaternion> wrist_q = filter_orientations(grid[0].orientation, filter, options.padding);
  const std::vector<geometry::Quaternion> hand_q = filter_orientations(grid[1].orientation, filter, options.padding);
  const std::vector<double> speed = tangential_speed(wrist_p, fs);
  std::vector<double> hand_w = angular_speed(hand_q, fs);
  for (double& w : hand_w) w *= kDegPerRad;
  if (signals != nullptr) {
    signals->time_s = time;
    signals->wrist_speed = speed;
    signals->hand_angular_speed_deg_s = hand_w;
  }

  MovementOptions movement_options = options.movement;
  movement_options.min_peak_speed = options.min_peak_speed_m_s * per_metre;
  const MovementSegmentation seg = detect_movement(speed, fs, movement_options);
  const MovementEvents& ev = seg.events;
  if (seg.status == MovementStatus::no_movement) {
    if (ev.peak_speed > 0.0) r.measures.peak_speed = ev.peak_speed;
    std::string why = seg.detail;
    if (ev.peak_speed < movement_options.min_peak_speed) {
      why = garrt::detail::concat("peak wrist speed ", short_number(ev.peak_speed), " ", unit_name(units), "/s is below ",
                                  short_number(movement_options.min_peak_speed), " ", unit_name(units), "/s");
    }
    return {TrialStatus::no_movement, why};
  }
  r.events.peak_speed_s = time[ev.peak];
  r.measures.peak_speed = ev.peak_speed;
  if (seg.status == MovementStatus::movement_at_start) return {TrialStatus::movement_at_start, seg.detail};
  r.events.onset_s = time[ev.onset];
  r.measures.time_to_peak_s = static_cast<double>(ev.peak - ev.onset) / fs;
  if (seg.status == MovementStatus::no_offset) return {TrialStatus::no_offset, seg.detail};
  r.events.offset_s = time[ev.offset];

  compute_measures(speed, wrist_p, options.trunk_sensor.empty() ? nullptr : &grid[2], ev, fs, per_metre, filter, options,
                   r.measures);

  const ClosureDetection closure = detect_closure(hand_w, ev, fs, options.closure);
  r.measures.hand_peak_angular_speed_deg_s = closure.peak_angular_speed;
  if (!(closure.peak_angular_speed >= options.min_hand_peak_angular_speed_deg_s)) {
    return {TrialStatus::no_closure,
            garrt::detail::concat("the hand does not rotate between onset and offset (peak angular speed ",
                                  short_number(closure.peak_angular_speed), " deg/s, minimum ",
                                  short_number(options.min_hand_peak_angular_speed_deg_s), " deg/s)")};
  }
  if (!closure) {
    return {TrialStatus::no_closure,
            garrt::detail::concat("the hand's angular speed does not fall below ",
                                  short_number(options.closure.max_fraction * 100), " % of its peak (",
                                  short_number(closure.peak_angular_speed), " deg/s) within ",
                                  short_number(options.closure.search_after_offset_s), " s after the movement offset")};
  }
  r.events.closure_s = time[closure.index];
  r.events.closure_threshold = closure.threshold_fraction;
  const geometry::Pose world_T_wrist{wrist_p[closure.index], wrist_q[closure.index]};
  geometry::Pose target_T_wrist = world_T_target.inverse() * world_T_wrist;
  target_T_wrist.orientation = geometry::canonical(target_T_wrist.orientation.normalized());
  r.target_T_wrist = target_T_wrist;
  return {};
}

}  // namespace

const char* status_code(TrialStatus s) {
  switch (s) {
    case TrialStatus::accepted: return "accepted";
    case TrialStatus::inconsistent_metadata: return "inconsistent_metadata";
    case TrialStatus::unknown_target: return "unknown_target";
    case TrialStatus::missing_sensor: return "missing_sensor";
    case TrialStatus::recording_failure: return "recording_failure";
    case TrialStatus::time_not_increasing: return "time_not_increasing";
    case TrialStatus::sampling_mismatch: return "sampling_mismatch";
    case TrialStatus::gap: return "gap";
    case TrialStatus::too_short: return "too_short";
    case TrialStatus::no_movement: return "no_movement";
    case TrialStatus::movement_at_start: return "movement_at_start";
    case TrialStatus::no_offset: return "no_offset";
    case TrialStatus::no_closure: return "no_closure";
  }
  return "?";
}

std::size_t TrialAnalysis::accepted_count() const {
  return static_cast<std::size_t>(std::count_if(trials.begin(), trials.end(), [](const TrialResult& t) { return t.accepted(); }));
}

TrialResult analyse_trial(const TrialRecording& trial, const RecordingHeader& header, const TargetTable& targets,
                          const AnalysisOptions& options, TrialSignals* signals) {
  check_options(options);
  const double fs = header.sampling_rate_hz;
  check_arg(fs > 0.0, "garrt::motion::analyse_trial", "the sampling rate must be positive");
  const IirCoefficients filter = butterworth_lowpass(options.filter_order, options.cutoff_hz, fs);
  const double per_metre = 1.0 / metres_per_unit(header.units);

  TrialResult r;
  r.subject = trial.subject;
  r.group = trial.group;
  r.affected_side = trial.affected_side;
  r.target = trial.target;
  r.trial = trial.trial;
  r.first_line = trial.first_line;
  if (signals != nullptr) *signals = TrialSignals{};
  auto reject = [&](Rejection why) {
    r.status = why.status;
    r.detail = std::move(why.detail);
    return r;
  };

  // 1. Labels and target. 2. Sensors.
  geometry::Pose world_T_target;
  if (Rejection why = check_target(trial, header, targets, world_T_target)) return reject(std::move(why));
  std::vector<const SensorTrack*> tracks;
  if (Rejection why = find_tracks(trial, options, tracks)) return reject(std::move(why));

  // 3. Per-sensor checks. Coordinates beyond 10 km are no tracker's output; rejecting them also
  // keeps the filter's arithmetic far from overflow.
  constexpr double kMaxCoordinateM = 1e4;
  TrackLimits limits;
  limits.fs = fs;
  limits.max_gap_frames = static_cast<std::size_t>(std::floor(options.max_gap_s * fs + 1e-9));
  limits.max_step = options.max_sensor_speed_m_s * per_metre;
  limits.max_angle_step = options.max_sensor_angular_speed_deg_s * kPi / 180.0;
  limits.max_coordinate = kMaxCoordinateM * per_metre;
  limits.units = header.units;
  std::int64_t first = 0, last = 0;
  if (Rejection why = check_tracks(tracks, limits, first, last)) return reject(std::move(why));

  // 4. Frame grid.
  const auto n = static_cast<std::size_t>(last - first + 1);
  const std::size_t pad = filtfilt_pad_length(filter.taps(), options.padding);
  if (n <= pad) {
    return reject({TrialStatus::too_short, garrt::detail::concat(n, " frames; the zero-phase filter needs more than ", pad)});
  }
  std::vector<GridTrack> grid;
  for (const SensorTrack* s : tracks) grid.push_back(resample(*s, first, n));
  const SensorTrack& wrist_raw = *tracks[0];
  std::vector<double> time(n);
  for (std::size_t k = 0; k < n; ++k) {
    time[k] = wrist_raw.time_s.front() + static_cast<double>(first + static_cast<std::int64_t>(k) - wrist_raw.frame.front()) / fs;
  }

  // 5. Filter, differentiate, segment, measure.
  if (Rejection why = analyse_grid(grid, time, fs, per_metre, header.units, filter, world_T_target, options, signals, r)) {
    return reject(std::move(why));
  }
  r.status = TrialStatus::accepted;
  return r;
}

TrialAnalysis analyse_recording(const Recording& recording, const TargetTable& targets, const AnalysisOptions& options) {
  check_options(options);
  const double fs = recording.header.sampling_rate_hz;
  if (!(options.cutoff_hz < 0.5 * fs)) {  // the file's fault, not the options': named as bad input
    throw ParseError(garrt::detail::concat(recording.source, ": the sampling rate, ", short_number(fs),
                                           " Hz, is too low for the ", short_number(options.cutoff_hz),
                                           " Hz low-pass filter (the rate must exceed ", short_number(2.0 * options.cutoff_hz),
                                           " Hz)"));
  }
  check_header_rate(recording);
  TrialAnalysis a;
  a.recordings_source = recording.source;
  a.targets_source = targets.source;
  a.sampling_rate_hz = recording.header.sampling_rate_hz;
  a.units = recording.header.units;
  a.options = options;
  a.unused_target_rows = unused_target_rows(recording, targets);
  a.trials.reserve(recording.trials.size());
  for (const TrialRecording& t : recording.trials) a.trials.push_back(analyse_trial(t, recording.header, targets, options));
  return a;
}

TrialAnalysis analyse_files(const std::filesystem::path& recordings, const std::filesystem::path& targets,
                            const AnalysisOptions& options, const RecordingReadOptions& read_options) {
  const TargetTable table = read_targets(targets);
  const Recording rec = read_recording(recordings, read_options);
  return analyse_recording(rec, table, options);
}

}  // namespace garrt::motion
