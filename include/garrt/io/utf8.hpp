#pragma once
/// @file
/// UTF-8 text: JSON outputs need it (nlohmann::json refuses to write a string that is not), while a
/// file name or an option may hold any bytes.

#include <string>
#include <string_view>

namespace garrt::io {

/// True when `text` is valid UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
bool is_valid_utf8(std::string_view text);

/// `text` with every byte that does not start a valid UTF-8 sequence replaced by U+FFFD (the
/// replacement character), so that any file name can be recorded in a JSON output.
std::string utf8_replaced(std::string_view text);

}  // namespace garrt::io
