#include "garrt/motion/trials_csv.hpp"

#include <cmath>

#include "csv_fields.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::motion {

namespace detail {

std::string number_or_empty(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }
std::string count_or_empty(int v) { return v >= 0 ? std::to_string(v) : std::string(); }

}  // namespace detail

const std::vector<std::string>& trials_csv_columns() {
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

void write_trials_csv(std::ostream& os, const TrialAnalysis& analysis) {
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

void write_trials_csv(const std::filesystem::path& path, const TrialAnalysis& analysis) {
  io::AtomicFile file(path);
  write_trials_csv(file.stream(), analysis);
  file.commit();
}

io::PoseTable accepted_poses(const TrialAnalysis& analysis, const std::string& group) {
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
