#pragma once
/// @file
/// Comma-separated tables with line-numbered errors, strict number parsing and shortest
/// round-trip number formatting.
///
/// Dialect read (a superset of RFC 4180):
///  - fields are separated by ',', records end with LF, CRLF or a lone CR;
///  - a field may be enclosed in double quotes, inside which ',', CR, LF are data and "" is one '"';
///  - spaces and tabs around a field are removed (inside quotes they are kept);
///  - a line whose first non-blank character is '#' is a comment, blank lines are skipped;
///  - a UTF-8 byte-order mark at the start is ignored;
///  - the first remaining record is the header; every record must have as many fields as it.
/// Line numbers in messages count from 1 and are those of the start of a record.

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"

namespace garrt::io {

/// A parsed CSV file: the header and the records as text.
struct CsvTable {
  std::string source;                          ///< file name (or label) used in messages
  std::vector<std::string> header;             ///< column names; empty when there is no header row
  std::size_t header_line = 0;                 ///< line of the header row (0 when there is none)
  std::vector<std::vector<std::string>> rows;  ///< records after the header, header.size() fields each
  std::vector<std::size_t> row_lines;          ///< line where each record starts
};

namespace detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// Field text for a message: quoted as given, cut after 64 bytes so that a runaway field does not
/// produce a megabyte of message.
inline std::string quote_for_message(std::string_view text) {
  constexpr std::size_t kMax = 64;
  std::string out = "'";
  if (text.size() <= kMax) {
    out.append(text);
  } else {
    out.append(text.substr(0, kMax));
    out.append("...");
  }
  out.push_back('\'');
  return out;
}

/// Record-by-record reader of the dialect above, without building a table.
///
/// Fields are returned as views into the text, or into storage owned by the scanner for quoted
/// fields that contain "" (valid until the next call of next()). Steady-state reading allocates
/// nothing, which keeps 100,000-row files fast.
class CsvScanner {
 public:
  /// @param text the whole file; must outlive the scanner.
  /// @param source name used in messages; must outlive the scanner (it is not copied).
  CsvScanner(std::string_view text, const std::string& source) : text_(text), source_(source) {
    if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
  }

  /// Reads the next record (skipping comments and blank lines).
  /// @param fields receives the fields of the record (cleared first).
  /// @param line receives the line number where the record starts.
  /// @return false at the end of the text (fields and line untouched).
  /// @throws ParseError "<source>:<line>: unterminated quoted field" or
  ///         "<source>:<line>: unexpected character after closing quote".
  bool next(std::vector<std::string_view>& fields, std::size_t& line) {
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

  /// Line number of the next unread line.
  std::size_t current_line() const { return line_; }

 private:
  /// Consumes the LF, CRLF or CR at pos_.
  void consume_line_end() {
    if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    ++line_;
  }

  /// Skips comment and blank lines; false when nothing but those remains.
  bool skip_to_record() {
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
  std::string_view quoted_field() {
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
  std::string& scratch() {
    if (unescaped_used_ == unescaped_.size()) unescaped_.emplace_back();
    std::string& s = unescaped_[unescaped_used_++];
    s.clear();
    return s;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::deque<std::string> unescaped_;
  std::size_t unescaped_used_ = 0;
};

/// Throws the field-count error for a record.
[[noreturn]] inline void throw_field_count(const std::string& source, std::size_t line, std::size_t expected,
                                           std::size_t found) {
  throw ParseError(garrt::detail::concat(source, ":", line, ": expected ", expected, " fields, found ", found));
}

/// For a decimal literal already accepted by from_chars but out of range: true when its magnitude
/// is above the double range (overflow), false when below it (underflow).
inline bool decimal_overflows(std::string_view text) {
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

}  // namespace detail

/// Parses a CSV text (dialect in the file comment).
/// @param text the whole file contents.
/// @param source file name used in messages.
/// @return the table; header empty (and no rows) when the text holds only comments and blank lines.
/// @throws ParseError "<source>:<line>: expected N fields, found M", or for a malformed quoted
///         field "<source>:<line>: unterminated quoted field" /
///         "<source>:<line>: unexpected character after closing quote".
inline CsvTable parse_csv(std::string_view text, const std::string& source) {
  CsvTable table;
  table.source = source;
  detail::CsvScanner scanner(text, table.source);
  std::vector<std::string_view> fields;
  std::size_t line = 0;
  if (!scanner.next(fields, line)) return table;
  table.header.assign(fields.begin(), fields.end());
  table.header_line = line;
  while (scanner.next(fields, line)) {
    if (fields.size() != table.header.size()) detail::throw_field_count(table.source, line, table.header.size(), fields.size());
    table.rows.emplace_back(fields.begin(), fields.end());
    table.row_lines.push_back(line);
  }
  return table;
}

/// Reads and parses a CSV file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_csv().
inline CsvTable read_csv(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  return parse_csv(text, path.string());
}

/// Parses a whole field as a finite double.
///
/// Accepts decimal notation as written by format_double() or any spreadsheet: optional sign, digits
/// with optional '.', optional exponent ("-1.5e-3", "+2", ".5", "1."). Rejects surrounding spaces,
/// trailing characters, hexadecimal, and non-finite values; values below the smallest subnormal
/// round to a signed zero.
/// @param field the field text.
/// @param source, line, column where the field comes from (for messages).
/// @throws ParseError "<source>:<line>: column <column>: empty",
///         "...: not a number: '<text>'", or "...: not finite: '<text>'" (nan, inf, 1e400).
inline double parse_double(std::string_view field, const std::string& source, std::size_t line,
                           std::string_view column) {
  auto fail = [&](const char* what) {
    if (field.empty()) throw ParseError(garrt::detail::concat(source, ":", line, ": column ", column, ": ", what));
    throw ParseError(garrt::detail::concat(source, ":", line, ": column ", column, ": ", what, ": ",
                                           detail::quote_for_message(field)));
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
    if (detail::decimal_overflows(field)) fail("not finite");
    return field.front() == '-' ? -0.0 : 0.0;
  }
  if (!std::isfinite(value)) fail("not finite");
  return value;
}

/// Shortest decimal text that parse_double() reads back to the same double, bit for bit
/// ("0.1", "1", "-0", "1e+21", "5e-324"); independent of locale, so deterministic.
/// Non-finite values give "nan", "inf", "-inf", which parse_double() rejects.
inline std::string format_double(double value) {
  std::array<char, 32> buffer{};
  const std::to_chars_result result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

/// True when `field` must be quoted for parse_csv() to read it back unchanged.
inline bool csv_needs_quotes(std::string_view field, bool first_field) {
  if (field.empty()) return false;
  if (field.find_first_of(",\"\r\n") != std::string_view::npos) return true;
  if (detail::is_blank(field.front()) || detail::is_blank(field.back())) return true;  // would be trimmed
  return first_field && field.front() == '#';  // would start a comment line
}

namespace detail {

/// Appends `field` to `out` as write_csv_row() writes it (quoted when needed).
inline void append_csv_field(std::string& out, std::string_view field, bool first_field, bool only_field) {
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

/// Appends format_double(value) to `out` without a temporary string.
inline void append_double(std::string& out, double value) {
  std::array<char, 32> buffer{};
  const std::to_chars_result result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), result.ptr);
}

}  // namespace detail

/// Writes one CSV record and a '\n'. Fields containing ',', '"', CR or LF are double-quoted with
/// '"' doubled, and so are fields the reader would otherwise change (leading or trailing blanks, a
/// first field starting with '#', a record made of one empty field), so that parse_csv() returns
/// the fields as given.
inline void write_csv_row(std::ostream& os, const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line.push_back(',');
    detail::append_csv_field(line, fields[i], i == 0, fields.size() == 1);
  }
  line.push_back('\n');
  os.write(line.data(), static_cast<std::streamsize>(line.size()));
}

}  // namespace garrt::io
