#pragma once
/// @file Umbrella header of garrt::scene (part of garrt::planning).
#include "garrt/scene/collision_world.hpp"
#include "garrt/scene/render.hpp"
#include "garrt/scene/scene.hpp"
#include "garrt/shape.hpp"
