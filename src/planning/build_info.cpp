// Versions of the libraries garrt::planning was built against, for --version and bug reports.

#include "garrt/planning/build_info.hpp"

#include <fcl/config.h>
#include <ompl/config.h>

#include <string>

namespace garrt::planning {

std::string dependency_versions() {
  // Debian's ompl/config.h leaves OMPL_VERSION empty; the numeric parts are right.
  return "OMPL " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION) + ", FCL " + FCL_VERSION + ", urdfdom " + GARRT_URDFDOM_VERSION;
}

}  // namespace garrt::planning
