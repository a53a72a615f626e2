#pragma once
/// @file
/// Grasp / pose CSV files (docs/formats.md, "Grasp / pose CSV"): one wrist pose per row, columns
/// x,y,z (position) and qw,qx,qy,qz (orientation, [w, x, y, z]) in any order, an optional grade
/// `quality` in [0, 1], and any other columns (`type`, ...) carried through as text.
///
/// Invariant of a table read from a file: every orientation is unit length to within 1e-14
/// (inputs within 1e-3 of unit length are normalised; q and −q are both kept as given, never
/// canonicalised). Writing a table and reading it back gives bit-identical numbers.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_map>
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

  /// Number of rows.
  std::size_t size() const { return poses.size(); }
  /// True when there is a quality value per row (a file with a quality column and no rows has none).
  bool has_quality() const { return !quality.empty(); }
  /// Index of an extra column by name (exact, case-sensitive), or std::nullopt.
  std::optional<std::size_t> extra_index(std::string_view name) const {
    for (std::size_t i = 0; i < extra_names.size(); ++i) {
      if (extra_names[i] == name) return i;
    }
    return std::nullopt;
  }
};

/// Quaternions whose length is within this of 1 are normalised on read; others are an error.
inline constexpr double kQuaternionLengthTolerance = 1e-3;

namespace detail {

/// The required columns, in output order: x, y, z, qw, qx, qy, qz.
inline constexpr std::array<std::string_view, 7> kPoseColumns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
inline constexpr std::string_view kQualityColumn = "quality";

/// Lengths closer to 1 than this are left alone: dividing by them would change the last bits, and
/// normalising an already normalised quaternion must not, or write∘read would not be the identity.
/// 1e-14 is about 45 ulp, well above the ≤ 4 ulp error of a quaternion divided by its length.
inline constexpr double kRenormaliseThreshold = 1e-14;

/// "%g"-style text with 6 significant digits, locale independent, for messages.
inline std::string format_short(double value) {
  std::array<char, 32> buffer{};
  const auto result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general, 6);
  return std::string(buffer.data(), result.ptr);
}

/// Checks the shape of a table built in code before it is written.
inline void check_pose_table(const PoseTable& table) {
  constexpr const char* kWhere = "garrt::io::write_pose_csv";
  const std::size_t n = table.poses.size();
  check_arg(table.quality.empty() || table.quality.size() == n, kWhere, "quality has ", table.quality.size(),
            " values for ", n, " poses");
  check_arg(table.extra_values.size() == n || (table.extra_names.empty() && table.extra_values.empty()), kWhere,
            "extra_values has ", table.extra_values.size(), " rows for ", n, " poses");
  for (std::size_t r = 0; r < table.extra_values.size(); ++r) {
    check_arg(table.extra_values[r].size() == table.extra_names.size(), kWhere, "extra_values row ", r, " has ",
              table.extra_values[r].size(), " values for ", table.extra_names.size(), " extra columns");
  }
  for (std::size_t i = 0; i < table.extra_names.size(); ++i) {
    const std::string& name = table.extra_names[i];
    check_arg(!name.empty(), kWhere, "extra column ", i, " has an empty name");
    check_arg(name != kQualityColumn, kWhere, "extra column '", name, "' clashes with the quality column");
    for (std::string_view required : kPoseColumns) {
      check_arg(name != required, kWhere, "extra column '", name, "' clashes with a pose column");
    }
    for (std::size_t j = 0; j < i; ++j) {
      check_arg(table.extra_names[j] != name, kWhere, "duplicate extra column '", name, "'");
    }
  }
  for (std::size_t r = 0; r < n; ++r) {
    const geometry::Pose& p = table.poses[r];
    check_arg(p.position.allFinite() && p.orientation.allFinite(), kWhere, "pose ", r, " is not finite");
    if (!table.quality.empty()) {
      const double q = table.quality[r];
      check_arg(q >= 0.0 && q <= 1.0, kWhere, "quality ", r, " is ", q, ", not in [0, 1]");
    }
  }
}

}  // namespace detail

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
inline PoseTable parse_pose_csv(std::string_view text, const std::string& source) {
  detail::CsvScanner scanner(text, source);
  std::vector<std::string_view> fields;
  std::size_t header_line = 0;
  if (!scanner.next(fields, header_line)) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));

  // Map the header: column index of each required column, of quality, and of the extras.
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const std::size_t columns = fields.size();
  std::array<std::size_t, 7> pose_index;
  pose_index.fill(kNone);
  std::size_t quality_index = kNone;
  std::vector<std::size_t> extra_indices;
  PoseTable table;
  std::unordered_map<std::string_view, std::size_t> seen;
  seen.reserve(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    const std::string_view name = fields[c];
    if (name.empty()) {
      throw ParseError(garrt::detail::concat(source, ":", header_line, ": column ", c + 1, " has an empty name"));
    }
    // The views stay valid while the header record is processed; names kept are copied.
    const auto [it, inserted] = seen.emplace(name, c);
    if (!inserted) {
      throw ParseError(garrt::detail::concat(source, ":", header_line, ": duplicate column ", detail::quote_for_message(name), " (columns ",
                                             it->second + 1, " and ", c + 1, ")"));
    }
    bool known = false;
    for (std::size_t k = 0; k < detail::kPoseColumns.size(); ++k) {
      if (name == detail::kPoseColumns[k]) {
        pose_index[k] = c;
        known = true;
      }
    }
    if (name == detail::kQualityColumn) {
      quality_index = c;
      known = true;
    }
    if (!known) {
      extra_indices.push_back(c);
      table.extra_names.emplace_back(name);
    }
  }
  for (std::size_t k = 0; k < detail::kPoseColumns.size(); ++k) {
    if (pose_index[k] == kNone) {
      throw ParseError(garrt::detail::concat(source, ":", header_line, ": missing required column '",
                                             detail::kPoseColumns[k], "'"));
    }
  }
  // The header views may point into scanner storage that the next record reuses: drop them.
  seen.clear();

  // Reserving avoids regrowing the vectors on large files. A row takes one line at least and 14
  // bytes at least ("0,0,0,1,0,0,0\n"), which bounds the reservation for a file of blank lines.
  const std::size_t max_rows =
      std::min(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1, text.size() / 14 + 1);
  table.poses.reserve(max_rows);
  table.lines.reserve(max_rows);
  if (quality_index != kNone) table.quality.reserve(max_rows);
  if (!extra_indices.empty()) table.extra_values.reserve(max_rows);

  std::size_t line = 0;
  std::array<double, 7> v{};
  while (scanner.next(fields, line)) {
    if (fields.size() != columns) detail::throw_field_count(source, line, columns, fields.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = parse_double(fields[pose_index[k]], source, line, detail::kPoseColumns[k]);
    }
    geometry::Pose pose;
    pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
    geometry::Quaternion q(v[3], v[4], v[5], v[6]);
    const double length = q.norm();
    if (!(std::abs(length - 1.0) <= kQuaternionLengthTolerance)) {
      throw ParseError(garrt::detail::concat(source, ":", line, ": columns qw,qx,qy,qz: quaternion length ",
                                             detail::format_short(length), " is not within 1e-3 of 1"));
    }
    if (std::abs(length - 1.0) > detail::kRenormaliseThreshold) q /= length;
    pose.orientation = q;
    if (quality_index != kNone) {
      const std::string_view text_q = fields[quality_index];
      const double quality = parse_double(text_q, source, line, detail::kQualityColumn);
      if (!(quality >= 0.0 && quality <= 1.0)) {
        throw ParseError(garrt::detail::concat(source, ":", line, ": column quality: not in [0, 1]: ",
                                               detail::quote_for_message(text_q)));
      }
      table.quality.push_back(quality);
    }
    if (!extra_indices.empty()) {
      std::vector<std::string>& extras = table.extra_values.emplace_back();
      extras.reserve(extra_indices.size());
      for (const std::size_t c : extra_indices) extras.emplace_back(fields[c]);
    }
    table.poses.push_back(pose);
    table.lines.push_back(line);
  }
  return table;
}

/// Reads a grasp / pose CSV file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_pose_csv().
inline PoseTable read_pose_csv(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  return parse_pose_csv(text, path.string());
}

/// Writes a pose table: header x,y,z,qw,qx,qy,qz[,quality],extras..., numbers by format_double()
/// (shortest exact text, so reading the file back gives the same doubles bit for bit), extras
/// quoted where needed. Orientations are written as stored (not normalised or canonicalised).
/// The stream's state is left for the caller to check.
/// @throws InvalidArgument if the table is inconsistent (quality or extras not one per pose, extra
///         names empty, duplicated or clashing with x..qz/quality), holds a non-finite number or a
///         quality outside [0, 1].
inline void write_pose_csv(std::ostream& os, const PoseTable& table) {
  detail::check_pose_table(table);
  const bool quality = table.has_quality();
  std::vector<std::string> fields;
  fields.reserve(detail::kPoseColumns.size() + 1 + table.extra_names.size());
  for (std::string_view name : detail::kPoseColumns) fields.emplace_back(name);
  if (quality) fields.emplace_back(detail::kQualityColumn);
  fields.insert(fields.end(), table.extra_names.begin(), table.extra_names.end());
  write_csv_row(os, fields);
  // One buffer per row, reused: no allocation per number (this writes 100,000-row files).
  std::string line;
  for (std::size_t r = 0; r < table.size(); ++r) {
    const geometry::Pose& p = table.poses[r];
    line.clear();
    for (int k = 0; k < 3; ++k) {
      detail::append_double(line, p.position[k]);
      line.push_back(',');
    }
    for (int k = 0; k < 4; ++k) {
      detail::append_double(line, p.orientation[k]);
      if (k < 3) line.push_back(',');
    }
    if (quality) {
      line.push_back(',');
      detail::append_double(line, table.quality[r]);
    }
    if (!table.extra_names.empty()) {
      for (const std::string& e : table.extra_values[r]) {
        line.push_back(',');
        detail::append_csv_field(line, e, false, false);
      }
    }
    line.push_back('\n');
    os.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

/// Writes a pose table to a file through AtomicFile: the file appears only when complete.
/// @throws InvalidArgument as write_pose_csv(std::ostream&, ...); IoError if the file cannot be
///         created or written.
inline void write_pose_csv(const std::filesystem::path& path, const PoseTable& table) {
  detail::check_pose_table(table);  // before creating anything
  AtomicFile file(path);
  write_pose_csv(file.stream(), table);
  file.commit();
}

}  // namespace garrt::io
