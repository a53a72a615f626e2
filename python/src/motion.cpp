// garrt::motion from Python: the per-trial analysis of reach-to-grasp recordings.

#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "common.hpp"
#include "garrt/error.hpp"
#include "garrt/motion/analysis.hpp"
#include "garrt/motion/trials_csv.hpp"

namespace garrt::python {

namespace {

motion::AnalysisOptions analysis_options(Options& in) {
  motion::AnalysisOptions o;
  in.get("wrist_sensor", o.wrist_sensor);
  in.get("hand_sensor", o.hand_sensor);
  in.get("trunk_sensor", o.trunk_sensor);
  in.get("filter_order", o.filter_order);
  in.get("cutoff_hz", o.cutoff_hz);
  in.get("min_peak_speed", o.min_peak_speed_m_s);
  in.get("max_gap", o.max_gap_s);
  return o;
}

/// A message of the analysis's option checks with analyse's names: "garrt::motion::analyse_trial:
/// max_gap_s must lie in [0, 60] s" is "garrt.motion.analyse: max_gap must lie in [0, 60] s".
std::string analyse_names(std::string message) {
  const std::string where = "garrt::motion::analyse_trial: ";
  if (message.compare(0, where.size(), where) != 0) return message;
  static const std::vector<std::pair<std::string, std::string>> kFields = {
      {"max_gap_s", "max_gap"}, {"min_peak_speed_m_s", "min_peak_speed"}};
  return python_names_in("garrt.motion.analyse: " + message.substr(where.size()), kFields, '_');
}

/// The trials table (trials.csv text) and the accepted final poses with their extra columns.
py::dict analyse(const std::string& recordings, const std::string& targets, py::dict kwargs) {
  Options in(std::move(kwargs), "garrt.motion.analyse");
  const motion::AnalysisOptions o = analysis_options(in);
  motion::RecordingReadOptions read;
  std::optional<double> rate;
  std::string units;
  in.get("sampling_rate", rate);
  in.get("units", units);
  in.finish();
  // Used only for a file whose header lacks a rate: a bad one was ignored for the others.
  if (rate && !(std::isfinite(*rate) && *rate > 0.0))
    in.fail("sampling_rate", detail::concat("must be a finite number > 0 (Hz), got ", *rate));
  read.sampling_rate_hz = rate;
  if (!units.empty()) {
    read.units = motion::parse_length_unit(units);
    if (!read.units) in.fail("units", "unknown length unit '" + units + "' (m, cm or mm)");
  }
  motion::TrialAnalysis a;
  try {
    GilReleased release;
    a = motion::analyse_files(recordings, targets, o, read);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(analyse_names(e.what()));
  }
  std::ostringstream csv;
  motion::write_trials_csv(csv, a);
  const io::PoseTable poses = motion::accepted_poses(a);
  py::dict out;
  out["trials_csv"] = csv.str();
  out["poses"] = poses_to_array(poses.poses);
  out["pose_columns"] = poses.extra_names;
  out["pose_values"] = poses.extra_values;
  out["units"] = std::string(motion::unit_name(a.units));
  out["accepted"] = a.accepted_count();
  return out;
}

}  // namespace

void bind_motion(py::module_& m) {
  m.def("analyse_motion", &analyse, py::arg("recordings"), py::arg("targets"), py::arg("options"));
}

}  // namespace garrt::python
