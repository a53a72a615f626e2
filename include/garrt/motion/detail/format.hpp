#pragma once
/// @file
/// Short number text for messages ("0.3333", "12.5", "1.2e-05"): 4 significant digits.

#include <string>

namespace garrt::motion::detail {

/// `value` with `significant` significant digits, shortest form ("%g"-like, locale independent).
std::string short_number(double value, int significant = 4);

}  // namespace garrt::motion::detail
