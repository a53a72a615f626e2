#pragma once
/// @file
/// Private to garrt::motion (src/motion/): "key: value" entries of the comment lines at the top of a CSV file, before its header row:
///   # sampling_rate_hz: 120
///   # units: cm; source: Polhemus G4
/// Keys are lower-cased with blanks and '-' turned into '_'; ':' or '=' separates key and value;
/// ';' separates entries on one line. Comment lines without a separator are kept as free text.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/motion/units.hpp"

namespace garrt::motion::detail {

struct CommentEntry {
  std::string key;    ///< normalised key ("" for free text)
  std::string value;  ///< value, blanks trimmed (the whole text for free text)
  std::size_t line = 0;
};

/// `s` without leading blanks and trailing blanks or CR.
std::string_view trim(std::string_view s);

/// A key lower-cased, inner runs of blanks and '-' turned into one '_'.
std::string normalise_key(std::string_view key);

/// Entries of the leading comment block of `text` (comment and blank lines before the first
/// other line). A UTF-8 byte-order mark is skipped.
std::vector<CommentEntry> leading_comments(std::string_view text);

/// Refuses a second entry of one setting (it would silently replace the first): throws
/// "<source>:<line>: <what> given a second time (first on line <first>)" if `first` is set, else
/// sets it to e.line.
void once(std::size_t& first, const CommentEntry& e, const std::string& source, const char* what);

/// Keys of the position unit (`units`, `position_units`, `unit`) and of the angle unit
/// (`angle_units`, `angles`), shared by recordings and targets files.
bool is_units_key(const std::string& key);
bool is_angle_units_key(const std::string& key);

/// The value of a units entry: mm, cm, m, in; throws "<source>:<line>: unknown units 'x' (mm, cm, m, in)".
LengthUnit parse_units_entry(const CommentEntry& e, const std::string& source);

/// The value of an angle-units entry: true for rad/radians/radian, false for deg/degrees/degree;
/// throws "<source>:<line>: unknown angle units 'x' (deg, rad)".
bool parse_angle_units_entry(const CommentEntry& e, const std::string& source);

}  // namespace garrt::motion::detail
