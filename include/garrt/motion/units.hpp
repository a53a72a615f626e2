#pragma once
/// @file
/// Length units of recordings and target files ("# units: cm" in a header comment): the library's
/// one definition, garrt/geometry/units.hpp, under the names motion has always used.

#include "garrt/geometry/units.hpp"

namespace garrt::motion {

using geometry::LengthUnit;
using geometry::metres_per_unit;
using geometry::parse_length_unit;
using geometry::unit_factor;
using geometry::unit_name;

}  // namespace garrt::motion
