#include "garrt/io/pose_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace garrt::io {

bool normalise_orientation(geometry::Quaternion& q) {
  // Lengths closer to 1 than 1e-14 (about 45 ulp, well above the <= 4 ulp error of a quaternion
  // divided by its length) are left alone: dividing by them would change the last bits.
  constexpr double kRenormaliseThreshold = 1e-14;
  const double length = q.norm();
  if (!(std::abs(length - 1.0) <= kQuaternionLengthTolerance)) return false;
  if (std::abs(length - 1.0) > kRenormaliseThreshold) q /= length;
  return true;
}

namespace {

/// The required columns, in output order: x, y, z, qw, qx, qy, qz.
constexpr std::array<std::string_view, 7> kPoseColumns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
constexpr std::string_view kQualityColumn = "quality";
constexpr std::size_t kNone = CsvColumns::npos;

/// "%g"-style text with 6 significant digits, locale independent, for messages.
std::string format_short(double value) {
  std::array<char, 32> buffer{};
  const auto result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::general, 6);
  return std::string(buffer.data(), result.ptr);
}

/// Checks the shape of a table built in code before it is written.
void check_pose_table(const PoseTable& table) {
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

/// Where the columns of a pose file are.
struct PoseLayout {
  std::size_t columns = 0;
  std::array<std::size_t, 7> pose{};  ///< x, y, z, qw, qx, qy, qz
  std::size_t quality = kNone;
  std::vector<std::size_t> extras;    ///< every other column, in file order
};

/// Maps the header row: every name non-empty and distinct, x..qz required, the other columns'
/// names appended to table.extra_names.
PoseLayout map_header(const CsvColumns& header, PoseTable& table) {
  header.check_names(true);
  PoseLayout layout;
  layout.columns = header.size();
  for (std::size_t k = 0; k < kPoseColumns.size(); ++k) layout.pose[k] = header.require(kPoseColumns[k]);
  layout.quality = header.find(kQualityColumn);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header.name(c);
    const bool known = c == layout.quality ||
                       std::find(kPoseColumns.begin(), kPoseColumns.end(), name) != kPoseColumns.end();
    if (!known) {
      layout.extras.push_back(c);
      table.extra_names.push_back(name);
    }
  }
  return layout;
}

/// Reserves the table's vectors for a text of this size: regrowing them on large files costs.
/// A row takes one line at least and 14 bytes at least ("0,0,0,1,0,0,0\n"), which bounds the
/// reservation for a file of blank lines.
void reserve_rows(std::string_view text, const PoseLayout& layout, PoseTable& table) {
  const std::size_t max_rows =
      std::min(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1, text.size() / 14 + 1);
  table.poses.reserve(max_rows);
  table.lines.reserve(max_rows);
  if (layout.quality != kNone) table.quality.reserve(max_rows);
  if (!layout.extras.empty()) table.extra_values.reserve(max_rows);
}

/// Appends one record to the table.
void add_row(const std::vector<std::string_view>& fields, const PoseLayout& layout, const std::string& source,
             std::size_t line, PoseTable& table) {
  std::array<double, 7> v{};
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = parse_double(fields[layout.pose[k]], source, line, kPoseColumns[k]);
  geometry::Pose pose;
  pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
  geometry::Quaternion q(v[3], v[4], v[5], v[6]);
  if (!normalise_orientation(q)) {
    throw ParseError(garrt::detail::concat(source, ":", line, ": columns qw,qx,qy,qz: quaternion length ",
                                           format_short(q.norm()), " is not within 1e-3 of 1"));
  }
  pose.orientation = q;
  if (layout.quality != kNone) {
    const std::string_view text_q = fields[layout.quality];
    const double quality = parse_double(text_q, source, line, kQualityColumn);
    if (!(quality >= 0.0 && quality <= 1.0)) {
      throw_column_error(source, line, kQualityColumn, "not in [0, 1]: " + quote_for_message(text_q));
    }
    table.quality.push_back(quality);
  }
  if (!layout.extras.empty()) {
    std::vector<std::string>& extras = table.extra_values.emplace_back();
    extras.reserve(layout.extras.size());
    for (const std::size_t c : layout.extras) extras.emplace_back(fields[c]);
  }
  table.poses.push_back(pose);
  table.lines.push_back(line);
}

}  // namespace

std::optional<std::size_t> PoseTable::extra_index(std::string_view name) const {
  for (std::size_t i = 0; i < extra_names.size(); ++i) {
    if (extra_names[i] == name) return i;
  }
  return std::nullopt;
}

PoseTable parse_pose_csv(std::string_view text, const std::string& source) {
  CsvScanner scanner(text, source);
  std::vector<std::string_view> fields;
  std::size_t line = 0;
  if (!scanner.next(fields, line)) throw ParseError(garrt::detail::concat(source, ": empty file: no header row"));
  PoseTable table;
  const PoseLayout layout = map_header(CsvColumns(fields, source, line), table);
  reserve_rows(text, layout, table);
  table.quality_column = layout.quality != kNone;
  while (scanner.next(fields, line)) {
    if (fields.size() != layout.columns) throw_field_count(source, line, layout.columns, fields.size());
    add_row(fields, layout, source, line, table);
  }
  return table;
}

PoseTable read_pose_csv(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  return parse_pose_csv(text, path.string());
}

void write_pose_csv(std::ostream& os, const PoseTable& table) {
  check_pose_table(table);
  const bool quality = table.has_quality() || (table.quality_column && table.size() == 0);
  std::vector<std::string> fields;
  fields.reserve(kPoseColumns.size() + 1 + table.extra_names.size());
  for (std::string_view name : kPoseColumns) fields.emplace_back(name);
  if (quality) fields.emplace_back(kQualityColumn);
  fields.insert(fields.end(), table.extra_names.begin(), table.extra_names.end());
  write_csv_row(os, fields);
  // One buffer per row, reused: no allocation per number (this writes 100,000-row files).
  std::string line;
  for (std::size_t r = 0; r < table.size(); ++r) {
    const geometry::Pose& p = table.poses[r];
    line.clear();
    for (int k = 0; k < 3; ++k) {
      append_double(line, p.position[k]);
      line.push_back(',');
    }
    for (int k = 0; k < 4; ++k) {
      append_double(line, p.orientation[k]);
      if (k < 3) line.push_back(',');
    }
    if (quality) {
      line.push_back(',');
      append_double(line, table.quality[r]);
    }
    if (!table.extra_names.empty()) {
      for (const std::string& e : table.extra_values[r]) {
        line.push_back(',');
        append_csv_field(line, e, false, false);
      }
    }
    line.push_back('\n');
    os.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

void write_pose_csv(const std::filesystem::path& path, const PoseTable& table) {
  check_pose_table(table);  // before creating anything
  AtomicFile file(path);
  write_pose_csv(file.stream(), table);
  file.commit();
}

}  // namespace garrt::io
