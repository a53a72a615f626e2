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

}  // namespace garrt::motion::detail
