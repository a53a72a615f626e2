#pragma once
/// @file
/// Private to garrt::motion (src/motion/): fields of the report's CSV files.

#include <string>

namespace garrt::motion::detail {

/// Shortest exact text of v (io::format_double()), or an empty field when v is not finite.
std::string number_or_empty(double v);
/// The count as text, or an empty field when it is negative (not computed).
std::string count_or_empty(int v);

}  // namespace garrt::motion::detail
