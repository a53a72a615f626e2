#pragma once
/// @file
/// Length units, the one conversion to metres of the library: recordings and target files
/// ("# units: cm" in a header comment), densities and grasp maps ("units": "m").
///
///     length_m = length_unit · metres_per_unit(unit),    1 in = 0.0254 m exactly.

#include <optional>
#include <string>
#include <string_view>

#include "garrt/error.hpp"

namespace garrt::geometry {

/// A length unit: millimetre, centimetre, metre or inch (the Polhemus default).
enum class LengthUnit { mm, cm, m, inch };

/// The unit's name as written in files: "mm", "cm", "m", "in".
inline const char* unit_name(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return "mm";
    case LengthUnit::cm: return "cm";
    case LengthUnit::m: return "m";
    case LengthUnit::inch: return "in";
  }
  return "?";
}

/// Metres in one unit: mm 1e-3, cm 1e-2, m 1, in 0.0254.
inline double metres_per_unit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::mm: return 1e-3;
    case LengthUnit::cm: return 1e-2;
    case LengthUnit::m: return 1.0;
    case LengthUnit::inch: return 0.0254;
  }
  return 1.0;
}

/// Factor that converts a length in `from` to `to` (value_to = factor · value_from).
inline double unit_factor(LengthUnit from, LengthUnit to) {
  if (from == to) return 1.0;
  return metres_per_unit(from) / metres_per_unit(to);
}

/// The unit named by `text`, case-insensitive: mm, millimetre(s), millimeter(s); cm, centimetre(s),
/// centimeter(s); m, metre(s), meter(s); in, inch, inches. std::nullopt for anything else (no
/// blanks are trimmed).
inline std::optional<LengthUnit> parse_length_unit(std::string_view text) {
  std::string t;
  for (const char c : text) t.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
  if (t == "mm" || t == "millimetre" || t == "millimeter" || t == "millimetres" || t == "millimeters") return LengthUnit::mm;
  if (t == "cm" || t == "centimetre" || t == "centimeter" || t == "centimetres" || t == "centimeters") return LengthUnit::cm;
  if (t == "m" || t == "metre" || t == "meter" || t == "metres" || t == "meters") return LengthUnit::m;
  if (t == "in" || t == "inch" || t == "inches") return LengthUnit::inch;
  return std::nullopt;
}

/// Metres per unit of a unit name, as parse_length_unit() reads it ("m" 1, "cm" 0.01, "mm" 0.001,
/// "in" 0.0254, ...).
/// @throws InvalidArgument "unknown length unit '<text>' (expected mm, cm, m or in)".
inline double metres_per_unit(std::string_view unit) {
  const std::optional<LengthUnit> u = parse_length_unit(unit);
  if (!u) throw InvalidArgument("unknown length unit '" + std::string(unit) + "' (expected mm, cm, m or in)");
  return metres_per_unit(*u);
}

}  // namespace garrt::geometry
