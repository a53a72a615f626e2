#pragma once
/// @file
/// trials.csv of the stroke report (DESIGN.md "Stroke report"; columns in docs/motion.md) and
/// the accepted final wrist poses as a pose table for garrt-fit.
///
/// One row per trial, in recording order: labels, `accepted` (1/0), `reason` (status_code(),
/// empty when accepted), `detail`, event times, measures, and the wrist pose at closure in the
/// target-centred frame (x,y,z,qw,qx,qy,qz, w ≥ 0). Values that were not computed are empty
/// fields. Numbers are written as shortest exact text.

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/io/pose_csv.hpp"
#include "garrt/motion/analysis.hpp"
#include "garrt/motion/detail/format.hpp"
#include "garrt/motion/units.hpp"

namespace garrt::motion {

/// The columns of trials.csv, in order.
inline const std::vector<std::string>& trials_csv_columns() {
  static const std::vector<std::string> columns = {
      "subject",         "group",          "affected_side",       "target",
      "trial",           "accepted",       "reason",              "detail",
      "onset_s",         "peak_speed_s",   "offset_s",            "closure_s",
      "closure_threshold", "movement_time_s", "peak_speed",       "time_to_peak_s",
      "velocity_peaks",  "movement_units", "sparc",               "ldlj",
      "trunk_displacement", "path_length_ratio", "hand_peak_angular_speed_deg_s",
      "x", "y", "z", "qw", "qx", "qy", "qz"};
  return columns;
}

namespace detail {
inline std::string number_or_empty(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }
inline std::string count_or_empty(int v) { return v >= 0 ? std::to_string(v) : std::string(); }
}  // namespace detail

/// Writes trials.csv: a header comment (sources, sampling rate, units, filter), the header row
/// and one row per trial. The stream's state is left for the caller to check.
inline void write_trials_csv(std::ostream& os, const TrialAnalysis& analysis) {
  const char* u = unit_name(analysis.units);
  const AnalysisOptions& o = analysis.options;
  os << "# garrt trials: one row per reach-to-grasp trial (garrt::motion::analyse_recording)\n";
  if (!analysis.recordings_source.empty()) os << "# recordings: " << analysis.recordings_source << '\n';
  if (!analysis.targets_source.empty()) os << "# targets: " << analysis.targets_source << '\n';
  os << "# sampling_rate_hz: " << io::format_double(analysis.sampling_rate_hz) << '\n';
  os << "# units: " << u << " (x, y, z, trunk_displacement), " << u << "/s (peak_speed), s (times), deg/s (angular speed)\n";
  os << "# filter: Butterworth low-pass order " << o.filter_order << ", " << io::format_double(o.cutoff_hz)
     << " Hz, zero phase (filtfilt, " << (o.padding == FiltfiltPadding::scipy ? "scipy" : "MATLAB") << " padding)\n";
  os << "# events: onset/offset at " << io::format_double(o.movement.threshold_fraction * 100)
     << " % of peak wrist speed (" << o.wrist_sensor << "); closure when the hand (" << o.hand_sensor
     << ") angular speed falls below closure_threshold of its peak\n";
  os << "# pose: " << o.wrist_sensor << " at closure in the target-centred frame, quaternion [w, x, y, z] with w >= 0\n";
  io::write_csv_row(os, trials_csv_columns());
  for (const TrialResult& t : analysis.trials) {
    const TrialEvents& e = t.events;
    const TrialMeasures& m = t.measures;
    std::vector<std::string> f = {t.subject,
                                  t.group,
                                  t.affected_side,
                                  t.target,
                                  t.trial,
                                  t.accepted() ? "1" : "0",
                                  t.accepted() ? "" : status_code(t.status),
                                  t.detail,
                                  detail::number_or_empty(e.onset_s),
                                  detail::number_or_empty(e.peak_speed_s),
                                  detail::number_or_empty(e.offset_s),
                                  detail::number_or_empty(e.closure_s),
                                  detail::number_or_empty(e.closure_threshold),
                                  detail::number_or_empty(m.movement_time_s),
                                  detail::number_or_empty(m.peak_speed),
                                  detail::number_or_empty(m.time_to_peak_s),
                                  detail::count_or_empty(m.velocity_peaks),
                                  detail::count_or_empty(m.movement_units),
                                  detail::number_or_empty(m.sparc),
                                  detail::number_or_empty(m.ldlj),
                                  detail::number_or_empty(m.trunk_displacement),
                                  detail::number_or_empty(m.path_length_ratio),
                                  detail::number_or_empty(m.hand_peak_angular_speed_deg_s)};
    for (int k = 0; k < 7; ++k) {
      if (!t.target_T_wrist) {
        f.emplace_back();
      } else {
        f.push_back(io::format_double(k < 3 ? t.target_T_wrist->position[k] : t.target_T_wrist->orientation[k - 3]));
      }
    }
    io::write_csv_row(os, f);
  }
}

/// Writes trials.csv through io::AtomicFile (the file appears only when complete).
/// @throws IoError if the file cannot be created or written.
inline void write_trials_csv(const std::filesystem::path& path, const TrialAnalysis& analysis) {
  io::AtomicFile file(path);
  write_trials_csv(file.stream(), analysis);
  file.commit();
}

/// The final wrist poses of the accepted trials as a pose table (the input of garrt-fit), with the
/// extra columns subject, group, affected_side, target, trial.
/// @param group if not empty, only trials of this group.
inline io::PoseTable accepted_poses(const TrialAnalysis& analysis, const std::string& group = {}) {
  io::PoseTable table;
  table.extra_names = {"subject", "group", "affected_side", "target", "trial"};
  for (const TrialResult& t : analysis.trials) {
    if (!t.accepted() || !t.target_T_wrist) continue;
    if (!group.empty() && t.group != group) continue;
    table.poses.push_back(*t.target_T_wrist);
    table.extra_values.push_back({t.subject, t.group, t.affected_side, t.target, t.trial});
  }
  return table;
}

}  // namespace garrt::motion
