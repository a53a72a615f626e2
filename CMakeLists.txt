cmake_minimum_required(VERSION 3.23)
project(garrt VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Bayesian grasp-affordance densities and goal-sampling motion planning")

set(GARRT_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(GARRT_TOP_LEVEL ON)
endif()

option(GARRT_BUILD_TESTS "Build the unit tests" ${GARRT_TOP_LEVEL})
option(GARRT_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${GARRT_TOP_LEVEL})
option(GARRT_BUILD_TOOLS "Build the command-line tools" ON)
option(GARRT_BUILD_ROBOT "Build garrt::shape, robot, grasp, scene (need FCL, urdfdom, yaml-cpp, nanoflann)" ON)
option(GARRT_BUILD_PLANNING "Build garrt::planning (needs OMPL besides GARRT_BUILD_ROBOT)" ON)
# The 3-D HTML viewer (garrt-view, garrt-scene --html) bundles its JavaScript with node and npm.
find_program(GARRT_NODE node)
find_program(GARRT_NPM npm)
set(GARRT_VIEW_DEFAULT OFF)
if(GARRT_NODE AND GARRT_NPM)
  set(GARRT_VIEW_DEFAULT ON)
endif()
option(GARRT_BUILD_VIEW "Build garrt-view and garrt-scene --html (need node and npm; with GARRT_BUILD_ROBOT)" ${GARRT_VIEW_DEFAULT})
option(GARRT_WERROR "Treat warnings as errors" OFF)
option(GARRT_NATIVE "Compile with -march=native" OFF)
option(GARRT_PYTHON "Build the Python module (import garrt) where pybind11 is found" ON)
set(GARRT_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------------------------
# Dependencies of garrt::core: header-only libraries only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)              # Boost.Math is header-only
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)

# Warning and sanitizer flags, applied to this project's own targets only (never exported).
add_library(garrt_build_flags INTERFACE)
target_compile_options(garrt_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(GARRT_WERROR)
  target_compile_options(garrt_build_flags INTERFACE -Werror)
endif()
if(GARRT_NATIVE)
  target_compile_options(garrt_build_flags INTERFACE -march=native)
endif()
if(GARRT_BUILD_PLANNING AND NOT GARRT_BUILD_ROBOT)
  message(FATAL_ERROR "GARRT_BUILD_PLANNING needs GARRT_BUILD_ROBOT")
endif()
if(GARRT_SANITIZE)
  target_compile_options(garrt_build_flags INTERFACE -fsanitize=${GARRT_SANITIZE} -fno-omit-frame-pointer
                                                     -fno-sanitize-recover=all)
  target_link_options(garrt_build_flags INTERFACE -fsanitize=${GARRT_SANITIZE})
endif()
# Fuzz targets (tests/io/fuzz_pose_csv.cpp, tests/fuzz/) as libFuzzer programs: clang only
# (scripts/fuzz). Every library is compiled with libFuzzer's coverage instrumentation too, so that
# the fuzzer is guided by the parsers' edges, not only by those of the small target files.
option(GARRT_LIBFUZZER "Build the fuzz targets as libFuzzer targets (clang -fsanitize=fuzzer)" OFF)
if(GARRT_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GARRT_LIBFUZZER needs clang (-fsanitize=fuzzer); the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(garrt_build_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()

# ---------------------------------------------------------------------------------------------
# The modules (src/<module>/CMakeLists.txt, one target each; docs/design.md).
include(cmake/GarrtModule.cmake)
if(GARRT_BUILD_ROBOT)
  find_package(fcl REQUIRED)
  find_package(assimp REQUIRED)   # mesh files (garrt::shape, private)
  find_package(urdfdom REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nanoflann REQUIRED)
endif()
if(GARRT_BUILD_PLANNING)
  find_package(ompl REQUIRED)   # lowercase; gives OMPL_INCLUDE_DIRS / OMPL_LIBRARIES only
endif()
add_subdirectory(src)
if(GARRT_BUILD_VIEW AND NOT (GARRT_NODE AND GARRT_NPM AND GARRT_BUILD_ROBOT))
  message(STATUS "garrt-view: node, npm or GARRT_BUILD_ROBOT missing: the 3-D viewer (garrt-view, garrt-scene --html) and its browser tests are not built")
  set(GARRT_BUILD_VIEW OFF)
elseif(NOT GARRT_BUILD_VIEW)
  message(STATUS "garrt-view: GARRT_BUILD_VIEW is off (node and npm not found?): the 3-D viewer and its browser tests are not built")
endif()
if(GARRT_BUILD_VIEW AND GARRT_BUILD_TOOLS)
  add_subdirectory(web/viewer ${CMAKE_BINARY_DIR}/web/viewer)
endif()

# garrt::core — the umbrella of the modules that need no compiled third-party library:
# stats, geometry, io, density, dpmm, motion (Eigen, Boost headers, nlohmann-json only).
add_library(garrt_core INTERFACE)
add_library(garrt::core ALIAS garrt_core)
set_target_properties(garrt_core PROPERTIES EXPORT_NAME core)
target_link_libraries(garrt_core INTERFACE garrt::base garrt::stats garrt::geometry garrt::io garrt::density
                                           garrt::dpmm garrt::motion)

# ---------------------------------------------------------------------------------------------
if(GARRT_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(tools)
endif()
if(GARRT_PYTHON)
  add_subdirectory(python)  # skips itself, with a message, where it cannot be built
endif()
if(GARRT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GARRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------------------------
# Install and export: find_package(garrt) then target_link_libraries(app garrt::core).
# One export set per dependency group, so that garrtConfig.cmake looks for a group's third-party
# packages only when its targets are loaded (README, "Using the library from CMake"):
#   core     base stats geometry io density dpmm motion, garrt::core  Eigen, Boost headers, nlohmann-json
#   robot    shape robot                                              + assimp, urdfdom
#   scene    grasp scene view                                         + yaml-cpp, FCL
#   planning planning                                                 + OMPL
set(GARRT_GROUP_core garrt_base garrt_stats garrt_geometry garrt_io garrt_density garrt_dpmm garrt_motion garrt_core)
set(GARRT_GROUP_robot garrt_shape garrt_robot)
set(GARRT_GROUP_scene garrt_grasp garrt_scene garrt_view)
set(GARRT_GROUP_planning garrt_planning)
get_property(GARRT_EXPORT_TARGETS GLOBAL PROPERTY GARRT_MODULES)
foreach(target IN LISTS GARRT_EXPORT_TARGETS)
  set(grouped OFF)
  foreach(group core robot scene planning)
    if(target IN_LIST GARRT_GROUP_${group})
      set(grouped ON)
    endif()
  endforeach()
  if(NOT grouped)
    message(FATAL_ERROR "${target}: not in an export group (GARRT_GROUP_* in ${CMAKE_CURRENT_LIST_FILE})")
  endif()
endforeach()
set(GARRT_GROUPS "")  # the groups this build installs, for garrtConfig.cmake
foreach(group core robot scene planning)
  set(targets "")
  foreach(target IN LISTS GARRT_GROUP_${group})
    if(TARGET ${target})
      list(APPEND targets ${target})
    endif()
  endforeach()
  if(targets)
    install(TARGETS ${targets} EXPORT garrt-${group}-targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT garrt-${group}-targets NAMESPACE garrt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
    list(APPEND GARRT_GROUPS ${group})
  endif()
endforeach()
configure_package_config_file(cmake/garrtConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/garrtConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/garrtConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/garrtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/garrtConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
