#pragma once
/// @file
/// Grasp / pose CSV files (docs/formats.md, "Grasp / pose CSV"): one wrist pose per row, columns
/// x,y,z (position) and qw,qx,qy,qz (orientation, [w, x, y, z]) in any order, an optional grade
/// `quality` in [0, 1], and any other columns (`type`, ...) carried through as text.
///
/// Invariant of a table read from a file: every orientation is unit length to within 1e-14
/// (inputs within 1e-3 of unit length are normalised; q and −q are both kept as given, never
/// canonicalised). Writing a table and reading it back gives bit-identical numbers.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::io {

/// Poses with their optional grade and the other columns of a pose CSV file.
struct PoseTable {
  std::vector<geometry::Pose> poses;                   ///< one per row
  std::vector<double> quality;                         ///< empty when the file has no quality column
  std::vector<std::string> extra_names;                ///< every other column (type included), input order
  std::vector<std::vector<std::string>> extra_values;  ///< [row][extra column], text as read
  std::vector<std::size_t> lines;                      ///< source line of each row (empty if built in code)
  /// A graded table with no rows still has a quality column: the writer writes it when this is
  /// set (the reader sets it from the header), so an empty graspability map keeps its header.
  bool quality_column = false;

  /// Number of rows.
  std::size_t size() const { return poses.size(); }
  /// True when there is a quality value per row (a file with a quality column and no rows has none).
  bool has_quality() const { return !quality.empty(); }
  /// Index of an extra column by name (exact, case-sensitive), or std::nullopt.
  std::optional<std::size_t> extra_index(std::string_view name) const;
};

/// Quaternions whose length is within this of 1 are normalised on read; others are an error.
inline constexpr double kQuaternionLengthTolerance = 1e-3;

/// The orientation rule of the reader, for poses that come from elsewhere (arrays, other formats):
/// false when |q| is not within kQuaternionLengthTolerance of 1 (q is left as it is); otherwise q
/// is divided by its length unless that is within 1e-14 of 1 (normalising an already normalised
/// quaternion must not change it, or write∘read would not be the identity), and true.
bool normalise_orientation(geometry::Quaternion& q);

/// Parses a grasp / pose CSV text.
///
/// Columns are matched by name (exact, case-sensitive) in any order; x,y,z,qw,qx,qy,qz are
/// required, `quality` is optional and must lie in [0, 1], every other column is kept as text in
/// extra_names / extra_values. A header with no rows gives an empty table. Orientations whose
/// length is within 1e-3 of 1 are normalised.
/// @param text the whole file contents.
/// @param source file name used in messages.
/// @throws ParseError, the message naming source, line and column:
///   "<source>: empty file: no header row";
///   "<source>:<line>: missing required column 'qw'";
///   "<source>:<line>: duplicate column 'x' (columns 1 and 8)";
///   "<source>:<line>: column 3 has an empty name";
///   "<source>:<line>: expected N fields, found M";
///   "<source>:<line>: column qx: not a number: 'abc'" / "not finite: 'nan'" / "empty"
///   (see parse_double());
///   "<source>:<line>: column quality: not in [0, 1]: '1.5'";
///   "<source>:<line>: columns qw,qx,qy,qz: quaternion length 0.5 is not within 1e-3 of 1";
///   and the quoting errors of parse_csv().
PoseTable parse_pose_csv(std::string_view text, const std::string& source);

/// Reads a grasp / pose CSV file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_pose_csv().
PoseTable read_pose_csv(const std::filesystem::path& path);

/// Writes a pose table: header x,y,z,qw,qx,qy,qz[,quality],extras..., numbers by format_double()
/// (shortest exact text, so reading the file back gives the same doubles bit for bit), extras
/// quoted where needed. Orientations are written as stored (not normalised or canonicalised).
/// The stream's state is left for the caller to check.
/// @throws InvalidArgument if the table is inconsistent (quality or extras not one per pose, extra
///         names empty, duplicated or clashing with x..qz/quality), holds a non-finite number or a
///         quality outside [0, 1].
void write_pose_csv(std::ostream& os, const PoseTable& table);

/// Writes a pose table to a file through AtomicFile: the file appears only when complete.
/// @throws InvalidArgument as write_pose_csv(std::ostream&, ...); IoError if the file cannot be
///         created or written.
void write_pose_csv(const std::filesystem::path& path, const PoseTable& table);

}  // namespace garrt::io
