#pragma once
/// @file
/// garrt::planning: GA-RRT (thesis ch. 4) and its experiment — planning context, goal sampling,
/// the density goal region, the planner, the registry of planners and baselines, smoothing, metrics,
/// experiments and OMPL benchmark logs.

#include "garrt/planning/benchmark_log.hpp"
#include "garrt/planning/build_info.hpp"
#include "garrt/planning/density_goal_region.hpp"
#include "garrt/planning/experiment.hpp"
#include "garrt/planning/ga_rrt.hpp"
#include "garrt/planning/goal_sampler.hpp"
#include "garrt/planning/gr_rrt_goals.hpp"
#include "garrt/planning/metrics.hpp"
#include "garrt/planning/planner_registry.hpp"
#include "garrt/planning/planning_context.hpp"
#include "garrt/planning/smoothing.hpp"
