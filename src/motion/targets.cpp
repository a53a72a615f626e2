#include "garrt/motion/targets.hpp"

#include <cmath>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/motion/detail/format.hpp"
#include "garrt/motion/euler.hpp"
#include "header_comment.hpp"

namespace garrt::motion {

namespace {

constexpr std::size_t kNone = io::CsvColumns::npos;
constexpr std::string_view kPositionNames[3] = {"x", "y", "z"};
constexpr std::string_view kQuaternionNames[4] = {"qw", "qx", "qy", "qz"};
constexpr std::string_view kEulerNames[3] = {"az", "el", "ro"};

/// Where the columns of a targets file are.
struct TargetLayout {
  std::size_t target = 0;
  std::size_t position[3] = {};
  std::size_t subject = kNone;
  std::size_t quaternion[4] = {};
  std::size_t euler[3] = {};
  std::size_t quaternion_found = 0, euler_found = 0;
};

/// Throws "incomplete orientation columns: have qw, missing qx,qy,qz" for a partial set.
[[noreturn]] void incomplete(const io::CsvColumns& columns, const std::string_view* names, const std::size_t* cols,
                             std::size_t n) {
  std::string have, missing;
  for (std::size_t k = 0; k < n; ++k) {
    std::string& s = cols[k] == kNone ? missing : have;
    if (!s.empty()) s += ",";
    s += names[k];
  }
  columns.fail(garrt::detail::concat("incomplete orientation columns: have ", have, ", missing ", missing));
}

TargetLayout map_header(const io::CsvColumns& columns) {
  TargetLayout l;
  l.target = columns.require("target");
  for (std::size_t k = 0; k < 3; ++k) l.position[k] = columns.require(kPositionNames[k]);
  l.subject = columns.find("subject");
  for (std::size_t k = 0; k < 4; ++k) l.quaternion_found += (l.quaternion[k] = columns.find(kQuaternionNames[k])) != kNone;
  for (std::size_t k = 0; k < 3; ++k) l.euler_found += (l.euler[k] = columns.find(kEulerNames[k])) != kNone;
  if (l.quaternion_found > 0 && l.quaternion_found < 4) incomplete(columns, kQuaternionNames, l.quaternion, 4);
  if (l.euler_found > 0 && l.euler_found < 3) incomplete(columns, kEulerNames, l.euler, 3);
  if (l.quaternion_found == 4 && l.euler_found == 3) {
    columns.fail("both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns");
  }
  return l;
}

/// A position coordinate, refused beyond 10 km from the origin as the recordings' coordinates are
/// (analysis.cpp): in the file's units, or in millimetres, the smallest unit, when it gives none.
double parse_coordinate(std::string_view field, const std::string& source, std::size_t line, int k,
                        const std::optional<LengthUnit>& units) {
  constexpr double kMaxCoordinateM = 1e4;
  const double x = io::parse_double(field, source, line, kPositionNames[k]);
  const double bound = kMaxCoordinateM / metres_per_unit(units.value_or(LengthUnit::mm));
  if (!(std::abs(x) <= bound)) {
    const std::string limit = io::format_double(bound) + (units ? std::string(" ") + unit_name(*units)
                                                                : std::string(" with no '# units:', 10 km in mm"));
    io::throw_column_error(source, line, kPositionNames[k],
                           garrt::detail::concat(io::quote_for_message(field), " is beyond 10 km from the origin (at most ",
                                                 limit, ")"));
  }
  return x;
}

/// What the header comment of a targets file gives: the position unit and whether Euler angles
/// are in radians, read as a recordings file's (the same keys and values; each at most once).
struct TargetComment {
  std::optional<LengthUnit> units;
  bool radians = false;
};

TargetComment read_target_comment(std::string_view text, const std::string& source) {
  TargetComment c;
  std::size_t units_line = 0, angles_line = 0;
  for (const detail::CommentEntry& e : detail::leading_comments(text)) {
    if (detail::is_units_key(e.key)) {
      detail::once(units_line, e, source, "the units");
      c.units = detail::parse_units_entry(e, source);
    } else if (detail::is_angle_units_key(e.key)) {
      detail::once(angles_line, e, source, "the angle units");
      c.radians = detail::parse_angle_units_entry(e, source);
    }
  }
  return c;
}

TargetEntry parse_row(const std::vector<std::string>& row, std::size_t line, const TargetLayout& l,
                      const std::string& source, const TargetComment& comment) {
  const std::optional<LengthUnit>& units = comment.units;
  TargetEntry e;
  e.line = line;
  e.target = row[l.target];
  if (e.target.empty()) io::throw_column_error(source, line, "target", "empty");
  if (l.subject != kNone && row[l.subject] != "*") e.subject = row[l.subject];
  for (int k = 0; k < 3; ++k) {
    e.world_T_target.position[k] = parse_coordinate(row[l.position[k]], source, line, k, units);
  }
  if (l.quaternion_found == 4) {
    geometry::Quaternion q;
    for (int k = 0; k < 4; ++k) q[k] = io::parse_double(row[l.quaternion[k]], source, line, kQuaternionNames[k]);
    const double length = q.norm();
    if (!(std::abs(length - 1.0) <= 1e-3)) {
      throw ParseError(garrt::detail::concat(source, ":", line, ": columns qw,qx,qy,qz: quaternion length ",
                                             detail::short_number(length), " is not within 1e-3 of 1"));
    }
    e.world_T_target.orientation = q / length;
  } else if (l.euler_found == 3) {
    double a[3];
    const double to_degrees = comment.radians ? kDegPerRad : 1.0;
    for (int k = 0; k < 3; ++k) a[k] = io::parse_double(row[l.euler[k]], source, line, kEulerNames[k]) * to_degrees;
    e.world_T_target.orientation = quaternion_from_az_el_ro(a[0], a[1], a[2]);
  }
  return e;
}

}  // namespace

const TargetEntry* TargetTable::find_entry(std::string_view subject, std::string_view target) const {
  const TargetEntry* shared = nullptr;
  for (const TargetEntry& e : entries) {
    if (e.target != target) continue;
    if (e.subject == subject) return &e;
    if (e.subject.empty()) shared = &e;
  }
  return shared;
}

const geometry::Pose* TargetTable::find(std::string_view subject, std::string_view target) const {
  const TargetEntry* e = find_entry(subject, target);
  return e == nullptr ? nullptr : &e->world_T_target;
}

std::vector<std::string> TargetTable::target_names() const {
  std::vector<std::string> names;
  for (const TargetEntry& e : entries) {
    bool seen = false;
    for (const std::string& n : names) seen = seen || n == e.target;
    if (!seen) names.push_back(e.target);
  }
  return names;
}

TargetTable parse_targets(std::string_view text, const std::string& source) {
  TargetTable table;
  table.source = source;
  const TargetComment comment = read_target_comment(text, source);
  table.units = comment.units;
  const io::CsvTable csv = io::parse_csv(text, source);
  if (csv.header.empty()) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));
  const TargetLayout layout = map_header(io::CsvColumns(csv));
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    TargetEntry e = parse_row(csv.rows[r], csv.row_lines[r], layout, source, comment);
    for (const TargetEntry& other : table.entries) {
      if (other.subject == e.subject && other.target == e.target) {
        throw ParseError(garrt::detail::concat(source, ":", e.line, ": duplicate target ", io::quote_for_message(e.target),
                                               " for ",
                                               e.subject.empty() ? std::string("all subjects")
                                                                 : "subject " + io::quote_for_message(e.subject),
                                               " (first on line ", other.line, ")"));
      }
    }
    table.entries.push_back(std::move(e));
  }
  return table;
}

TargetTable read_targets(const std::filesystem::path& path) {
  const std::string text = io::read_text_file(path);
  return parse_targets(text, path.string());
}

void write_targets(std::ostream& os, const TargetTable& table) {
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

void write_targets(const std::filesystem::path& path, const TargetTable& table) {
  io::AtomicFile file(path);
  write_targets(file.stream(), table);
  file.commit();
}

}  // namespace garrt::motion
