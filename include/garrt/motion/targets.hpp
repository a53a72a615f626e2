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
/// positions are converted to the recording's units by the analysis. Other columns are ignored.

#include <Eigen/Core>
#include <cmath>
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
#include "garrt/motion/detail/format.hpp"
#include "garrt/motion/detail/header_comment.hpp"
#include "garrt/motion/euler.hpp"
#include "garrt/motion/units.hpp"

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
  const geometry::Pose* find(std::string_view subject, std::string_view target) const {
    const geometry::Pose* shared = nullptr;
    for (const TargetEntry& e : entries) {
      if (e.target != target) continue;
      if (e.subject == subject) return &e.world_T_target;
      if (e.subject.empty()) shared = &e.world_T_target;
    }
    return shared;
  }
  /// The distinct target names, in file order.
  std::vector<std::string> target_names() const {
    std::vector<std::string> names;
    for (const TargetEntry& e : entries) {
      bool seen = false;
      for (const std::string& n : names) seen = seen || n == e.target;
      if (!seen) names.push_back(e.target);
    }
    return names;
  }
};

/// Parses a targets text (format in the file comment).
/// @throws ParseError naming source, line and column:
///   "<source>: empty file: no header row"; "<source>:<line>: missing required column 'target'";
///   "<source>:<line>: incomplete orientation columns: have qw, missing qx";
///   "<source>:<line>: column target: empty"; "<source>:<line>: column y: not a number: 'abc'";
///   "<source>:<line>: columns qw,qx,qy,qz: quaternion length 0.5 is not within 1e-3 of 1";
///   "<source>:<line>: duplicate target 'NC' for subject 'P01' (first on line 4)";
///   "<source>:<line>: unknown units 'furlong' (mm, cm, m, in)"; and the errors of io::parse_csv().
inline TargetTable parse_targets(std::string_view text, const std::string& source) {
  TargetTable table;
  table.source = source;
  for (const detail::CommentEntry& e : detail::leading_comments(text)) {
    if (e.key == "units" || e.key == "position_units" || e.key == "unit") {
      table.units = parse_length_unit(e.value);
      if (!table.units) {
        throw ParseError(garrt::detail::concat(source, ":", e.line, ": unknown units ",
                                               io::quote_for_message(e.value), " (mm, cm, m, in)"));
      }
    }
  }
  const io::CsvTable csv = io::parse_csv(text, source);
  if (csv.header.empty()) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  auto find = [&](std::string_view name) {
    std::size_t found = kNone;
    for (std::size_t c = 0; c < csv.header.size(); ++c) {
      if (csv.header[c] == name) {
        if (found != kNone) {
          throw ParseError(garrt::detail::concat(source, ":", csv.header_line, ": duplicate column ",
                                                 io::quote_for_message(name), " (columns ", found + 1, " and ",
                                                 c + 1, ")"));
        }
        found = c;
      }
    }
    return found;
  };
  auto require = [&](std::string_view name) {
    const std::size_t c = find(name);
    if (c == kNone) {
      throw ParseError(garrt::detail::concat(source, ":", csv.header_line, ": missing required column '", name, "'"));
    }
    return c;
  };
  const std::size_t target_col = require("target");
  const std::size_t pos_col[3] = {require("x"), require("y"), require("z")};
  const std::size_t subject_col = find("subject");
  const std::string_view pnames[3] = {"x", "y", "z"};
  const std::string_view qnames[4] = {"qw", "qx", "qy", "qz"};
  const std::string_view enames[3] = {"az", "el", "ro"};
  std::size_t qcol[4], ecol[3];
  std::size_t nq = 0, ne = 0;
  for (std::size_t k = 0; k < 4; ++k) nq += (qcol[k] = find(qnames[k])) != kNone;
  for (std::size_t k = 0; k < 3; ++k) ne += (ecol[k] = find(enames[k])) != kNone;
  auto incomplete = [&](const std::string_view* names, const std::size_t* cols, std::size_t n) {
    std::string have, missing;
    for (std::size_t k = 0; k < n; ++k) {
      std::string& s = cols[k] == kNone ? missing : have;
      if (!s.empty()) s += ",";
      s += names[k];
    }
    throw ParseError(garrt::detail::concat(source, ":", csv.header_line, ": incomplete orientation columns: have ", have,
                                           ", missing ", missing));
  };
  if (nq > 0 && nq < 4) incomplete(qnames, qcol, 4);
  if (ne > 0 && ne < 3) incomplete(enames, ecol, 3);
  if (nq == 4 && ne == 3) {
    throw ParseError(garrt::detail::concat(source, ":", csv.header_line,
                                           ": both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns"));
  }
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::vector<std::string>& row = csv.rows[r];
    const std::size_t line = csv.row_lines[r];
    TargetEntry e;
    e.line = line;
    e.target = row[target_col];
    if (e.target.empty()) throw ParseError(garrt::detail::concat(source, ":", line, ": column target: empty"));
    if (subject_col != kNone && row[subject_col] != "*") e.subject = row[subject_col];
    for (int k = 0; k < 3; ++k) {
      e.world_T_target.position[k] = io::parse_double(row[pos_col[k]], source, line, pnames[k]);
    }
    if (nq == 4) {
      geometry::Quaternion q;
      for (int k = 0; k < 4; ++k) q[k] = io::parse_double(row[qcol[k]], source, line, qnames[k]);
      const double length = q.norm();
      if (!(std::abs(length - 1.0) <= 1e-3)) {
        throw ParseError(garrt::detail::concat(source, ":", line, ": columns qw,qx,qy,qz: quaternion length ", detail::short_number(length),
                                               " is not within 1e-3 of 1"));
      }
      e.world_T_target.orientation = q / length;
    } else if (ne == 3) {
      double a[3];
      for (int k = 0; k < 3; ++k) a[k] = io::parse_double(row[ecol[k]], source, line, enames[k]);
      e.world_T_target.orientation = quaternion_from_az_el_ro(a[0], a[1], a[2]);
    }
    for (const TargetEntry& other : table.entries) {
      if (other.subject == e.subject && other.target == e.target) {
        throw ParseError(garrt::detail::concat(source, ":", line, ": duplicate target ",
                                               io::quote_for_message(e.target), " for ",
                                               e.subject.empty() ? std::string("all subjects")
                                                                 : "subject " + io::quote_for_message(e.subject),
                                               " (first on line ", other.line, ")"));
      }
    }
    table.entries.push_back(std::move(e));
  }
  return table;
}

/// Reads a targets file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_targets().
inline TargetTable read_targets(const std::filesystem::path& path) {
  const std::string text = io::read_text_file(path);
  return parse_targets(text, path.string());
}

/// Writes a targets table (`# units:` if known, then subject,target,x,y,z,qw,qx,qy,qz with
/// shortest exact numbers, so that reading it back gives the same doubles).
/// @throws InvalidArgument if a target name is empty or a pose is not finite.
inline void write_targets(std::ostream& os, const TargetTable& table) {
  for (const TargetEntry& e : table.entries) {
    check_arg(!e.target.empty(), "garrt::motion::write_targets", "a target has an empty name");
    check_arg(e.world_T_target.position.allFinite() && e.world_T_target.orientation.allFinite(),
              "garrt::motion::write_targets", "target '", e.target, "' has a non-finite pose");
  }
  if (table.units) os << "# units: " << unit_name(*table.units) << '\n';
  io::write_csv_row(os, {"subject", "target", "x", "y", "z", "qw", "qx", "qy", "qz"});
  for (const TargetEntry& e : table.entries) {
    std::vector<std::string> f{e.subject, e.target};
    for (int k = 0; k < 3; ++k) f.push_back(io::format_double(e.world_T_target.position[k]));
    for (int k = 0; k < 4; ++k) f.push_back(io::format_double(e.world_T_target.orientation[k]));
    io::write_csv_row(os, f);
  }
}

/// Writes a targets table to a file through io::AtomicFile.
/// @throws InvalidArgument as write_targets(std::ostream&, ...); IoError if it cannot be written.
inline void write_targets(const std::filesystem::path& path, const TargetTable& table) {
  io::AtomicFile file(path);
  write_targets(file.stream(), table);
  file.commit();
}

}  // namespace garrt::motion
