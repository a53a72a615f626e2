#pragma once
/// @file Umbrella header of garrt::dpmm.
#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/diagnostics.hpp"
#include "garrt/dpmm/fit.hpp"
#include "garrt/dpmm/gibbs.hpp"
#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/dpmm/state.hpp"
#include "garrt/dpmm/summary.hpp"
