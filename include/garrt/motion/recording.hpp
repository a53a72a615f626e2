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
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/motion/euler.hpp"
#include "garrt/motion/units.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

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
  std::size_t bad_quaternion = 0;                ///< of the missing rows, those with a quaternion not of unit length
  std::size_t first_bad_quaternion_line = 0;     ///< line of the first such row (0 if none)
  double first_bad_quaternion_length = 0.0;      ///< its quaternion's length

  std::size_t size() const { return frame.size(); }
  /// Appends one sample.
  void push_back(std::int64_t f, double t, const Eigen::Vector3d& p, const geometry::Quaternion& q,
                 std::size_t source_line = 0);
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
  const SensorTrack* sensor(std::string_view name) const;
  /// The sensor called `name`, created (empty) if absent.
  SensorTrack& sensor_or_add(std::string_view name);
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
///   "<source>:<line>: column frame: not an integer: '1.5'" (or "out of range (beyond 64-bit
///   integers): '9223372036854775808'");
///   "<source>:<line>: column x: not a number: 'abc'" (parse_double(); empty and "nan" in x..qz
///   mean a missing sample instead); and the quoting errors of io::parse_csv().
Recording parse_recording(std::string_view text, const std::string& source,
                          const RecordingReadOptions& options = {});

/// Reads a recordings file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_recording().
Recording read_recording(const std::filesystem::path& path, const RecordingReadOptions& options = {});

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

/// Appends `value` with `decimals` decimals, trailing zeros and a trailing '.' dropped and "-0"
/// written "0" ("12.50" → "12.5", "3.00" → "3"); decimals < 0: shortest exact text
/// (io::append_double()).
void append_number(std::string& out, double value, int decimals);

/// Writes a recording in the long format: the header comment (sampling_rate_hz, units, then the
/// other header comments), the header row, and for each trial its samples frame by frame (sensors
/// in their order within the trial). The stream's state is left for the caller to check.
/// @throws InvalidArgument if the sampling rate is not positive, a track's vectors differ in
///         length, or a label needed on every row (subject, group, trial, target, sensor) is empty.
void write_recording(std::ostream& os, const Recording& rec, const RecordingWriteOptions& options = {});

/// The two parts of write_recording(std::ostream&, ...), for writing a recording trial by trial
/// (garrt-cohort): the header comment and header row of `rec` (its trials are not written), then
/// the rows of `trials`. @throws InvalidArgument as write_recording().
void write_recording_header(std::ostream& os, const Recording& rec, const RecordingWriteOptions& options = {});
void write_recording_trials(std::ostream& os, const std::vector<TrialRecording>& trials,
                            const RecordingWriteOptions& options = {});

/// Writes a recording to a file through io::AtomicFile (the file appears only when complete).
/// @throws InvalidArgument as write_recording(std::ostream&, ...); IoError if it cannot be written.
void write_recording(const std::filesystem::path& path, const Recording& rec,
                     const RecordingWriteOptions& options = {});

}  // namespace garrt::motion
