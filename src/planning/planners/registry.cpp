// The registry of the experiment's planners. One line per planner, X(<function>) for the
// `Definition <function>()` of planners/<function>.cpp; this order is the registry order (the order
// of `garrt-plan --planner all`, of registered_planners() and of the planner harness).
#define GARRT_REGISTERED_PLANNERS(X) \
  X(ga_rrt_density)                  \
  X(rrtconnect_best)                 \
  X(gr_rrt)                          \
  X(rrtconnect_density)              \
  X(bitrrt_density)                  \
  // end of the list

#include <string>

#include "garrt/error.hpp"
#include "planner.hpp"

namespace garrt::planning {

namespace planners {

#define GARRT_DECLARE_PLANNER(function) Definition function();
GARRT_REGISTERED_PLANNERS(GARRT_DECLARE_PLANNER)
#undef GARRT_DECLARE_PLANNER

const std::vector<Definition>& definitions() {
#define GARRT_LIST_PLANNER(function) function(),
  static const std::vector<Definition> all = {GARRT_REGISTERED_PLANNERS(GARRT_LIST_PLANNER)};
#undef GARRT_LIST_PLANNER
  return all;
}

const Definition& definition(std::string_view name) {
  for (const auto& d : definitions()) {
    if (d.info.name == name) return d;
  }
  throw InvalidArgument("unknown planner '" + std::string(name) + "' (expected " + registered_planner_list() + ")");
}

}  // namespace planners

const std::vector<PlannerInfo>& registered_planners() {
  static const std::vector<PlannerInfo> all = [] {
    std::vector<PlannerInfo> v;
    for (const auto& d : planners::definitions()) v.push_back(d.info);
    return v;
  }();
  return all;
}

std::vector<std::string> registered_planner_names() {
  std::vector<std::string> names;
  for (const auto& p : registered_planners()) names.push_back(p.name);
  return names;
}

std::string registered_planner_list() {
  const auto& all = registered_planners();
  std::string text;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) text += i + 1 == all.size() ? " or " : ", ";
    text += all[i].name;
  }
  return text;
}

const PlannerInfo& planner_info(std::string_view name) { return planners::definition(name).info; }

}  // namespace garrt::planning
