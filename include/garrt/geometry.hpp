#pragma once
/// @file Umbrella header of garrt::geometry.
#include "garrt/geometry/pose.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/geometry/units.hpp"
