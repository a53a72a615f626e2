# garrt::planning — GA-RRT and the baselines on OMPL, goal regions, experiments, benchmark logs.
# planners/: one file per registered planner (planners/registry.cpp lists them), globbed so that a
# new planner is one new file plus its line in the registry.
file(GLOB GARRT_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planners/*.cpp)
garrt_module(planning
  SOURCES
    build_info.cpp planning_context.cpp goal_sampler.cpp density_goal_region.cpp ga_rrt.cpp smoothing.cpp
    metrics.cpp gr_rrt_goals.cpp experiment.cpp benchmark_log.cpp ${GARRT_PLANNER_SOURCES}
  DEPS garrt::scene garrt::grasp garrt::robot garrt::density
  PRIVATE_DEPS fcl)
# OMPL (PUBLIC: the planning headers derive from OMPL classes). Its CMake package gives variables
# (OMPL_INCLUDE_DIR, OMPL_LIBRARIES: absolute paths of libompl and Boost's libraries), not a
# target: here a build-tree target holds them; the installed package links garrt::ompl instead,
# which garrtConfig.cmake makes from the consumer's own find_package(ompl), so that no path of
# this machine is baked into the export.
add_library(garrt_ompl_build INTERFACE)
target_include_directories(garrt_ompl_build SYSTEM INTERFACE ${OMPL_INCLUDE_DIR})
target_link_libraries(garrt_ompl_build INTERFACE ${OMPL_LIBRARIES})
target_link_libraries(garrt_planning PUBLIC $<BUILD_INTERFACE:garrt_ompl_build> $<INSTALL_INTERFACE:garrt::ompl>)

# urdfdom's CMake package has no version file: take the version from its pkg-config file.
set(GARRT_URDFDOM_VERSION "unknown")
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(GARRT_URDFDOM_PC QUIET urdfdom)
  if(GARRT_URDFDOM_PC_VERSION)
    set(GARRT_URDFDOM_VERSION "${GARRT_URDFDOM_PC_VERSION}")
  endif()
endif()
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS GARRT_URDFDOM_VERSION="${GARRT_URDFDOM_VERSION}")
