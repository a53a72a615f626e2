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
option(GARRT_BUILD_PLANNING "Build garrt::planning (needs OMPL, FCL, urdfdom)" ON)
option(GARRT_WERROR "Treat warnings as errors" OFF)
option(GARRT_NATIVE "Compile with -march=native" OFF)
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
if(GARRT_SANITIZE)
  target_compile_options(garrt_build_flags INTERFACE -fsanitize=${GARRT_SANITIZE} -fno-omit-frame-pointer
                                                     -fno-sanitize-recover=all)
  target_link_options(garrt_build_flags INTERFACE -fsanitize=${GARRT_SANITIZE})
endif()

# ---------------------------------------------------------------------------------------------
# garrt::core — statistics, geometry, density model and file I/O, header-only.
set(GARRT_CORE_HEADERS
  include/garrt/error.hpp
  include/garrt/stats.hpp
  include/garrt/stats/random.hpp
  include/garrt/stats/bessel.hpp
  include/garrt/stats/special.hpp
  include/garrt/stats/von_mises_fisher.hpp
  include/garrt/stats/gaussian.hpp
  include/garrt/stats/gamma.hpp
  include/garrt/stats/wishart.hpp
  include/garrt/stats/adaptive_rejection.hpp
  include/garrt/stats/slice.hpp
  include/garrt/stats/detail/bessel_series.hpp
  include/garrt/stats/detail/gauss_legendre.hpp
  include/garrt/geometry.hpp
  include/garrt/geometry/quaternion.hpp
  include/garrt/geometry/pose.hpp
  include/garrt/density.hpp
  include/garrt/density/mixture.hpp
  include/garrt/density/density_json.hpp
  include/garrt/density/sampling.hpp
  include/garrt/density/gaussian_mixture_em.hpp
  include/garrt/grasp/gr_rrt_goal_model.hpp
  include/garrt/io.hpp
  include/garrt/io/atomic_file.hpp
  include/garrt/io/csv.hpp
  include/garrt/io/pose_csv.hpp
  include/garrt/io/sha256.hpp
  include/garrt/dpmm.hpp
  include/garrt/dpmm/data.hpp
  include/garrt/dpmm/diagnostics.hpp
  include/garrt/dpmm/fit.hpp
  include/garrt/dpmm/fit_io.hpp
  include/garrt/dpmm/gibbs.hpp
  include/garrt/dpmm/options.hpp
  include/garrt/dpmm/priors.hpp
  include/garrt/dpmm/state.hpp
  include/garrt/dpmm/summary.hpp
  include/garrt/motion.hpp
  include/garrt/motion/analysis.hpp
  include/garrt/motion/butterworth.hpp
  include/garrt/motion/cohort.hpp
  include/garrt/motion/euler.hpp
  include/garrt/motion/group_analysis.hpp
  include/garrt/motion/kinematics.hpp
  include/garrt/motion/measures.hpp
  include/garrt/motion/recording.hpp
  include/garrt/motion/segmentation.hpp
  include/garrt/motion/smoothness.hpp
  include/garrt/motion/targets.hpp
  include/garrt/motion/trials_csv.hpp
  include/garrt/motion/units.hpp
  include/garrt/motion/detail/fft.hpp
  include/garrt/motion/detail/format.hpp
  include/garrt/motion/detail/header_comment.hpp
)
add_library(garrt_core INTERFACE)
add_library(garrt::core ALIAS garrt_core)
set_target_properties(garrt_core PROPERTIES EXPORT_NAME core)
target_include_directories(garrt_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(garrt_core INTERFACE Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
target_compile_features(garrt_core INTERFACE cxx_std_17)
target_sources(garrt_core INTERFACE FILE_SET HEADERS BASE_DIRS include FILES ${GARRT_CORE_HEADERS})

# ---------------------------------------------------------------------------------------------
# garrt::planning — compiled; OMPL, FCL and urdfdom.
if(GARRT_BUILD_PLANNING)
  find_package(ompl REQUIRED)   # lowercase; gives OMPL_INCLUDE_DIRS / OMPL_LIBRARIES only
  find_package(fcl REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(yaml-cpp REQUIRED)
  add_subdirectory(src)
endif()

# ---------------------------------------------------------------------------------------------
if(GARRT_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(tools)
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
set(GARRT_EXPORT_TARGETS garrt_core)
if(GARRT_BUILD_PLANNING)
  list(APPEND GARRT_EXPORT_TARGETS garrt_planning)
endif()
install(TARGETS ${GARRT_EXPORT_TARGETS} EXPORT garrtTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT garrtTargets NAMESPACE garrt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
set(GARRT_HAS_PLANNING ${GARRT_BUILD_PLANNING})
configure_package_config_file(cmake/garrtConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/garrtConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/garrtConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/garrtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/garrtConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/garrt)
