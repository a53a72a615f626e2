#pragma once
/// @file
/// Short number text for messages ("0.3333", "12.5", "1.2e-05"): 4 significant digits.

#include <charconv>
#include <string>

namespace garrt::motion::detail {

inline std::string short_number(double value, int significant = 4) {
  char buffer[48];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant);
  return std::string(buffer, r.ptr);
}

}  // namespace garrt::motion::detail
