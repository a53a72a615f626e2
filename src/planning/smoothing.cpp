#include "garrt/planning/smoothing.hpp"

#include <cmath>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::planning {

namespace {


// A PathSimplifier whose RNG is seeded by the caller instead of OMPL's process-wide seed sequence.
class SeededPathSimplifier : public ompl::geometric::PathSimplifier {
 public:
  SeededPathSimplifier(const ompl::base::SpaceInformationPtr& si, std::uint64_t seed)
      : ompl::geometric::PathSimplifier(si) {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed ^ (seed >> 32)));
  }
};

}  // namespace

bool smooth_path(const ompl::base::SpaceInformationPtr& si, std::vector<robot::Joints6>& path,
                 const SmoothingOptions& options, std::uint64_t seed) {
  if (path.size() < 3) return false;
  ompl::geometric::PathGeometric geometric(si);
  ompl::base::State* s = si->allocState();
  for (const auto& q : path) {
    PlanningContext::to_state(q, s);
    geometric.append(s);
  }
  si->freeState(s);
  SeededPathSimplifier simplifier(si, seed);
  bool changed = false;
  if (options.reduce_vertices) {
    for (int pass = 0; pass < options.max_passes && geometric.getStateCount() > 2; ++pass) {
      if (!simplifier.reduceVertices(geometric)) break;
      changed = true;
    }
  }
  if (options.shortcut && geometric.getStateCount() > 2) {
    changed = simplifier.shortcutPath(geometric) || changed;
    if (options.reduce_vertices) changed = simplifier.reduceVertices(geometric) || changed;
  }
  if (changed) {
    path.clear();
    for (std::size_t i = 0; i < geometric.getStateCount(); ++i) path.push_back(PlanningContext::from_state(geometric.getState(i)));
  }
  return changed;
}

bool path_valid_at_resolution(PlanningContext& context, const std::vector<robot::Joints6>& path, double step_deg,
                              std::size_t* first_invalid) {
  check_arg(std::isfinite(step_deg) && step_deg > 0.0, "garrt::planning::path_valid_at_resolution",
            "step_deg must be > 0, got ", step_deg);
  const double step = step_deg * kPi / 180.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!context.is_valid_exact(path[i])) {
      if (first_invalid) *first_invalid = i == 0 ? 0 : i - 1;
      return false;
    }
    if (i == 0) continue;
    const robot::Joints6 d = path[i] - path[i - 1];
    const auto n = static_cast<long>(std::ceil(d.cwiseAbs().maxCoeff() / step));
    for (long k = 1; k < n; ++k) {
      const robot::Joints6 q = path[i - 1] + d * (static_cast<double>(k) / static_cast<double>(n));
      if (!context.is_valid_exact(q)) {
        if (first_invalid) *first_invalid = i - 1;
        return false;
      }
    }
  }
  return true;
}

}  // namespace garrt::planning
