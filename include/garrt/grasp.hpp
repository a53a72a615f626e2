#pragma once
/// @file Umbrella header of garrt::grasp (part of garrt::planning).
#include "garrt/grasp/grasp_quality.hpp"
#include "garrt/grasp/graspmap.hpp"
#include "garrt/grasp/gripper.hpp"
#include "garrt/grasp/mug.hpp"
