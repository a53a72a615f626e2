#pragma once
/// @file
/// Comma-separated tables with line-numbered errors, strict number parsing and shortest
/// round-trip number formatting, and the column look-up of a header row (CsvColumns) that every
/// CSV reader of the library uses.
///
/// Dialect read (a superset of RFC 4180):
///  - fields are separated by ',', records end with LF, CRLF or a lone CR;
///  - a field may be enclosed in double quotes, inside which ',', CR, LF are data and "" is one '"';
///  - spaces and tabs around a field are removed (inside quotes they are kept);
///  - a line whose first non-blank character is '#' is a comment, blank lines are skipped;
///  - a UTF-8 byte-order mark at the start is ignored;
///  - the first remaining record is the header; every record must have as many fields as it.
/// Line numbers in messages count from 1 and are those of the start of a record.
///
/// Messages about one field have the form "<source>:<line>: column <name>: <what>"
/// (throw_column_error()); messages about the header row "<source>:<line>: <what>".

#include <cstddef>
#include <deque>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/error.hpp"  // ParseError thrown here

namespace garrt::io {

/// A parsed CSV file: the header and the records as text.
struct CsvTable {
  std::string source;                          ///< file name (or label) used in messages
  std::vector<std::string> header;             ///< column names; empty when there is no header row
  std::size_t header_line = 0;                 ///< line of the header row (0 when there is none)
  std::vector<std::vector<std::string>> rows;  ///< records after the header, header.size() fields each
  std::vector<std::size_t> row_lines;          ///< line where each record starts
};

/// Field text for a message: quoted ('text'), cut after 64 bytes (or before the UTF-8 character
/// those would split) so that a runaway field does not produce a megabyte of message, control bytes escaped (NUL as \0, tab \t, LF \n, CR \r, others
/// and DEL as \xhh) and '\' as \\, so that a NUL does not end the message early.
std::string quote_for_message(std::string_view text);

/// `text` with its control bytes escaped as quote_for_message() escapes them, unquoted and whole.
std::string escape_control_bytes(std::string_view text);

/// Throws ParseError "<source>:<line>: column <column>: <what>".
[[noreturn]] void throw_column_error(const std::string& source, std::size_t line, std::string_view column,
                                     std::string_view what);

/// Throws the field-count error of a record: ParseError "<source>:<line>: expected N fields, found M".
[[noreturn]] void throw_field_count(const std::string& source, std::size_t line, std::size_t expected,
                                    std::size_t found);

/// Record-by-record reader of the dialect above, without building a table.
///
/// Fields are returned as views into the text, or into storage owned by the scanner for quoted
/// fields that contain "" (valid until the next call of next()). Steady-state reading allocates
/// nothing, which keeps 100,000-row files fast.
class CsvScanner {
 public:
  /// @param text the whole file; must outlive the scanner.
  /// @param source name used in messages; must outlive the scanner (it is not copied).
  /// Temporaries (a std::string text, a source made from a literal) are refused at compile time.
  CsvScanner(std::string_view text, const std::string& source);
  CsvScanner(const char* text, const std::string& source) : CsvScanner(std::string_view(text), source) {}
  CsvScanner(const std::string&& text, const std::string& source) = delete;
  CsvScanner(std::string_view text, const std::string&& source) = delete;

  /// Reads the next record (skipping comments and blank lines).
  /// @param fields receives the fields of the record (cleared first).
  /// @param line receives the line number where the record starts.
  /// @return false at the end of the text (fields and line untouched).
  /// @throws ParseError "<source>:<line>: unterminated quoted field" or
  ///         "<source>:<line>: unexpected character after closing quote".
  bool next(std::vector<std::string_view>& fields, std::size_t& line);

  /// Line number of the next unread line.
  std::size_t current_line() const { return line_; }

 private:
  void consume_line_end();
  bool skip_to_record();
  std::string_view quoted_field();
  std::string& scratch();

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::deque<std::string> unescaped_;
  std::size_t unescaped_used_ = 0;
};

/// The columns of a header row, looked up by name (exact, case-sensitive): the one way the
/// readers of the library (pose CSV, recordings, targets) find their columns. Required columns
/// are looked up with require(), optional ones with find(); a name given twice in the header is an
/// error as soon as it is looked up. Messages name the source and the header line:
///   "<source>:<line>: missing required column 'qw'";
///   "<source>:<line>: duplicate column 'x' (columns 1 and 8)";
///   "<source>:<line>: column 3 has an empty name".
/// The names are copied: the object stays valid after the scanner moves on.
class CsvColumns {
 public:
  /// Index returned by find() for a column that is not in the header.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  /// @param header the header row's fields; @param source file name used in messages;
  /// @param line line of the header row.
  CsvColumns(const std::vector<std::string_view>& header, std::string source, std::size_t line);
  CsvColumns(const std::vector<std::string>& header, std::string source, std::size_t line);
  /// The header of a parsed table (its source and header line).
  explicit CsvColumns(const CsvTable& table);

  /// Number of columns.
  std::size_t size() const { return names_.size(); }
  /// Name of column `c` (0-based).
  const std::string& name(std::size_t c) const { return names_[c]; }
  /// The source named in messages.
  const std::string& source() const { return source_; }
  /// Line of the header row.
  std::size_t line() const { return line_; }

  /// 0-based index of the optional column `name`, or npos when the header has none.
  /// @throws ParseError "duplicate column" if the header has it twice.
  std::size_t find(std::string_view name) const;
  /// 0-based index of the required column `name`.
  /// @throws ParseError "missing required column" / "duplicate column".
  std::size_t require(std::string_view name) const;
  /// Checks every name of the header, in column order: none empty ("column N has an empty name")
  /// and, when `distinct`, none repeated ("duplicate column"), also among columns never looked up.
  /// @throws ParseError for the first bad column.
  void check_names(bool distinct) const;
  /// Throws ParseError "<source>:<line>: <what>" about the header row.
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::vector<std::string> names_;
  std::string source_;
  std::size_t line_ = 0;
};

/// Parses a CSV text (dialect in the file comment).
/// @param text the whole file contents.
/// @param source file name used in messages.
/// @return the table; header empty (and no rows) when the text holds only comments and blank lines.
/// @throws ParseError "<source>:<line>: expected N fields, found M", or for a malformed quoted
///         field "<source>:<line>: unterminated quoted field" /
///         "<source>:<line>: unexpected character after closing quote".
CsvTable parse_csv(std::string_view text, const std::string& source);

/// Reads and parses a CSV file; messages name the path as given.
/// @throws IoError if the file cannot be read; ParseError as parse_csv().
CsvTable read_csv(const std::filesystem::path& path);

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
double parse_double(std::string_view field, const std::string& source, std::size_t line, std::string_view column);

/// Shortest decimal text that parse_double() reads back to the same double, bit for bit
/// ("0.1", "1", "-0", "1e+21", "5e-324"); independent of locale, so deterministic.
/// Non-finite values give "nan", "inf", "-inf", which parse_double() rejects.
std::string format_double(double value);

/// Appends format_double(value) to `out` without a temporary string.
void append_double(std::string& out, double value);

/// True when `field` must be quoted for parse_csv() to read it back unchanged.
bool csv_needs_quotes(std::string_view field, bool first_field);

/// Appends `field` to `out` as write_csv_row() writes it (quoted when needed); `first_field`: it
/// starts the record, `only_field`: it is the record's only field.
void append_csv_field(std::string& out, std::string_view field, bool first_field, bool only_field);

/// Writes one CSV record and a '\n'. Fields containing ',', '"', CR or LF are double-quoted with
/// '"' doubled, and so are fields the reader would otherwise change (leading or trailing blanks, a
/// first field starting with '#', a record made of one empty field), so that parse_csv() returns
/// the fields as given.
void write_csv_row(std::ostream& os, const std::vector<std::string>& fields);

}  // namespace garrt::io
