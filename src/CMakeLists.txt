# garrt::planning — compiled; OMPL, FCL, urdfdom, yaml-cpp. Sources and public headers are listed.
set(GARRT_PLANNING_SOURCES
  planning/build_info.cpp
)
set(GARRT_PLANNING_HEADERS
  ${PROJECT_SOURCE_DIR}/include/garrt/planning/build_info.hpp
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
