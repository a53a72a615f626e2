# garrt::planning — compiled; OMPL, FCL, urdfdom, yaml-cpp. Sources and public headers are listed.
set(GARRT_PLANNING_SOURCES
  planning/build_info.cpp
  robot/robot_model.cpp
  robot/opw_kinematics.cpp
  robot/numerical_ik.cpp
  scene/shape.cpp
  scene/scene.cpp
  scene/collision_world.cpp
  scene/render.cpp
  grasp/mug.cpp
  grasp/gripper.cpp
)
set(GARRT_PLANNING_HEADERS
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/build_info.hpp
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
)

add_library(garrt_planning ${GARRT_PLANNING_SOURCES})
add_library(garrt::planning ALIAS garrt_planning)
set_target_properties(garrt_planning PROPERTIES EXPORT_NAME planning POSITION_INDEPENDENT_CODE ON)
target_sources(garrt_planning PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include FILES ${GARRT_PLANNING_HEADERS})
target_include_directories(garrt_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(garrt_planning PUBLIC garrt::core
                      PRIVATE ${OMPL_LIBRARIES} fcl urdfdom::urdfdom_model yaml-cpp $<BUILD_INTERFACE:garrt_build_flags>)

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
