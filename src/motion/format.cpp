#include "garrt/motion/detail/format.hpp"

#include <charconv>

namespace garrt::motion::detail {

std::string short_number(double value, int significant) {
  char buffer[48];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant);
  return std::string(buffer, r.ptr);
}

}  // namespace garrt::motion::detail
