# garrt::planning — compiled; OMPL, FCL, urdfdom, yaml-cpp. Sources and public headers are listed.
set(GARRT_PLANNING_SOURCES
  planning/build_info.cpp
  planning/planning_context.cpp
  planning/goal_sampler.cpp
  planning/density_goal_region.cpp
  planning/ga_rrt.cpp
  planning/smoothing.cpp
  planning/metrics.cpp
  planning/gr_rrt_goals.cpp
  planning/experiment.cpp
  planning/benchmark_log.cpp
  robot/robot_model.cpp
  robot/opw_kinematics.cpp
  robot/numerical_ik.cpp
  scene/shape.cpp
  scene/scene.cpp
  scene/collision_world.cpp
  scene/render.cpp
  grasp/mug.cpp
  grasp/gripper.cpp
  grasp/grade_lookup.cpp
  grasp/grasp_quality.cpp
  grasp/graspmap.cpp
)
set(GARRT_PLANNING_HEADERS
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/build_info.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/planning_context.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/goal_sampler.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/density_goal_region.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/ga_rrt.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/smoothing.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/metrics.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/gr_rrt_goals.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/experiment.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/benchmark_log.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/planning.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot/robot_model.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot/ik_solutions.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot/opw_kinematics.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot/numerical_ik.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/robot/inverse_kinematics.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/scene.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/scene/shape.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/scene/scene.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/scene/collision_world.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/scene/render.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp/mug.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp/gripper.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp/grade_lookup.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp/grasp_quality.hpp
  ${PROJECT_SOURCE_DIR}/include/garrt/grasp/graspmap.hpp
)

add_library(garrt_planning ${GARRT_PLANNING_SOURCES})
add_library(garrt::planning ALIAS garrt_planning)
set_target_properties(garrt_planning PROPERTIES EXPORT_NAME planning POSITION_INDEPENDENT_CODE ON)
target_sources(garrt_planning PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include FILES ${GARRT_PLANNING_HEADERS})
# PUBLIC: the planning headers derive from OMPL classes. The installed package adds the OMPL
# include directories in garrtConfig.cmake (after find_dependency(ompl)).
target_include_directories(garrt_planning SYSTEM PUBLIC $<BUILD_INTERFACE:${OMPL_INCLUDE_DIR}>)
target_link_libraries(garrt_planning PUBLIC garrt::core
                      PRIVATE ${OMPL_LIBRARIES} fcl urdfdom::urdfdom_model yaml-cpp $<BUILD_INTERFACE:garrt_build_flags>)

# nanoflann (header-only) is used inside src/grasp/grade_lookup.cpp only. BUILD_INTERFACE keeps it
# out of the exported link interface of the static library, so garrtConfig.cmake need not find it.
find_package(nanoflann REQUIRED)
target_link_libraries(garrt_planning PRIVATE $<BUILD_INTERFACE:nanoflann::nanoflann>)

# urdfdom's CMake package has no version file: take the version from its pkg-config file.
set(GARRT_URDFDOM_VERSION "unknown")
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(GARRT_URDFDOM_PC QUIET urdfdom)
  if(GARRT_URDFDOM_PC_VERSION)
    set(GARRT_URDFDOM_VERSION "${GARRT_URDFDOM_PC_VERSION}")
  endif()
endif()
target_compile_definitions(garrt_planning PRIVATE GARRT_URDFDOM_VERSION="${GARRT_URDFDOM_VERSION}")
