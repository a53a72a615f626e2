#pragma once
/// @file
/// Path smoothing by vertex removal (thesis §4.3.2, after Reshef & Berman 2013), and the fine
/// re-check of a returned path.
///
/// Smoothing uses og::PathSimplifier::reduceVertices on a simplifier built *without* the goal:
/// SimpleSetup::simplifySolution would let the simplifier replace the last state by another goal
/// state, and with it the grasp. The path's ends never move. Shortcutting
/// (og::PathSimplifier::shortcutPath) is an option, off by default. The simplifier's RNG is seeded
/// from the caller's seed (ompl::RNG::setLocalSeed), so smoothing repeats bit for bit.

#include <cstdint>
#include <ompl/base/SpaceInformation.h>
#include <vector>

#include "garrt/planning/planning_context.hpp"
#include "garrt/robot/ik_solutions.hpp"

namespace garrt::planning {

/// Settings of smooth_path().
struct SmoothingOptions {
  bool reduce_vertices = true;  ///< vertex removal (the thesis's smoothing)
  bool shortcut = false;        ///< also og::PathSimplifier::shortcutPath (adds and moves vertices)
  /// reduceVertices() passes: it is repeated until a pass removes nothing, at most this often.
  int max_passes = 10;
};

/// Smooths a joint-space path (radians) in place; the first and last vertex are kept.
/// @returns true if the path changed.
bool smooth_path(const ompl::base::SpaceInformationPtr& si, std::vector<robot::Joints6>& path,
                 const SmoothingOptions& options, std::uint64_t seed);

/// Whether every straight segment of `path` is collision-free when checked at states no more than
/// step_deg apart in every joint (a finer test than the planner's motion validator); the vertices
/// are checked too, without the context's planning margin (PlanningContext::is_valid_exact).
/// `first_invalid`, if given, receives the index of the first bad segment.
bool path_valid_at_resolution(PlanningContext& context, const std::vector<robot::Joints6>& path, double step_deg = 0.1,
                              std::size_t* first_invalid = nullptr);

}  // namespace garrt::planning
