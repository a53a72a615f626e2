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
///  3. per sensor, in file order: frames and times strictly increase [time_not_increasing]; the
///     time stamps' overall rate is the header's within 1 % (the span within a frame for tracks
///     under 100 frames) and each stamp lies within half a frame of the line fitted to them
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

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "garrt/geometry/pose.hpp"
#include "garrt/motion/butterworth.hpp"
#include "garrt/motion/recording.hpp"
#include "garrt/motion/segmentation.hpp"
#include "garrt/motion/smoothness.hpp"
#include "garrt/motion/targets.hpp"
#include "garrt/motion/units.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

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
const char* status_code(TrialStatus s);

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

/// Event times of a trial, seconds: grid times, the wrist sensor's first time stamp plus the
/// frames since its first frame at the header's rate (docs/motion.md; NaN when not reached).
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
  std::vector<double> time_s;                     ///< grid times (as TrialEvents)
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
  /// The per-subject rows of the targets file that no trial looks up (its subject or target is not
  /// in the recordings: a subject spelt "P1" there and "P01" in the recordings leaves the trials of
  /// P01 on the shared row), in file order. Shared rows are defaults and never listed.
  std::vector<TargetEntry> unused_target_rows;

  /// Number of accepted trials.
  std::size_t accepted_count() const;
};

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
///         durations, empty sensor names, one sensor named for two roles), never for the trial's
///         data.
TrialResult analyse_trial(const TrialRecording& trial, const RecordingHeader& header, const TargetTable& targets,
                          const AnalysisOptions& options = {}, TrialSignals* signals = nullptr);

/// Analyses every trial of a recording, in file order; also lists the targets' per-subject rows no
/// trial uses (TrialAnalysis::unused_target_rows).
/// @throws InvalidArgument for invalid options (see analyse_trial()).
/// @throws ParseError naming recording.source when the header's sampling rate is too low for the
///         filter, or when the time stamps contradict it: more than half of the sensor tracks show
///         a rate more than 1 % from it ("rec.csv: the header's sampling rate, 150 Hz, disagrees with
///         the time stamps, which show 120 Hz (...)"); the file, not a trial, is then wrong.
TrialAnalysis analyse_recording(const Recording& recording, const TargetTable& targets,
                                const AnalysisOptions& options = {});

/// Reads a recordings file and a targets file and analyses every trial.
/// @throws IoError if a file cannot be read; ParseError if one cannot be parsed (the message names
///         file, line and column); InvalidArgument for invalid options.
TrialAnalysis analyse_files(const std::filesystem::path& recordings, const std::filesystem::path& targets,
                            const AnalysisOptions& options = {}, const RecordingReadOptions& read_options = {});

}  // namespace garrt::motion
