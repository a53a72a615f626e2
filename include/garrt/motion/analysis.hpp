#pragma once
/// @file
/// Per-trial analysis of reach-to-grasp recordings (thesis §5.2.4; docs/motion.md): checks,
/// resampling onto the frame grid, zero-phase filtering, segmentation (onset, peak, offset, hand
/// closure), kinematic measures, and the wrist (M2) pose at hand closure in the target-centred
/// frame. A trial that cannot be analysed is rejected with a status and a sentence saying why;
/// nothing about a trial's contents throws.
///
/// Steps for one trial, each a possible rejection (status code in brackets):
///  1. its rows agree on group, affected side and target [inconsistent_metadata]; the target is in
///     the targets file for this subject [unknown_target];
///  2. the wrist, hand and trunk sensors are present [missing_sensor] with at least one valid
///     sample [recording_failure];
///  3. per sensor, in file order: frames and times strictly increase [time_not_increasing]; each
///     time step matches its frame step at the header's sampling rate within half a frame
///     [sampling_mismatch]; no more than `max_gap_s` of consecutive frames is missing, also at
///     the start and end relative to the other sensors [gap]; no position or orientation moves
///     faster than a hand can between two samples [recording_failure];
///  4. all sensors are put on one frame grid (missing frames filled by linear interpolation of
///     positions and spherical interpolation of orientations) and must be longer than the
///     filter's padding [too_short];
///  5. positions and orientations are low-pass filtered (Butterworth, zero phase); wrist speed and
///     hand angular speed are differentiated; segmentation gives [no_movement],
///     [movement_at_start], [no_offset] and [no_closure] (also when the hand's peak angular speed
///     over onset..offset is below `min_hand_peak_angular_speed_deg_s`: it does not rotate).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/motion/butterworth.hpp"
#include "garrt/motion/detail/format.hpp"
#include "garrt/motion/kinematics.hpp"
#include "garrt/motion/measures.hpp"
#include "garrt/motion/recording.hpp"
#include "garrt/motion/segmentation.hpp"
#include "garrt/motion/smoothness.hpp"
#include "garrt/motion/targets.hpp"
#include "garrt/motion/units.hpp"

namespace garrt::motion {

/// Why a trial was rejected (or that it was not).
enum class TrialStatus {
  accepted,
  inconsistent_metadata,  ///< rows of the trial disagree on group, affected side or target
  unknown_target,         ///< target not in the targets file (for this subject or shared)
  missing_sensor,         ///< a required sensor has no rows
  recording_failure,      ///< a sensor has no valid sample, or jumps faster than a hand can move
  time_not_increasing,    ///< frames or time stamps of a sensor do not strictly increase
  sampling_mismatch,      ///< time steps disagree with the frame numbers at the header's rate
  gap,                    ///< more than max_gap_s of consecutive frames missing
  too_short,              ///< fewer samples than the zero-phase filter needs
  no_movement,            ///< the wrist does not move (peak speed below the minimum, or never above 10 %)
  movement_at_start,      ///< the wrist is already moving at the first sample
  no_offset,              ///< the wrist does not come to rest before the recording ends
  no_closure,             ///< the hand's angular speed never falls below the closure threshold
};

/// Machine-readable name of a status, as written in trials.csv's `reason` column
/// ("accepted", "gap", "no_closure", ...).
inline const char* status_code(TrialStatus s) {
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

/// Settings of the analysis. Physical thresholds are in SI units and converted to the recording's.
struct AnalysisOptions {
  std::string wrist_sensor = "M2";  ///< distal forearm: speed, onset/offset, final pose
  std::string hand_sensor = "M1";   ///< index MCP: hand angular speed, closure
  std::string trunk_sensor = "M5";  ///< sternum: trunk displacement; empty = not required, measure left NaN
  int filter_order = 2;             ///< Butterworth order of one pass (zero phase doubles it)
  double cutoff_hz = 6.0;           ///< thesis §5.2.4
  FiltfiltPadding padding = FiltfiltPadding::scipy;
  MovementOptions movement;         ///< 10 % threshold, minimum durations (min_peak_speed is set from below)
  double min_peak_speed_m_s = 0.05; ///< slower peaks mean "no movement"
  ClosureOptions closure;           ///< 1 % start, +1 % steps, up to 10 %, 1 s after offset
  double min_hand_peak_angular_speed_deg_s = 10.0;  ///< slower hands "do not rotate": no closure
  double max_gap_s = 0.05;          ///< longest run of missing frames that is interpolated
  double max_sensor_speed_m_s = 10.0;       ///< faster jumps between samples are tracker failures
  double max_sensor_angular_speed_deg_s = 5000.0;  ///< same for orientations
  SparcOptions sparc;               ///< reference-code defaults (fc 10 Hz, threshold 0.05, padlevel 4)
  double unit_min_rise_m_s = 0.02;  ///< movement units: 20 mm/s rise and fall
  double unit_min_separation_s = 0.15;
  double peak_min_prominence_m_s = 0.0;  ///< velocity peaks: minimum prominence (0 = every local maximum)
};

/// Event times of a trial, seconds on the recording's clock (NaN when not reached).
struct TrialEvents {
  double onset_s = std::numeric_limits<double>::quiet_NaN();
  double peak_speed_s = std::numeric_limits<double>::quiet_NaN();
  double offset_s = std::numeric_limits<double>::quiet_NaN();
  double closure_s = std::numeric_limits<double>::quiet_NaN();
  double closure_threshold = std::numeric_limits<double>::quiet_NaN();  ///< fraction of peak that found closure
};

/// Kinematic measures of a trial over onset..offset (NaN or −1 when not computed). Lengths in
/// the recording's units, speeds in units per second.
struct TrialMeasures {
  double movement_time_s = std::numeric_limits<double>::quiet_NaN();  ///< offset − onset
  double peak_speed = std::numeric_limits<double>::quiet_NaN();       ///< peak wrist speed
  double time_to_peak_s = std::numeric_limits<double>::quiet_NaN();   ///< peak − onset
  int velocity_peaks = -1;                                            ///< local maxima of the wrist speed
  int movement_units = -1;                                            ///< count_movement_units()
  double sparc = std::numeric_limits<double>::quiet_NaN();
  double ldlj = std::numeric_limits<double>::quiet_NaN();
  double trunk_displacement = std::numeric_limits<double>::quiet_NaN();  ///< max trunk-sensor displacement
  double path_length_ratio = std::numeric_limits<double>::quiet_NaN();   ///< wrist path / straight line
  double hand_peak_angular_speed_deg_s = std::numeric_limits<double>::quiet_NaN();
};

/// The result for one trial.
struct TrialResult {
  std::string subject, group, affected_side, target, trial;
  std::size_t first_line = 0;  ///< first row of the trial in the recordings file
  TrialStatus status = TrialStatus::accepted;
  std::string detail;          ///< why it was rejected (empty when accepted)
  TrialEvents events;
  TrialMeasures measures;
  /// Wrist-sensor pose at hand closure in the target-centred frame (target_T_wrist =
  /// world_T_target⁻¹ · world_T_wrist), orientation with w ≥ 0; set for accepted trials.
  std::optional<geometry::Pose> target_T_wrist;
  bool accepted() const { return status == TrialStatus::accepted; }
};

/// The filtered signals of a trial, for figures (speed profiles with their events).
struct TrialSignals {
  std::vector<double> time_s;                     ///< grid times, recording clock
  std::vector<double> wrist_speed;                ///< units/s
  std::vector<double> hand_angular_speed_deg_s;   ///< deg/s
};

/// Results of all trials of a recording.
struct TrialAnalysis {
  std::string recordings_source;
  std::string targets_source;
  double sampling_rate_hz = 0.0;
  LengthUnit units = LengthUnit::cm;
  AnalysisOptions options;
  std::vector<TrialResult> trials;  ///< in the order of the recordings file

  std::size_t accepted_count() const {
    return static_cast<std::size_t>(std::count_if(trials.begin(), trials.end(), [](const TrialResult& t) { return t.accepted(); }));
  }
};

namespace detail {

/// A sensor resampled onto the frame grid.
struct GridTrack {
  std::vector<Eigen::Vector3d> position;
  std::vector<geometry::Quaternion> orientation;
};

inline geometry::Quaternion slerp(const geometry::Quaternion& a, geometry::Quaternion b, double t) {
  if (a.dot(b) < 0.0) b = -b;
  const double angle = geometry::vector_angle(a, b);
  if (angle < 1e-9) return ((1.0 - t) * a + t * b).normalized();
  const double s = std::sin(angle);
  return ((std::sin((1.0 - t) * angle) / s) * a + (std::sin(t * angle) / s) * b).normalized();
}

/// Where a trial's analysis stopped: status and message.
struct Rejection {
  TrialStatus status = TrialStatus::accepted;
  std::string detail;
  explicit operator bool() const { return status != TrialStatus::accepted; }
};

inline std::string line_ref(std::size_t line) {
  return line == 0 ? std::string() : garrt::detail::concat(" (line ", line, ")");
}

/// Frames from a to b as a double: exact for any realistic count, no signed overflow for any.
inline double frame_step(std::int64_t a, std::int64_t b) { return static_cast<double>(b) - static_cast<double>(a); }

/// Step 3 of the file comment for one sensor.
inline Rejection check_track(const SensorTrack& s, double fs, std::size_t max_gap_frames, double max_step,
                             double max_angle_step, double max_coordinate, LengthUnit units) {
  const double frame_dt = 1.0 / fs;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.position[i].cwiseAbs().maxCoeff() <= max_coordinate)) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " reports a position ", short_number(s.position[i].cwiseAbs().maxCoeff()),
                                    " ", unit_name(units), " from the origin", line_ref(s.line[i]),
                                    ", beyond any tracker's range")};
    }
  }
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
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double df = frame_step(s.frame[i - 1], s.frame[i]);
    const double dt = s.time_s[i] - s.time_s[i - 1];
    if (!(std::abs(dt - df * frame_dt) <= 0.5 * frame_dt)) {
      return {TrialStatus::sampling_mismatch,
              garrt::detail::concat("sensor ", s.name, ": ", short_number(dt), " s between frames ", s.frame[i - 1], " and ",
                                    s.frame[i], line_ref(s.line[i]), ", expected ", short_number(df * frame_dt),
                                    " s at ", short_number(fs), " Hz")};
    }
  }
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double missing = frame_step(s.frame[i - 1], s.frame[i]) - 1.0;
    if (missing > static_cast<double>(max_gap_frames)) {
      return {TrialStatus::gap, garrt::detail::concat("sensor ", s.name, ": ", short_number(missing, 15), " frames (",
                                                     short_number(missing * frame_dt), " s) missing after t = ",
                                                     short_number(s.time_s[i - 1], 6), " s", line_ref(s.line[i - 1]))};
    }
  }
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double dt = frame_step(s.frame[i - 1], s.frame[i]) * frame_dt;
    const double d = (s.position[i] - s.position[i - 1]).norm();
    if (d > max_step * dt) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " jumps ", short_number(d), " ", unit_name(units), " in ",
                                    short_number(dt), " s at t = ", short_number(s.time_s[i], 6), " s",
                                    line_ref(s.line[i]))};
    }
    const double a = geometry::rotation_angle(s.orientation[i], s.orientation[i - 1]);
    if (a > max_angle_step * dt) {
      return {TrialStatus::recording_failure,
              garrt::detail::concat("sensor ", s.name, " turns ", short_number(a * 180.0 / 3.141592653589793), " deg in ",
                                    short_number(dt), " s at t = ", short_number(s.time_s[i], 6), " s",
                                    line_ref(s.line[i]))};
    }
  }
  return {};
}

/// Resamples a checked track onto frames [first, first + n), interpolating missing frames and
/// holding the first/last sample beyond the track's ends.
inline GridTrack resample(const SensorTrack& s, std::int64_t first, std::size_t n) {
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
    g.orientation[k] = slerp(s.orientation[j], s.orientation[j + 1], t);
  }
  return g;
}

inline void check_options(const AnalysisOptions& o) {
  constexpr const char* kWhere = "garrt::motion::analyse_trial";
  check_arg(!o.wrist_sensor.empty() && !o.hand_sensor.empty(), kWhere, "wrist and hand sensor names must be given");
  check_arg(o.max_gap_s >= 0.0 && o.max_gap_s <= 60.0, kWhere, "max_gap_s must lie in [0, 60] s");
  check_arg(o.max_sensor_speed_m_s > 0.0 && o.max_sensor_angular_speed_deg_s > 0.0, kWhere,
            "maximum sensor speeds must be positive");
  check_arg(o.min_peak_speed_m_s >= 0.0 && o.min_hand_peak_angular_speed_deg_s >= 0.0, kWhere,
            "minimum peak speeds must be non-negative");
  check_arg(o.unit_min_rise_m_s > 0.0 && o.unit_min_separation_s >= 0.0 && o.peak_min_prominence_m_s >= 0.0, kWhere,
            "movement-unit and peak parameters must be positive");
}

}  // namespace detail

/// Analyses one trial (steps in the file comment).
/// @param trial the trial's rows, as read by parse_recording().
/// @param header the recording's header (sampling rate, units).
/// @param targets target poses; positions are converted to header.units when the targets file
///        states its units.
/// @param options analysis settings.
/// @param signals if not null, receives the filtered speed profiles (left empty when the trial is
///        rejected before filtering).
/// @return the result; rejected trials carry the events and measures computed before the step that
///         rejected them.
/// @throws InvalidArgument only for invalid options (bad filter order or cut-off, negative
///         durations, empty sensor names), never for the trial's data.
inline TrialResult analyse_trial(const TrialRecording& trial, const RecordingHeader& header, const TargetTable& targets,
                                 const AnalysisOptions& options = {}, TrialSignals* signals = nullptr) {
  detail::check_options(options);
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
  auto reject = [&](TrialStatus status, std::string detail) {
    r.status = status;
    r.detail = std::move(detail);
    return r;
  };

  // 1. Labels and target.
  if (!trial.problem.empty()) return reject(TrialStatus::inconsistent_metadata, trial.problem);
  const geometry::Pose* target_pose = targets.find(trial.subject, trial.target);
  if (target_pose == nullptr) {
    return reject(TrialStatus::unknown_target,
                  garrt::detail::concat("target ", io::quote_for_message(trial.target), " is not in ",
                                        targets.source.empty() ? std::string("the targets") : targets.source,
                                        " for subject ", io::quote_for_message(trial.subject)));
  }
  geometry::Pose world_T_target = *target_pose;
  if (targets.units) world_T_target.position *= unit_factor(*targets.units, header.units);

  // 2. Sensors.
  std::vector<std::string> names{options.wrist_sensor, options.hand_sensor};
  if (!options.trunk_sensor.empty()) names.push_back(options.trunk_sensor);
  std::vector<const SensorTrack*> tracks;
  for (const std::string& name : names) {
    const SensorTrack* s = trial.sensor(name);
    if (s == nullptr) return reject(TrialStatus::missing_sensor, garrt::detail::concat("sensor ", name, " has no rows"));
    tracks.push_back(s);
  }
  for (const SensorTrack* s : tracks) {
    if (s->size() == 0) {
      return reject(TrialStatus::recording_failure,
                    garrt::detail::concat("sensor ", s->name, " has no valid sample (", s->missing,
                                          " rows empty, nan or with a broken quaternion", detail::line_ref(s->first_missing_line),
                                          ")"));
    }
  }

  // 3. Per-sensor checks.
  const auto max_gap_frames = static_cast<std::size_t>(std::floor(options.max_gap_s * fs + 1e-9));
  const double max_step = options.max_sensor_speed_m_s * per_metre;
  const double max_angle_step = options.max_sensor_angular_speed_deg_s * 3.141592653589793 / 180.0;
  // Coordinates beyond 10 km are no tracker's output; rejecting them also keeps the filter's
  // arithmetic far from overflow.
  constexpr double kMaxCoordinateM = 1e4;
  for (const SensorTrack* s : tracks) {
    if (detail::Rejection why =
            detail::check_track(*s, fs, max_gap_frames, max_step, max_angle_step, kMaxCoordinateM * per_metre, header.units)) {
      return reject(why.status, why.detail);
    }
  }
  std::int64_t first = tracks[0]->frame.front(), last = tracks[0]->frame.back();
  for (const SensorTrack* s : tracks) {
    first = std::min(first, s->frame.front());
    last = std::max(last, s->frame.back());
  }
  for (const SensorTrack* s : tracks) {
    const double late = detail::frame_step(first, s->frame.front());
    const double early = detail::frame_step(s->frame.back(), last);
    if (late > static_cast<double>(max_gap_frames) || early > static_cast<double>(max_gap_frames)) {
      const bool starts = late > static_cast<double>(max_gap_frames);
      const double frames = starts ? late : early;
      return reject(TrialStatus::gap,
                    garrt::detail::concat("sensor ", s->name, starts ? " starts " : " ends ", detail::short_number(frames, 15),
                                          " frames (", detail::short_number(frames / fs), " s) ",
                                          starts ? "after" : "before", " the other sensors"));
    }
  }

  // 4. Frame grid.
  const auto n = static_cast<std::size_t>(last - first + 1);
  const std::size_t pad = filtfilt_pad_length(filter.taps(), options.padding);
  if (n <= pad) {
    return reject(TrialStatus::too_short, garrt::detail::concat(n, " frames; the zero-phase filter needs more than ", pad));
  }
  std::vector<detail::GridTrack> grid;
  for (const SensorTrack* s : tracks) grid.push_back(detail::resample(*s, first, n));
  const SensorTrack& wrist_raw = *tracks[0];
  std::vector<double> time(n);
  for (std::size_t k = 0; k < n; ++k) {
    time[k] = wrist_raw.time_s.front() + static_cast<double>(first + static_cast<std::int64_t>(k) - wrist_raw.frame.front()) / fs;
  }

  // 5. Filter, differentiate, segment.
  const std::vector<Eigen::Vector3d> wrist_p = filter_positions(grid[0].position, filter, options.padding);
  const std::vector<geometry::Quaternion> wrist_q = filter_orientations(grid[0].orientation, filter, options.padding);
  const std::vector<geometry::Quaternion> hand_q = filter_orientations(grid[1].orientation, filter, options.padding);
  const std::vector<double> speed = tangential_speed(wrist_p, fs);
  std::vector<double> hand_w = angular_speed(hand_q, fs);
  for (double& w : hand_w) w *= 180.0 / 3.141592653589793;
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
      why = garrt::detail::concat("peak wrist speed ", detail::short_number(ev.peak_speed), " ", unit_name(header.units),
                                  "/s is below ", detail::short_number(movement_options.min_peak_speed), " ",
                                  unit_name(header.units), "/s");
    }
    return reject(TrialStatus::no_movement, why);
  }
  r.events.peak_speed_s = time[ev.peak];
  r.measures.peak_speed = ev.peak_speed;
  if (seg.status == MovementStatus::movement_at_start) return reject(TrialStatus::movement_at_start, seg.detail);
  r.events.onset_s = time[ev.onset];
  r.measures.time_to_peak_s = static_cast<double>(ev.peak - ev.onset) / fs;
  if (seg.status == MovementStatus::no_offset) return reject(TrialStatus::no_offset, seg.detail);
  r.events.offset_s = time[ev.offset];

  // Measures over onset..offset (inclusive).
  const std::size_t b = ev.onset, e = ev.offset + 1;
  TrialMeasures& m = r.measures;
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
  if (!options.trunk_sensor.empty()) {
    const std::vector<Eigen::Vector3d> trunk_p = filter_positions(grid[2].position, filter, options.padding);
    m.trunk_displacement = max_displacement(trunk_p, b, e);
  }

  const ClosureDetection closure = detect_closure(hand_w, ev, fs, options.closure);
  m.hand_peak_angular_speed_deg_s = closure.peak_angular_speed;
  if (!(closure.peak_angular_speed >= options.min_hand_peak_angular_speed_deg_s)) {
    return reject(TrialStatus::no_closure,
                  garrt::detail::concat("the hand does not rotate between onset and offset (peak angular speed ",
                                        detail::short_number(closure.peak_angular_speed), " deg/s, minimum ",
                                        detail::short_number(options.min_hand_peak_angular_speed_deg_s), " deg/s)"));
  }
  if (!closure) {
    return reject(TrialStatus::no_closure,
                  garrt::detail::concat("the hand's angular speed does not fall below ",
                                        detail::short_number(options.closure.max_fraction * 100), " % of its peak (",
                                        detail::short_number(closure.peak_angular_speed), " deg/s) within ",
                                        detail::short_number(options.closure.search_after_offset_s),
                                        " s after the movement offset"));
  }
  r.events.closure_s = time[closure.index];
  r.events.closure_threshold = closure.threshold_fraction;
  const geometry::Pose world_T_wrist{wrist_p[closure.index], wrist_q[closure.index]};
  geometry::Pose target_T_wrist = world_T_target.inverse() * world_T_wrist;
  target_T_wrist.orientation = geometry::canonical(target_T_wrist.orientation.normalized());
  r.target_T_wrist = target_T_wrist;
  r.status = TrialStatus::accepted;
  return r;
}

/// Analyses every trial of a recording, in file order.
/// @throws InvalidArgument for invalid options (see analyse_trial()).
inline TrialAnalysis analyse_recording(const Recording& recording, const TargetTable& targets,
                                       const AnalysisOptions& options = {}) {
  TrialAnalysis a;
  a.recordings_source = recording.source;
  a.targets_source = targets.source;
  a.sampling_rate_hz = recording.header.sampling_rate_hz;
  a.units = recording.header.units;
  a.options = options;
  a.trials.reserve(recording.trials.size());
  for (const TrialRecording& t : recording.trials) a.trials.push_back(analyse_trial(t, recording.header, targets, options));
  return a;
}

/// Reads a recordings file and a targets file and analyses every trial.
/// @throws IoError if a file cannot be read; ParseError if one cannot be parsed (the message names
///         file, line and column); InvalidArgument for invalid options.
inline TrialAnalysis analyse_files(const std::filesystem::path& recordings, const std::filesystem::path& targets,
                                   const AnalysisOptions& options = {}, const RecordingReadOptions& read_options = {}) {
  const TargetTable table = read_targets(targets);
  const Recording rec = read_recording(recordings, read_options);
  return analyse_recording(rec, table, options);
}

}  // namespace garrt::motion
