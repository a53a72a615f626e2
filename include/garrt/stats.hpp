#pragma once
/// @file Umbrella header of garrt::stats.
#include "garrt/stats/adaptive_rejection.hpp"
#include "garrt/stats/bessel.hpp"
#include "garrt/stats/gamma.hpp"
#include "garrt/stats/gaussian.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/slice.hpp"
#include "garrt/stats/special.hpp"
#include "garrt/stats/von_mises_fisher.hpp"
#include "garrt/stats/wishart.hpp"
