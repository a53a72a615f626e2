#pragma once
/// @file
/// Targets file: the pose of each reach target in the recording's world (tracker source) frame,
/// which defines the target-centred frame of the final wrist configurations (docs/motion.md,
/// "Targets file"):
///
///     # units: cm
///     subject,target,x,y,z,qw,qx,qy,qz
///     ,NC,0,35,0,1,0,0,0          <- no subject: used for every subject without a row of its own
///     P01,NC,0.4,34.6,0,1,0,0,0   <- subject P01's calibration of target NC
///
/// Columns matched by name: `target`, `x`, `y`, `z` required; `subject` optional (empty or `*`
/// means every subject); orientation optional, as `qw,qx,qy,qz` or Polhemus `az,el,ro` in degrees
/// (identity when absent: the target-centred frame is then the world frame translated to the
/// target, as in the thesis, §5.2.4). `# units:` in the header comment is optional; when given,
/// positions are converted to the recording's units by the analysis; `# angle_units: rad` makes
/// az,el,ro radians. Both are read as in a recordings file (same keys and values, each at most
/// once). Other columns are ignored.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/geometry/pose.hpp"
#include "garrt/motion/units.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// One row of a targets file.
struct TargetEntry {
  std::string subject;             ///< empty: any subject
  std::string target;              ///< target name as used in the recordings' target column
  geometry::Pose world_T_target;   ///< target pose in the world (tracker source) frame
  std::size_t line = 0;            ///< source line (0 if built in code)
};

/// The targets of an experiment, per subject or shared.
struct TargetTable {
  std::string source;               ///< file name used in messages
  std::optional<LengthUnit> units;  ///< unit of the positions, if the file says
  std::vector<TargetEntry> entries;

  /// The pose of `target` for `subject`: the subject's own row if there is one, else the shared
  /// row; nullptr if neither exists.
  const geometry::Pose* find(std::string_view subject, std::string_view target) const;
  /// The row find() takes the pose from, or nullptr.
  const TargetEntry* find_entry(std::string_view subject, std::string_view target) const;
  /// The distinct target names, in file order.
  std::vector<std::string> target_names() const;
};

/// Parses a targets text (format in the file comment).
/// @throws ParseError naming source, line and column:
///   "<source>: empty file: no header row"; "<source>:<line>: missing required column 'target'";
///   "<source>:<line>: incomplete orientation columns: have qw, missing qx";
///   "<source>:<line>: column target: empty"; "<source>:<line>: column y: not a number: 'abc'";
///   "<source>:<line>: columns qw,qx,qy,qz: quaternion length 0.5 is not within 1e-3 of 1";
///   "<source>:<line>: duplicate target 'NC' for subject 'P01' (first on line 4)";
///   "<source>:<line>: unknown units 'furlong' (mm, cm, m, in)";
///   "<source>:<line>: unknown angle units 'grad' (deg, rad)";
///   "<source>:<line>: the units given a second time (first on line 1)" (so the angle units);
///   and the errors of io::parse_csv().
TargetTable parse_targets(std::string_view text, const std::string& source);

/// Reads a targets file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_targets().
TargetTable read_targets(const std::filesystem::path& path);

/// Writes a targets table (`# units:` if known, then subject,target,x,y,z,qw,qx,qy,qz with
/// shortest exact numbers, so that reading it back gives the same doubles).
/// @throws InvalidArgument if a target name is empty or a pose is not finite.
void write_targets(std::ostream& os, const TargetTable& table);

/// Writes a targets table to a file through io::AtomicFile.
/// @throws InvalidArgument as write_targets(std::ostream&, ...); IoError if it cannot be written.
void write_targets(const std::filesystem::path& path, const TargetTable& table);

}  // namespace garrt::motion
