#pragma once
/// @file
/// Reach-to-grasp recordings in the long CSV format (docs/motion.md, "Recordings"):
///
///     # sampling_rate_hz: 120
///     # units: cm
///     subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz
///     P01,patient,R,1,NC,M2,0,0,21.53,-7.91,-20.12,0.5,0.5,-0.5,0.5
///
/// One row per trial, sensor and frame. Columns are matched by name, in any order; other columns
/// are ignored. Orientation is either a quaternion (qw,qx,qy,qz, [w, x, y, z]) or Polhemus Euler
/// angles in degrees (az,el,ro; see euler.hpp), detected from the header row. The comment lines
/// above the header give the sampling rate (`sampling_rate_hz`, or `sampling_rate` with an
/// optional "Hz") and the position unit (`units`: mm, cm, m, in); `angle_units: rad` switches
/// Euler angles to radians.
///
/// A trial is the set of rows with one (subject, trial) pair; rows of a trial need not be
/// contiguous. Rows are kept in file order within each sensor (nothing is sorted, so that the
/// analysis can report time that does not increase). A row whose x,y,z or orientation fields
/// are empty or "nan" is a missing sample (a tracker drop-out): it is counted, not stored. So is
/// a quaternion whose length is not within 1e-3 of 1 (0,0,0,0 is what a failed sensor reports).
/// Problems that concern one trial (inconsistent target or group between its rows) are recorded in
/// the trial for the analysis to reject it; only text that cannot be read at all throws.

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/detail/header_comment.hpp"
#include "garrt/motion/euler.hpp"
#include "garrt/motion/units.hpp"

namespace garrt::motion {

/// How orientations are written in a recordings file.
enum class OrientationFormat {
  quaternion,  ///< columns qw,qx,qy,qz
  az_el_ro,    ///< columns az,el,ro (Polhemus Euler angles, degrees unless angle_units: rad)
};

/// What the header comment of a recordings file says.
struct RecordingHeader {
  double sampling_rate_hz = 0.0;                                 ///< > 0
  LengthUnit units = LengthUnit::cm;                             ///< unit of x, y, z
  OrientationFormat orientation = OrientationFormat::quaternion;  ///< as found in the file
  bool angles_in_radians = false;                                ///< Euler angles in radians (angle_units: rad)
  /// Every other "key: value" entry of the header comment, in file order (written back by
  /// write_recording()). Free-text comment lines have an empty key.
  std::vector<std::pair<std::string, std::string>> comments;
};

/// The samples of one sensor in one trial, in file order.
struct SensorTrack {
  std::string name;                              ///< e.g. "M2"
  std::vector<std::int64_t> frame;               ///< frame number of each sample
  std::vector<double> time_s;                    ///< time stamp of each sample, seconds
  std::vector<Eigen::Vector3d> position;         ///< in RecordingHeader::units
  std::vector<geometry::Quaternion> orientation; ///< unit quaternions [w, x, y, z] (as read, sign kept)
  std::vector<std::size_t> line;                 ///< source line of each sample (0 if built in code)
  std::size_t missing = 0;                       ///< rows with empty/nan values or a broken quaternion
  std::size_t first_missing_line = 0;            ///< line of the first such row (0 if none)

  std::size_t size() const { return frame.size(); }
  /// Appends one sample.
  void push_back(std::int64_t f, double t, const Eigen::Vector3d& p, const geometry::Quaternion& q,
                 std::size_t source_line = 0) {
    frame.push_back(f);
    time_s.push_back(t);
    position.push_back(p);
    orientation.push_back(q);
    line.push_back(source_line);
  }
};

/// One trial: its labels and its sensors.
struct TrialRecording {
  std::string subject;
  std::string group;          ///< e.g. "patient", "control"
  std::string affected_side;  ///< e.g. "L", "R"; may be empty (controls)
  std::string trial;          ///< trial label as written (usually a number)
  std::string target;         ///< target name, looked up in the targets file
  std::vector<SensorTrack> sensors;  ///< in order of first appearance
  std::size_t first_line = 0;        ///< line of the trial's first row
  /// Empty, or why the rows of this trial disagree (e.g. two different targets): the analysis
  /// rejects such a trial as "inconsistent_metadata".
  std::string problem;

  /// The sensor called `name`, or nullptr.
  const SensorTrack* sensor(std::string_view name) const {
    for (const SensorTrack& s : sensors) {
      if (s.name == name) return &s;
    }
    return nullptr;
  }
  /// The sensor called `name`, created (empty) if absent.
  SensorTrack& sensor_or_add(std::string_view name) {
    for (SensorTrack& s : sensors) {
      if (s.name == name) return s;
    }
    sensors.emplace_back();
    sensors.back().name = std::string(name);
    return sensors.back();
  }
};

/// A recordings file: header and trials in order of first appearance.
struct Recording {
  std::string source;  ///< file name used in messages
  RecordingHeader header;
  std::vector<TrialRecording> trials;
};

/// Values to use when the header comment does not give them (files exported by other software).
struct RecordingReadOptions {
  std::optional<double> sampling_rate_hz;  ///< used only if the file gives no sampling rate
  std::optional<LengthUnit> units;         ///< used only if the file gives no units
};

namespace detail {

inline constexpr std::string_view kLabelColumns[] = {"subject", "group", "affected_side", "trial", "target", "sensor"};
inline constexpr std::string_view kPositionColumns[] = {"x", "y", "z"};
inline constexpr std::string_view kQuaternionColumns[] = {"qw", "qx", "qy", "qz"};
inline constexpr std::string_view kEulerColumns[] = {"az", "el", "ro"};

/// True for a field that stands for a missing value: empty, or nan in any case.
inline bool is_missing_field(std::string_view f) {
  if (f.empty()) return true;
  if (f.size() != 3) return false;
  auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  return lower(f[0]) == 'n' && lower(f[1]) == 'a' && lower(f[2]) == 'n';
}

inline std::int64_t parse_frame(std::string_view field, const std::string& source, std::size_t line) {
  std::int64_t v = 0;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  const std::from_chars_result r = std::from_chars(first, last, v);
  if (field.empty()) throw ParseError(garrt::detail::concat(source, ":", line, ": column frame: empty"));
  if (r.ec != std::errc() || r.ptr != last || first == last) {
    throw ParseError(garrt::detail::concat(source, ":", line, ": column frame: not an integer: ",
                                           io::quote_for_message(field)));
  }
  return v;
}

/// Reads the sampling rate text "120", "120 Hz", "120hz".
inline double parse_rate(std::string_view value, const std::string& source, std::size_t line) {
  std::string_view v = trim(value);
  if (v.size() >= 2) {
    const std::string_view tail = v.substr(v.size() - 2);
    if ((tail[0] == 'H' || tail[0] == 'h') && (tail[1] == 'z' || tail[1] == 'Z')) v = trim(v.substr(0, v.size() - 2));
  }
  const double rate = io::parse_double(v, source, line, "sampling_rate_hz (header comment)");
  if (!(rate > 0.0 && rate <= 1e6)) {
    throw ParseError(garrt::detail::concat(source, ":", line, ": sampling rate must lie in (0, 1e6] Hz, got ",
                                           io::quote_for_message(value)));
  }
  return rate;
}

}  // namespace detail

/// Parses a recordings text (format in the file comment).
/// @param text the whole file.
/// @param source file name used in messages.
/// @param options sampling rate and units for files whose header comment lacks them.
/// @throws ParseError naming source, line and column:
///   "<source>: empty file: no header row";
///   "<source>: no sampling rate: add a comment line '# sampling_rate_hz: 120' before the header";
///   "<source>: no units: add a comment line '# units: cm' before the header";
///   "<source>:<line>: unknown units 'furlong' (mm, cm, m, in)";
///   "<source>:<line>: missing required column 'time_s'";
///   "<source>:<line>: missing orientation columns: qw,qx,qy,qz or az,el,ro";
///   "<source>:<line>: both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns";
///   "<source>:<line>: duplicate column 'x' (columns 9 and 16)";
///   "<source>:<line>: expected 15 fields, found 14";
///   "<source>:<line>: column subject: empty" (labels other than affected_side must be given);
///   "<source>:<line>: column frame: not an integer: '1.5'";
///   "<source>:<line>: column x: not a number: 'abc'" (parse_double(); empty and "nan" in x..qz
///   mean a missing sample instead); and the quoting errors of io::parse_csv().
inline Recording parse_recording(std::string_view text, const std::string& source,
                                 const RecordingReadOptions& options = {}) {
  Recording rec;
  rec.source = source;
  std::optional<double> rate;
  std::optional<LengthUnit> units;
  std::optional<bool> radians;
  for (const detail::CommentEntry& e : detail::leading_comments(text)) {
    if (e.key == "sampling_rate_hz" || e.key == "sampling_rate" || e.key == "sample_rate_hz" || e.key == "sample_rate") {
      rate = detail::parse_rate(e.value, source, e.line);
    } else if (e.key == "units" || e.key == "position_units" || e.key == "unit") {
      units = parse_length_unit(e.value);
      if (!units) {
        throw ParseError(garrt::detail::concat(source, ":", e.line, ": unknown units ",
                                               io::quote_for_message(e.value), " (mm, cm, m, in)"));
      }
    } else if (e.key == "angle_units" || e.key == "angles") {
      const std::string v = detail::normalise_key(e.value);
      if (v == "deg" || v == "degrees" || v == "degree") {
        radians = false;
      } else if (v == "rad" || v == "radians" || v == "radian") {
        radians = true;
      } else {
        throw ParseError(garrt::detail::concat(source, ":", e.line, ": unknown angle units ",
                                               io::quote_for_message(e.value), " (deg, rad)"));
      }
    } else {
      rec.header.comments.emplace_back(e.key, e.value);
    }
  }
  if (!rate) rate = options.sampling_rate_hz;
  if (!units) units = options.units;

  io::CsvScanner scanner(text, rec.source);
  std::vector<std::string_view> fields;
  std::size_t header_line = 0;
  if (!scanner.next(fields, header_line)) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));
  if (!rate) {
    throw ParseError(garrt::detail::concat(
        source, ": no sampling rate: add a comment line '# sampling_rate_hz: 120' before the header"));
  }
  if (!units) throw ParseError(garrt::detail::concat(source, ": no units: add a comment line '# units: cm' before the header"));
  rec.header.sampling_rate_hz = *rate;
  rec.header.units = *units;
  rec.header.angles_in_radians = radians.value_or(false);

  // Map the header row.
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const std::size_t columns = fields.size();
  auto find_column = [&](std::string_view name) {
    std::size_t found = kNone;
    for (std::size_t c = 0; c < columns; ++c) {
      if (fields[c] == name) {
        if (found != kNone) {
          throw ParseError(garrt::detail::concat(source, ":", header_line, ": duplicate column ",
                                                 io::quote_for_message(name), " (columns ", found + 1, " and ",
                                                 c + 1, ")"));
        }
        found = c;
      }
    }
    return found;
  };
  auto require = [&](std::string_view name) {
    const std::size_t c = find_column(name);
    if (c == kNone) {
      throw ParseError(garrt::detail::concat(source, ":", header_line, ": missing required column '", name, "'"));
    }
    return c;
  };
  std::size_t label_col[6];
  for (std::size_t k = 0; k < 6; ++k) label_col[k] = require(detail::kLabelColumns[k]);
  const std::size_t frame_col = require("frame");
  const std::size_t time_col = require("time_s");
  const std::size_t pos_col[3] = {require("x"), require("y"), require("z")};
  std::size_t quat_col[4];
  std::size_t euler_col[3];
  std::size_t quat_found = 0, euler_found = 0;
  for (std::size_t k = 0; k < 4; ++k) quat_found += (quat_col[k] = find_column(detail::kQuaternionColumns[k])) != kNone;
  for (std::size_t k = 0; k < 3; ++k) euler_found += (euler_col[k] = find_column(detail::kEulerColumns[k])) != kNone;
  if (quat_found == 4 && euler_found == 3) {
    throw ParseError(garrt::detail::concat(source, ":", header_line,
                                           ": both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns"));
  }
  if (quat_found == 4) {
    rec.header.orientation = OrientationFormat::quaternion;
  } else if (euler_found == 3) {
    rec.header.orientation = OrientationFormat::az_el_ro;
  } else if (quat_found > 0) {
    for (std::size_t k = 0; k < 4; ++k) {
      if (quat_col[k] == kNone) require(detail::kQuaternionColumns[k]);
    }
  } else if (euler_found > 0) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (euler_col[k] == kNone) require(detail::kEulerColumns[k]);
    }
  } else {
    throw ParseError(garrt::detail::concat(source, ":", header_line, ": missing orientation columns: qw,qx,qy,qz or az,el,ro"));
  }
  const bool euler = rec.header.orientation == OrientationFormat::az_el_ro;
  const double angle_scale = rec.header.angles_in_radians ? 180.0 / 3.141592653589793 : 1.0;
  for (std::size_t c = 0; c < columns; ++c) {
    if (fields[c].empty()) {
      throw ParseError(garrt::detail::concat(source, ":", header_line, ": column ", c + 1, " has an empty name"));
    }
  }

  // Rows. Trials are found by (subject, trial); the last one is cached since rows of a trial are
  // usually contiguous.
  std::unordered_map<std::string, std::size_t> trial_index;
  std::string key;
  std::size_t last_trial = kNone;
  std::size_t last_sensor = kNone;
  std::size_t line = 0;
  while (scanner.next(fields, line)) {
    if (fields.size() != columns) io::throw_field_count(source, line, columns, fields.size());
    for (std::size_t k = 0; k < 6; ++k) {
      if (k != 2 && fields[label_col[k]].empty()) {
        throw ParseError(garrt::detail::concat(source, ":", line, ": column ", detail::kLabelColumns[k], ": empty"));
      }
    }
    const std::string_view subject = fields[label_col[0]];
    const std::string_view trial_label = fields[label_col[3]];
    const std::string_view sensor_name = fields[label_col[5]];
    if (last_trial == kNone || rec.trials[last_trial].subject != subject || rec.trials[last_trial].trial != trial_label) {
      key.assign(subject);
      key.push_back('\x1f');
      key.append(trial_label);
      const auto [it, inserted] = trial_index.emplace(key, rec.trials.size());
      if (inserted) {
        TrialRecording& t = rec.trials.emplace_back();
        t.subject = std::string(subject);
        t.group = std::string(fields[label_col[1]]);
        t.affected_side = std::string(fields[label_col[2]]);
        t.trial = std::string(trial_label);
        t.target = std::string(fields[label_col[4]]);
        t.first_line = line;
      }
      last_trial = it->second;
      last_sensor = kNone;
    }
    TrialRecording& trial = rec.trials[last_trial];
    if (trial.problem.empty()) {
      constexpr std::size_t kChecked[] = {1, 2, 4};
      const std::string* have[] = {&trial.group, &trial.affected_side, &trial.target};
      for (std::size_t j = 0; j < 3; ++j) {
        const std::string_view now = fields[label_col[kChecked[j]]];
        if (now != *have[j]) {
          trial.problem = garrt::detail::concat("column ", detail::kLabelColumns[kChecked[j]], " is ",
                                                io::quote_for_message(*have[j]), " on line ", trial.first_line,
                                                " but ", io::quote_for_message(now), " on line ", line);
          break;
        }
      }
    }
    if (last_sensor == kNone || trial.sensors[last_sensor].name != sensor_name) {
      last_sensor = kNone;
      for (std::size_t s = 0; s < trial.sensors.size(); ++s) {
        if (trial.sensors[s].name == sensor_name) last_sensor = s;
      }
      if (last_sensor == kNone) {
        trial.sensors.emplace_back().name = std::string(sensor_name);
        last_sensor = trial.sensors.size() - 1;
      }
    }
    SensorTrack& track = trial.sensors[last_sensor];

    const std::int64_t frame = detail::parse_frame(fields[frame_col], source, line);
    const double time = io::parse_double(fields[time_col], source, line, "time_s");
    bool missing = false;
    double v[7] = {};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view f = fields[pos_col[k]];
      if (detail::is_missing_field(f)) {
        missing = true;
      } else {
        v[k] = io::parse_double(f, source, line, detail::kPositionColumns[k]);
      }
    }
    const std::size_t n_orient = euler ? 3 : 4;
    for (std::size_t k = 0; k < n_orient; ++k) {
      const std::size_t c = euler ? euler_col[k] : quat_col[k];
      const std::string_view f = fields[c];
      if (detail::is_missing_field(f)) {
        missing = true;
      } else {
        v[3 + k] = io::parse_double(f, source, line, euler ? detail::kEulerColumns[k] : detail::kQuaternionColumns[k]);
      }
    }
    geometry::Quaternion q;
    if (!missing) {
      if (euler) {
        q = quaternion_from_az_el_ro(v[3] * angle_scale, v[4] * angle_scale, v[5] * angle_scale);
      } else {
        q = geometry::Quaternion(v[3], v[4], v[5], v[6]);
        const double length = q.norm();
        if (!(std::abs(length - 1.0) <= 1e-3)) {
          missing = true;
        } else {
          q /= length;
        }
      }
    }
    if (missing) {
      if (track.missing == 0) track.first_missing_line = line;
      ++track.missing;
      continue;
    }
    track.push_back(frame, time, Eigen::Vector3d(v[0], v[1], v[2]), q, line);
  }
  return rec;
}

/// Reads a recordings file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_recording().
inline Recording read_recording(const std::filesystem::path& path, const RecordingReadOptions& options = {}) {
  const std::string text = io::read_text_file(path);
  return parse_recording(text, path.string(), options);
}

/// Number formatting of write_recording().
struct RecordingWriteOptions {
  /// Orientation columns to write (quaternions are converted to Polhemus angles in degrees).
  OrientationFormat orientation = OrientationFormat::quaternion;
  /// Decimals of x, y, z; negative: shortest exact text (bit-exact round trip).
  int position_decimals = -1;
  /// Decimals of quaternion components or angles; negative: shortest exact text.
  int orientation_decimals = -1;
  /// Decimals of time_s; negative: shortest exact text.
  int time_decimals = -1;
};

namespace detail {

inline void append_number(std::string& out, double value, int decimals) {
  if (decimals < 0) {
    io::append_double(out, value);
    return;
  }
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  std::string_view s(buffer, static_cast<std::size_t>(r.ptr - buffer));
  // Trailing zeros carry no information and take a third of the file: "12.50" → "12.5", "3.00" → "3".
  if (s.find('.') != std::string_view::npos) {
    while (s.back() == '0') s.remove_suffix(1);
    if (s.back() == '.') s.remove_suffix(1);
  }
  if (s == "-0") s = "0";
  out.append(s);
}

}  // namespace detail

/// Writes a recording in the long format: the header comment (sampling_rate_hz, units, then the
/// other header comments), the header row, and for each trial its samples frame by frame (sensors
/// in their order within the trial). The stream's state is left for the caller to check.
/// @throws InvalidArgument if the sampling rate is not positive, a track's vectors differ in
///         length, or a label needed on every row (subject, group, trial, target, sensor) is empty.
inline void write_recording(std::ostream& os, const Recording& rec, const RecordingWriteOptions& options = {}) {
  constexpr const char* kWhere = "garrt::motion::write_recording";
  check_arg(rec.header.sampling_rate_hz > 0.0 && std::isfinite(rec.header.sampling_rate_hz), kWhere,
            "sampling rate must be positive");
  for (const TrialRecording& t : rec.trials) {
    check_arg(!t.subject.empty() && !t.group.empty() && !t.trial.empty() && !t.target.empty(), kWhere, "trial '", t.trial,
              "' of subject '", t.subject, "' has an empty label");
    for (const SensorTrack& s : t.sensors) {
      check_arg(!s.name.empty(), kWhere, "a sensor of trial '", t.trial, "' has no name");
      const std::size_t n = s.frame.size();
      check_arg(s.time_s.size() == n && s.position.size() == n && s.orientation.size() == n, kWhere, "sensor ", s.name,
                " of trial '", t.trial, "' has vectors of different lengths");
    }
  }
  std::string out;
  out += "# sampling_rate_hz: ";
  io::append_double(out, rec.header.sampling_rate_hz);
  out += "\n# units: ";
  out += unit_name(rec.header.units);
  out += '\n';
  const bool euler = options.orientation == OrientationFormat::az_el_ro;
  if (euler) out += "# angle_units: deg\n";
  for (const auto& [k, v] : rec.header.comments) {
    out += "# ";
    if (!k.empty()) {
      out += k;
      out += ": ";
    }
    for (const char c : v) out.push_back(c == '\n' || c == '\r' ? ' ' : c);
    out += '\n';
  }
  out += euler ? "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,az,el,ro\n"
               : "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz\n";
  os.write(out.data(), static_cast<std::streamsize>(out.size()));

  std::string prefix, line;
  for (const TrialRecording& t : rec.trials) {
    // Merge the sensors frame by frame: the next sample is the lowest frame among the tracks'
    // cursors (ties in sensor order), so rows come out as a tracker writes them.
    std::vector<std::size_t> cursor(t.sensors.size(), 0);
    while (true) {
      std::size_t best = t.sensors.size();
      for (std::size_t s = 0; s < t.sensors.size(); ++s) {
        if (cursor[s] >= t.sensors[s].size()) continue;
        if (best == t.sensors.size() || t.sensors[s].frame[cursor[s]] < t.sensors[best].frame[cursor[best]]) best = s;
      }
      if (best == t.sensors.size()) break;
      const SensorTrack& s = t.sensors[best];
      const std::size_t i = cursor[best]++;
      line.clear();
      io::append_csv_field(line, t.subject, true, false);
      for (const std::string* f : {&t.group, &t.affected_side, &t.trial, &t.target, &s.name}) {
        line.push_back(',');
        io::append_csv_field(line, *f, false, false);
      }
      line.push_back(',');
      line += std::to_string(s.frame[i]);
      line.push_back(',');
      detail::append_number(line, s.time_s[i], options.time_decimals);
      for (int k = 0; k < 3; ++k) {
        line.push_back(',');
        detail::append_number(line, s.position[i][k], options.position_decimals);
      }
      if (euler) {
        const EulerAzElRo e = az_el_ro_from_quaternion(s.orientation[i]);
        for (const double a : {e.az, e.el, e.ro}) {
          line.push_back(',');
          detail::append_number(line, a, options.orientation_decimals);
        }
      } else {
        for (int k = 0; k < 4; ++k) {
          line.push_back(',');
          detail::append_number(line, s.orientation[i][k], options.orientation_decimals);
        }
      }
      line.push_back('\n');
      os.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  }
}

/// Writes a recording to a file through io::AtomicFile (the file appears only when complete).
/// @throws InvalidArgument as write_recording(std::ostream&, ...); IoError if it cannot be written.
inline void write_recording(const std::filesystem::path& path, const Recording& rec,
                            const RecordingWriteOptions& options = {}) {
  io::AtomicFile file(path);
  write_recording(file.stream(), rec, options);
  file.commit();
}

}  // namespace garrt::motion
