#include "garrt/io/csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::io {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// For a decimal literal already accepted by from_chars but out of range: true when its magnitude
/// is above the double range (overflow), false when below it (underflow).
bool decimal_overflows(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  // Decimal position of the first non-zero digit: 1 for "1.0", 3 for "123", -2 for "0.001".
  long long magnitude = 0;
  bool seen_nonzero = false;
  bool in_fraction = false;
  long long zeros_after_point = 0;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '.') {
      in_fraction = true;
    } else if (c >= '0' && c <= '9') {
      if (!in_fraction) {
        if (seen_nonzero || c != '0') {
          seen_nonzero = true;
          ++magnitude;
        }
      } else if (!seen_nonzero) {
        if (c == '0') {
          ++zeros_after_point;
        } else {
          seen_nonzero = true;
          magnitude = -zeros_after_point;
        }
      }
    } else {
      break;
    }
  }
  long long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool negative = false;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
      if (exponent < 1000000000LL) exponent = exponent * 10 + (text[i] - '0');
    }
    if (negative) exponent = -exponent;
  }
  return magnitude + exponent > 0;
}

/// Appends `text` with its control bytes escaped (\0, \t, \n, \r, \x1f, \x7f) and '\' as "\\", so
/// that a message shows them and no NUL ends it early (what() is a C string) or moves the cursor.
void append_escaped(std::string& out, std::string_view text) {
  constexpr char kHex[] = "0123456789abcdef";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (u >= 0x20 && u != 0x7f) {
      out.push_back(c);
    } else if (c == '\0' || c == '\t' || c == '\n' || c == '\r') {
      out.push_back('\\');
      out.push_back(c == '\0' ? '0' : c == '\t' ? 't' : c == '\n' ? 'n' : 'r');
    } else {
      out += "\\x";
      out.push_back(kHex[u >> 4]);
      out.push_back(kHex[u & 15]);
    }
  }
}

}  // namespace

std::string escape_control_bytes(std::string_view text) {
  std::string out;
  append_escaped(out, text);
  return out;
}

std::string quote_for_message(std::string_view text) {
  constexpr std::size_t kMax = 64;
  std::string out = "'";
  std::size_t cut = std::min(kMax, text.size());  // not inside a UTF-8 character: back to its lead byte
  while (cut < text.size() && cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80 && kMax - cut < 3) --cut;
  append_escaped(out, text.substr(0, cut));
  if (text.size() > cut) out.append("...");
  out.push_back('\'');
  return out;
}

void throw_column_error(const std::string& source, std::size_t line, std::string_view column, std::string_view what) {
  throw ParseError(garrt::detail::concat(source, ":", line, ": column ", column, ": ", what));
}

void throw_field_count(const std::string& source, std::size_t line, std::size_t expected, std::size_t found) {
  throw ParseError(garrt::detail::concat(source, ":", line, ": expected ", expected, " fields, found ", found));
}

// ---- CsvScanner ---------------------------------------------------------------------------------

CsvScanner::CsvScanner(std::string_view text, const std::string& source) : text_(text), source_(source) {
  if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
}

bool CsvScanner::next(std::vector<std::string_view>& fields, std::size_t& line) {
  if (!skip_to_record()) return false;
  line = line_;
  fields.clear();
  unescaped_used_ = 0;
  const std::size_t n = text_.size();
  while (true) {
    while (pos_ < n && is_blank(text_[pos_])) ++pos_;
    if (pos_ < n && text_[pos_] == '"') {
      fields.push_back(quoted_field());
      while (pos_ < n && is_blank(text_[pos_])) ++pos_;
      if (pos_ < n && text_[pos_] != ',' && text_[pos_] != '\n' && text_[pos_] != '\r') {
        throw ParseError(garrt::detail::concat(source_, ":", line_, ": unexpected character after closing quote"));
      }
    } else {
      const std::size_t start = pos_;
      while (pos_ < n) {
        const char c = text_[pos_];
        if (c == ',' || c == '\n' || c == '\r') break;
        ++pos_;
      }
      std::size_t end = pos_;
      while (end > start && is_blank(text_[end - 1])) --end;
      fields.push_back(text_.substr(start, end - start));
    }
    if (pos_ >= n) return true;
    if (text_[pos_] == ',') {
      ++pos_;
      continue;
    }
    consume_line_end();
    return true;
  }
}

/// Consumes the LF, CRLF or CR at pos_.
void CsvScanner::consume_line_end() {
  if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
  ++pos_;
  ++line_;
}

/// Skips comment and blank lines; false when nothing but those remains.
bool CsvScanner::skip_to_record() {
  const std::size_t n = text_.size();
  while (pos_ < n) {
    std::size_t p = pos_;
    while (p < n && is_blank(text_[p])) ++p;
    if (p >= n) {
      pos_ = n;
      return false;
    }
    const char c = text_[p];
    if (c == '#') {
      while (p < n && text_[p] != '\n' && text_[p] != '\r') ++p;
      if (p >= n) {
        pos_ = n;
        return false;
      }
      pos_ = p;
      consume_line_end();
    } else if (c == '\n' || c == '\r') {
      pos_ = p;
      consume_line_end();
    } else {
      return true;  // pos_ stays at the line start: leading blanks are trimmed by the field code
    }
  }
  return false;
}

/// Reads a quoted field starting at the opening quote at pos_.
std::string_view CsvScanner::quoted_field() {
  const std::size_t start_line = line_;
  const std::size_t n = text_.size();
  ++pos_;
  std::size_t segment = pos_;
  std::string* unescaped = nullptr;
  while (true) {
    std::size_t q = pos_;
    while (q < n && text_[q] != '"') {
      // Line ends inside quotes are data, but they still count for later line numbers.
      if (text_[q] == '\n' || (text_[q] == '\r' && (q + 1 >= n || text_[q + 1] != '\n'))) ++line_;
      ++q;
    }
    if (q >= n) {
      throw ParseError(garrt::detail::concat(source_, ":", start_line, ": unterminated quoted field"));
    }
    if (q + 1 < n && text_[q + 1] == '"') {
      if (unescaped == nullptr) unescaped = &scratch();
      unescaped->append(text_.data() + segment, q + 1 - segment);  // keeps one '"'
      pos_ = q + 2;
      segment = pos_;
      continue;
    }
    pos_ = q + 1;
    if (unescaped == nullptr) return text_.substr(segment, q - segment);
    unescaped->append(text_.data() + segment, q - segment);
    return *unescaped;
  }
}

/// A cleared string for one unescaped field. std::deque keeps existing elements in place when it
/// grows, so views handed out earlier in the same record stay valid; strings are reused (with
/// their capacity) from record to record.
std::string& CsvScanner::scratch() {
  if (unescaped_used_ == unescaped_.size()) unescaped_.emplace_back();
  std::string& s = unescaped_[unescaped_used_++];
  s.clear();
  return s;
}

// ---- CsvColumns ---------------------------------------------------------------------------------

CsvColumns::CsvColumns(const std::vector<std::string_view>& header, std::string source, std::size_t line)
    : names_(header.begin(), header.end()), source_(std::move(source)), line_(line) {}

CsvColumns::CsvColumns(const std::vector<std::string>& header, std::string source, std::size_t line)
    : names_(header), source_(std::move(source)), line_(line) {}

CsvColumns::CsvColumns(const CsvTable& table) : CsvColumns(table.header, table.source, table.header_line) {}

std::size_t CsvColumns::find(std::string_view name) const {
  std::size_t found = npos;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (names_[c] == name) {
      if (found != npos) {
        fail(garrt::detail::concat("duplicate column ", quote_for_message(name), " (columns ", found + 1, " and ", c + 1,
                                   ")"));
      }
      found = c;
    }
  }
  return found;
}

std::size_t CsvColumns::require(std::string_view name) const {
  const std::size_t c = find(name);
  if (c == npos) fail(garrt::detail::concat("missing required column '", name, "'"));
  return c;
}

void CsvColumns::check_names(bool distinct) const {
  std::unordered_map<std::string_view, std::size_t> seen;
  if (distinct) seen.reserve(names_.size());
  for (std::size_t c = 0; c < names_.size(); ++c) {
    const std::string_view name = names_[c];
    if (name.empty()) fail(garrt::detail::concat("column ", c + 1, " has an empty name"));
    if (!distinct) continue;
    const auto [it, inserted] = seen.emplace(name, c);
    if (!inserted) {
      fail(garrt::detail::concat("duplicate column ", quote_for_message(name), " (columns ", it->second + 1, " and ",
                                 c + 1, ")"));
    }
  }
}

void CsvColumns::fail(std::string_view what) const {
  throw ParseError(garrt::detail::concat(source_, ":", line_, ": ", what));
}

// ---- Tables, numbers, writing -------------------------------------------------------------------

CsvTable parse_csv(std::string_view text, const std::string& source) {
  CsvTable table;
  table.source = source;
  CsvScanner scanner(text, table.source);
  std::vector<std::string_view> fields;
  std::size_t line = 0;
  if (!scanner.next(fields, line)) return table;
  table.header.assign(fields.begin(), fields.end());
  table.header_line = line;
  while (scanner.next(fields, line)) {
    if (fields.size() != table.header.size()) throw_field_count(table.source, line, table.header.size(), fields.size());
    table.rows.emplace_back(fields.begin(), fields.end());
    table.row_lines.push_back(line);
  }
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  return parse_csv(text, path.string());
}

double parse_double(std::string_view field, const std::string& source, std::size_t line, std::string_view column) {
  auto fail = [&](const char* what) {
    if (field.empty()) throw_column_error(source, line, column, what);
    throw_column_error(source, line, column, garrt::detail::concat(what, ": ", quote_for_message(field)));
  };
  if (field.empty()) fail("empty");
  const char* first = field.data();
  const char* const last = field.data() + field.size();
  // from_chars does not take a leading '+'; accept one, but not "+-1".
  if (*first == '+') {
    ++first;
    if (first == last || *first == '-' || *first == '+') fail("not a number");
  }
  double value = 0.0;
  const std::from_chars_result result = std::from_chars(first, last, value, std::chars_format::general);
  if (result.ptr != last || (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
    fail("not a number");
  }
  if (result.ec == std::errc::result_out_of_range) {
    if (decimal_overflows(field)) fail("not finite");
    return field.front() == '-' ? -0.0 : 0.0;
  }
  if (!std::isfinite(value)) fail("not finite");
  return value;
}

std::string format_double(double value) {
  std::array<char, 32> buffer{};
  const std::to_chars_result result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

void append_double(std::string& out, double value) {
  std::array<char, 32> buffer{};
  const std::to_chars_result result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), result.ptr);
}

bool csv_needs_quotes(std::string_view field, bool first_field) {
  if (field.empty()) return false;
  if (field.find_first_of(",\"\r\n") != std::string_view::npos) return true;
  if (is_blank(field.front()) || is_blank(field.back())) return true;  // would be trimmed
  return first_field && field.front() == '#';                         // would start a comment line
}

void append_csv_field(std::string& out, std::string_view field, bool first_field, bool only_field) {
  if (!csv_needs_quotes(field, first_field) && !(only_field && field.empty())) {
    out.append(field);
    return;
  }
  out.push_back('"');
  for (const char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

void write_csv_row(std::ostream& os, const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line.push_back(',');
    append_csv_field(line, fields[i], i == 0, fields.size() == 1);
  }
  line.push_back('\n');
  os.write(line.data(), static_cast<std::streamsize>(line.size()));
}

}  // namespace garrt::io
