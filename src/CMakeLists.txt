# The modules, in dependency order (docs/design.md draws the graph). Each folder declares one
# target with garrt_module() (cmake/GarrtModule.cmake).

# garrt::base — the error types and the constants (include/garrt/error.hpp, constants.hpp).
garrt_module(base HEADERS ${PROJECT_SOURCE_DIR}/include/garrt/error.hpp ${PROJECT_SOURCE_DIR}/include/garrt/constants.hpp)

add_subdirectory(stats)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(density)
add_subdirectory(dpmm)
add_subdirectory(motion)
# The synthetic cohort generator of garrt-cohort: a private static library (src/cohort/).
add_subdirectory(cohort)

if(GARRT_BUILD_ROBOT)
  # Private helper of the YAML readers (scene, object, gripper); never installed.
  add_library(garrt_yaml INTERFACE)
  target_include_directories(garrt_yaml INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(garrt_yaml INTERFACE yaml-cpp garrt::base)
  add_subdirectory(shape)
  add_subdirectory(robot)
  add_subdirectory(grasp)
  add_subdirectory(scene)
  add_subdirectory(view)
endif()
if(GARRT_BUILD_PLANNING)
  add_subdirectory(planning)
endif()
