#pragma once
/// @file
/// GR-RRT-style goal poses (Reshef, Eizicovits, Berman 2014) for the baseline of the planning
/// experiment: a 6-D Gaussian mixture over position + Euler angles of the successful grasps of a
/// graspability map, fitted by EM with BIC selection (grasp::GrRrtGoalModel), sampled with 3σ
/// rejection, turned into a PoseSource in metres.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>

#include "garrt/io/pose_csv.hpp"
#include "garrt/planning/goal_sampler.hpp"

namespace garrt::planning {

/// A fitted GR-RRT goal model as a pose source.
struct GrRrtGoals {
  PoseSource source;    ///< draws in metres, object frame
  nlohmann::json model; ///< the model's JSON (K, weights, means, covariances, BIC by K)
  std::size_t fitted = 0;  ///< map rows used
  /// Whether a pose (metres, object frame) is one the source can draw: its features lie within 3σ
  /// of some component's mean in every coordinate (the sampler's acceptance test; yaw and roll
  /// also tried ± 2π, as draws are not wrapped).
  std::function<bool(const Eigen::Isometry3d&)> contains;
};

/// Fits the model to the map rows with quality ≥ min_quality (map units: metres_per_unit m each).
/// @throws InvalidArgument if the map has no quality column or fewer than 2 such rows.
GrRrtGoals fit_gr_rrt_goals(const io::PoseTable& map, double min_quality, double metres_per_unit,
                            int max_components, std::uint64_t seed);

}  // namespace garrt::planning
