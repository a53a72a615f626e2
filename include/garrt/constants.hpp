#pragma once
/// @file
/// The mathematical constants and unit factors of the whole library, with names that say the
/// direction of each conversion (never a bare "kDeg").
///
///     angle_deg = angle_rad · kDegPerRad,    angle_rad = angle_deg · kRadPerDeg.

namespace garrt {

inline constexpr double kPi = 3.14159265358979323846264338327950288;
inline constexpr double kTwoPi = 2.0 * kPi;
/// 180/π: radians → degrees.
inline constexpr double kDegPerRad = 180.0 / kPi;
/// π/180: degrees → radians.
inline constexpr double kRadPerDeg = kPi / 180.0;

}  // namespace garrt
