#pragma once
/// @file Umbrella header of garrt::density.
#include "garrt/density/density_json.hpp"
#include "garrt/density/gaussian_mixture_em.hpp"
#include "garrt/density/mixture.hpp"
#include "garrt/density/sampling.hpp"
