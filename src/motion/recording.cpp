#include "garrt/motion/recording.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "header_comment.hpp"

namespace garrt::motion {

namespace {

constexpr std::string_view kLabelColumns[] = {"subject", "group", "affected_side", "trial", "target", "sensor"};
constexpr std::string_view kPositionColumns[] = {"x", "y", "z"};
constexpr std::string_view kQuaternionColumns[] = {"qw", "qx", "qy", "qz"};
constexpr std::string_view kEulerColumns[] = {"az", "el", "ro"};
constexpr std::size_t kNone = io::CsvColumns::npos;

/// True for a field that stands for a missing value: empty, or nan in any case.
bool is_missing_field(std::string_view f) {
  if (f.empty()) return true;
  if (f.size() != 3) return false;
  auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  return lower(f[0]) == 'n' && lower(f[1]) == 'a' && lower(f[2]) == 'n';
}

std::int64_t parse_frame(std::string_view field, const std::string& source, std::size_t line) {
  std::int64_t v = 0;
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  const std::from_chars_result r = std::from_chars(first, last, v);
  if (field.empty()) io::throw_column_error(source, line, "frame", "empty");
  if (r.ec == std::errc::result_out_of_range) {
    io::throw_column_error(source, line, "frame", "out of range (beyond 64-bit integers): " + io::quote_for_message(field));
  }
  if (r.ec != std::errc() || r.ptr != last || first == last) {
    io::throw_column_error(source, line, "frame", "not an integer: " + io::quote_for_message(field));
  }
  return v;
}

/// Reads the sampling rate text "120", "120 Hz", "120hz".
double parse_rate(std::string_view value, const std::string& source, std::size_t line) {
  std::string_view v = detail::trim(value);
  if (v.size() >= 2) {
    const std::string_view tail = v.substr(v.size() - 2);
    if ((tail[0] == 'H' || tail[0] == 'h') && (tail[1] == 'z' || tail[1] == 'Z')) v = detail::trim(v.substr(0, v.size() - 2));
  }
  const double rate = io::parse_double(v, source, line, "sampling_rate_hz (header comment)");
  if (!(rate > 0.0 && rate <= 1e6)) {
    throw ParseError(garrt::detail::concat(source, ":", line, ": sampling rate must lie in (0, 1e6] Hz, got ",
                                           io::quote_for_message(value)));
  }
  return rate;
}

/// What the header comment gives (each entry optional).
struct HeaderComment {
  std::optional<double> rate;
  std::optional<LengthUnit> units;
  std::optional<bool> radians;
};

/// Reads the header comment of a recordings text; entries other than rate and units go to
/// header.comments.
HeaderComment read_header_comment(std::string_view text, const std::string& source, RecordingHeader& header) {
  HeaderComment h;
  std::size_t rate_line = 0, units_line = 0, angles_line = 0;
  for (const detail::CommentEntry& e : detail::leading_comments(text)) {
    if (e.key == "sampling_rate_hz" || e.key == "sampling_rate" || e.key == "sample_rate_hz" || e.key == "sample_rate") {
      detail::once(rate_line, e, source, "the sampling rate");
      h.rate = parse_rate(e.value, source, e.line);
    } else if (detail::is_units_key(e.key)) {
      detail::once(units_line, e, source, "the units");
      h.units = detail::parse_units_entry(e, source);
    } else if (detail::is_angle_units_key(e.key)) {
      detail::once(angles_line, e, source, "the angle units");
      h.radians = detail::parse_angle_units_entry(e, source);
    } else {
      header.comments.emplace_back(e.key, e.value);
    }
  }
  return h;
}

/// Where the columns of a recordings file are.
struct RecordingLayout {
  std::size_t columns = 0;
  std::size_t label[6] = {};
  std::size_t frame = 0, time = 0;
  std::size_t position[3] = {};
  std::size_t quaternion[4] = {};
  std::size_t euler[3] = {};
  bool is_euler = false;
  double angle_scale = 1.0;  ///< to degrees
};

/// Maps the header row and sets header.orientation (from the orientation columns found).
RecordingLayout map_header(const io::CsvColumns& columns, RecordingHeader& header) {
  RecordingLayout l;
  l.columns = columns.size();
  for (std::size_t k = 0; k < 6; ++k) l.label[k] = columns.require(kLabelColumns[k]);
  l.frame = columns.require("frame");
  l.time = columns.require("time_s");
  for (std::size_t k = 0; k < 3; ++k) l.position[k] = columns.require(kPositionColumns[k]);
  std::size_t quat_found = 0, euler_found = 0;
  for (std::size_t k = 0; k < 4; ++k) quat_found += (l.quaternion[k] = columns.find(kQuaternionColumns[k])) != kNone;
  for (std::size_t k = 0; k < 3; ++k) euler_found += (l.euler[k] = columns.find(kEulerColumns[k])) != kNone;
  if (quat_found == 4 && euler_found == 3) columns.fail("both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns");
  if (quat_found == 4) {
    header.orientation = OrientationFormat::quaternion;
  } else if (euler_found == 3) {
    header.orientation = OrientationFormat::az_el_ro;
  } else if (quat_found > 0) {
    for (std::size_t k = 0; k < 4; ++k) {
      if (l.quaternion[k] == kNone) columns.require(kQuaternionColumns[k]);
    }
  } else if (euler_found > 0) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (l.euler[k] == kNone) columns.require(kEulerColumns[k]);
    }
  } else {
    columns.fail("missing orientation columns: qw,qx,qy,qz or az,el,ro");
  }
  l.is_euler = header.orientation == OrientationFormat::az_el_ro;
  l.angle_scale = header.angles_in_radians ? kDegPerRad : 1.0;
  columns.check_names(false);
  return l;
}

/// Builds a recording row by row. Trials are found by (subject, trial); the last one is cached
/// since rows of a trial are usually contiguous.
class RecordingBuilder {
 public:
  RecordingBuilder(Recording& rec, const RecordingLayout& layout) : rec_(rec), l_(layout) {}

  void add(const std::vector<std::string_view>& fields, std::size_t line) {
    const std::string& source = rec_.source;
    if (fields.size() != l_.columns) io::throw_field_count(source, line, l_.columns, fields.size());
    for (std::size_t k = 0; k < 6; ++k) {
      if (k != 2 && fields[l_.label[k]].empty()) io::throw_column_error(source, line, kLabelColumns[k], "empty");
    }
    TrialRecording& trial = trial_of(fields, line);
    check_labels(trial, fields, line);
    SensorTrack& track = sensor_of(trial, fields[l_.label[5]]);
    add_sample(track, fields, line);
  }

 private:
  TrialRecording& trial_of(const std::vector<std::string_view>& fields, std::size_t line) {
    const std::string_view subject = fields[l_.label[0]];
    const std::string_view trial_label = fields[l_.label[3]];
    if (last_trial_ == kNone || rec_.trials[last_trial_].subject != subject || rec_.trials[last_trial_].trial != trial_label) {
      key_.assign(subject);
      key_.push_back('\x1f');
      key_.append(trial_label);
      const auto [it, inserted] = trial_index_.emplace(key_, rec_.trials.size());
      if (inserted) {
        TrialRecording& t = rec_.trials.emplace_back();
        t.subject = std::string(subject);
        t.group = std::string(fields[l_.label[1]]);
        t.affected_side = std::string(fields[l_.label[2]]);
        t.trial = std::string(trial_label);
        t.target = std::string(fields[l_.label[4]]);
        t.first_line = line;
      }
      last_trial_ = it->second;
      last_sensor_ = kNone;
    }
    return rec_.trials[last_trial_];
  }

  /// Records the first disagreement of group, affected side or target within a trial.
  void check_labels(TrialRecording& trial, const std::vector<std::string_view>& fields, std::size_t line) const {
    if (!trial.problem.empty()) return;
    constexpr std::size_t kChecked[] = {1, 2, 4};
    const std::string* have[] = {&trial.group, &trial.affected_side, &trial.target};
    for (std::size_t j = 0; j < 3; ++j) {
      const std::string_view now = fields[l_.label[kChecked[j]]];
      if (now != *have[j]) {
        trial.problem = garrt::detail::concat("column ", kLabelColumns[kChecked[j]], " is ", io::quote_for_message(*have[j]),
                                              " on line ", trial.first_line, " but ", io::quote_for_message(now), " on line ",
                                              line);
        break;
      }
    }
  }

  SensorTrack& sensor_of(TrialRecording& trial, std::string_view sensor_name) {
    if (last_sensor_ == kNone || trial.sensors[last_sensor_].name != sensor_name) {
      last_sensor_ = kNone;
      for (std::size_t s = 0; s < trial.sensors.size(); ++s) {
        if (trial.sensors[s].name == sensor_name) last_sensor_ = s;
      }
      if (last_sensor_ == kNone) {
        trial.sensors.emplace_back().name = std::string(sensor_name);
        last_sensor_ = trial.sensors.size() - 1;
      }
    }
    return trial.sensors[last_sensor_];
  }

  void add_sample(SensorTrack& track, const std::vector<std::string_view>& fields, std::size_t line) const {
    const std::string& source = rec_.source;
    const std::int64_t frame = parse_frame(fields[l_.frame], source, line);
    const double time = io::parse_double(fields[l_.time], source, line, "time_s");
    bool missing = false;
    double v[7] = {};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view f = fields[l_.position[k]];
      if (is_missing_field(f)) {
        missing = true;
      } else {
        v[k] = io::parse_double(f, source, line, kPositionColumns[k]);
      }
    }
    const std::size_t n_orient = l_.is_euler ? 3 : 4;
    for (std::size_t k = 0; k < n_orient; ++k) {
      const std::size_t c = l_.is_euler ? l_.euler[k] : l_.quaternion[k];
      const std::string_view f = fields[c];
      if (is_missing_field(f)) {
        missing = true;
      } else {
        v[3 + k] = io::parse_double(f, source, line, l_.is_euler ? kEulerColumns[k] : kQuaternionColumns[k]);
      }
    }
    geometry::Quaternion q;
    if (!missing) {
      if (l_.is_euler) {
        const double s = l_.angle_scale;
        q = quaternion_from_az_el_ro(v[3] * s, v[4] * s, v[5] * s);
      } else {
        q = geometry::Quaternion(v[3], v[4], v[5], v[6]);
        missing = !unit_quaternion(q, track, line);
      }
    }
    if (missing) {
      if (track.missing == 0) track.first_missing_line = line;
      ++track.missing;
      return;
    }
    track.push_back(frame, time, Eigen::Vector3d(v[0], v[1], v[2]), q, line);
  }

  /// Normalises q if its length is within 1e-3 of 1; else counts the row in track.bad_quaternion.
  static bool unit_quaternion(geometry::Quaternion& q, SensorTrack& track, std::size_t line) {
    const double length = q.norm();
    if (std::abs(length - 1.0) <= 1e-3) {
      q /= length;
      return true;
    }
    if (track.bad_quaternion++ == 0) {
      track.first_bad_quaternion_line = line;
      track.first_bad_quaternion_length = length;
    }
    return false;
  }

  Recording& rec_;
  const RecordingLayout& l_;
  std::unordered_map<std::string, std::size_t> trial_index_;
  std::string key_;
  std::size_t last_trial_ = kNone;
  std::size_t last_sensor_ = kNone;
};


void check_writable(const RecordingHeader& header) {
  check_arg(header.sampling_rate_hz > 0.0 && std::isfinite(header.sampling_rate_hz), "garrt::motion::write_recording",
            "sampling rate must be positive");
}

void check_writable(const std::vector<TrialRecording>& trials) {
  constexpr const char* kWhere = "garrt::motion::write_recording";
  for (const TrialRecording& t : trials) {
    check_arg(!t.subject.empty() && !t.group.empty() && !t.trial.empty() && !t.target.empty(), kWhere, "trial '", t.trial,
              "' of subject '", t.subject, "' has an empty label");
    for (const SensorTrack& s : t.sensors) {
      check_arg(!s.name.empty(), kWhere, "a sensor of trial '", t.trial, "' has no name");
      const std::size_t n = s.frame.size();
      check_arg(s.time_s.size() == n && s.position.size() == n && s.orientation.size() == n, kWhere, "sensor ", s.name,
                " of trial '", t.trial, "' has vectors of different lengths");
    }
  }
}

/// The header comment and the header row of write_recording().
std::string recording_preamble(const Recording& rec, bool euler) {
  std::string out;
  out += "# sampling_rate_hz: ";
  io::append_double(out, rec.header.sampling_rate_hz);
  out += "\n# units: ";
  out += unit_name(rec.header.units);
  out += '\n';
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
  return out;
}

/// One sample's row of write_recording(), '\n' included.
void recording_row(std::string& line, const TrialRecording& t, const SensorTrack& s, std::size_t i,
                   const RecordingWriteOptions& options) {
  const bool euler = options.orientation == OrientationFormat::az_el_ro;
  line.clear();
  io::append_csv_field(line, t.subject, true, false);
  for (const std::string* f : {&t.group, &t.affected_side, &t.trial, &t.target, &s.name}) {
    line.push_back(',');
    io::append_csv_field(line, *f, false, false);
  }
  line.push_back(',');
  line += std::to_string(s.frame[i]);
  line.push_back(',');
  append_number(line, s.time_s[i], options.time_decimals);
  for (int k = 0; k < 3; ++k) {
    line.push_back(',');
    append_number(line, s.position[i][k], options.position_decimals);
  }
  if (euler) {
    const EulerAzElRo e = az_el_ro_from_quaternion(s.orientation[i]);
    for (const double a : {e.az, e.el, e.ro}) {
      line.push_back(',');
      append_number(line, a, options.orientation_decimals);
    }
  } else {
    for (int k = 0; k < 4; ++k) {
      line.push_back(',');
      append_number(line, s.orientation[i][k], options.orientation_decimals);
    }
  }
  line.push_back('\n');
}

}  // namespace

void append_number(std::string& out, double value, int decimals) {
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

void SensorTrack::push_back(std::int64_t f, double t, const Eigen::Vector3d& p, const geometry::Quaternion& q,
                            std::size_t source_line) {
  frame.push_back(f);
  time_s.push_back(t);
  position.push_back(p);
  orientation.push_back(q);
  line.push_back(source_line);
}

const SensorTrack* TrialRecording::sensor(std::string_view name) const {
  for (const SensorTrack& s : sensors) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

SensorTrack& TrialRecording::sensor_or_add(std::string_view name) {
  for (SensorTrack& s : sensors) {
    if (s.name == name) return s;
  }
  sensors.emplace_back();
  sensors.back().name = std::string(name);
  return sensors.back();
}

Recording parse_recording(std::string_view text, const std::string& source, const RecordingReadOptions& options) {
  Recording rec;
  rec.source = source;
  HeaderComment comment = read_header_comment(text, source, rec.header);
  if (!comment.rate) comment.rate = options.sampling_rate_hz;
  if (!comment.units) comment.units = options.units;

  io::CsvScanner scanner(text, rec.source);
  std::vector<std::string_view> fields;
  std::size_t line = 0;
  if (!scanner.next(fields, line)) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));
  if (!comment.rate) {
    throw ParseError(garrt::detail::concat(
        source, ": no sampling rate: add a comment line '# sampling_rate_hz: 120' before the header"));
  }
  if (!comment.units) {
    throw ParseError(garrt::detail::concat(source, ": no units: add a comment line '# units: cm' before the header"));
  }
  rec.header.sampling_rate_hz = *comment.rate;
  rec.header.units = *comment.units;
  rec.header.angles_in_radians = comment.radians.value_or(false);

  const RecordingLayout layout = map_header(io::CsvColumns(fields, source, line), rec.header);
  RecordingBuilder builder(rec, layout);
  while (scanner.next(fields, line)) builder.add(fields, line);
  return rec;
}

Recording read_recording(const std::filesystem::path& path, const RecordingReadOptions& options) {
  const std::string text = io::read_text_file(path);
  return parse_recording(text, path.string(), options);
}

void write_recording_header(std::ostream& os, const Recording& rec, const RecordingWriteOptions& options) {
  check_writable(rec.header);
  const std::string preamble = recording_preamble(rec, options.orientation == OrientationFormat::az_el_ro);
  os.write(preamble.data(), static_cast<std::streamsize>(preamble.size()));
}

void write_recording_trials(std::ostream& os, const std::vector<TrialRecording>& trials,
                            const RecordingWriteOptions& options) {
  check_writable(trials);
  std::string line;
  for (const TrialRecording& t : trials) {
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
      recording_row(line, t, t.sensors[best], cursor[best]++, options);
      os.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  }
}

void write_recording(std::ostream& os, const Recording& rec, const RecordingWriteOptions& options) {
  check_writable(rec.trials);  // every trial checked before a byte is written
  write_recording_header(os, rec, options);
  write_recording_trials(os, rec.trials, options);
}

void write_recording(const std::filesystem::path& path, const Recording& rec, const RecordingWriteOptions& options) {
  io::AtomicFile file(path);
  write_recording(file.stream(), rec, options);
  file.commit();
}

}  // namespace garrt::motion
