#pragma once
/// @file Umbrella header of garrt::robot (part of garrt::planning).
#include "garrt/robot/ik_solutions.hpp"
#include "garrt/robot/inverse_kinematics.hpp"
#include "garrt/robot/kinematic_chain.hpp"
#include "garrt/robot/numerical_ik.hpp"
#include "garrt/robot/opw_kinematics.hpp"
#include "garrt/robot/robot_model.hpp"
