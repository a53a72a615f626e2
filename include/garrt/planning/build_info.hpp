#pragma once
/// @file
/// What garrt::planning was built against.

#include <string>

namespace garrt::planning {

/// "OMPL 1.5.2, FCL 0.7.0, urdfdom 3.0.1": the versions of the planning dependencies at build time.
std::string dependency_versions();

}  // namespace garrt::planning
