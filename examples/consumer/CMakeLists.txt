# A separate project that uses an installed GARRT: find_package(garrt), then a module target.
# -DGARRT_CONSUMER_COMPONENTS="core;robot" asks for those components only (scripts/test does).
cmake_minimum_required(VERSION 3.16)
project(garrt_consumer LANGUAGES CXX)
if(GARRT_CONSUMER_COMPONENTS)
  find_package(garrt 0.1 REQUIRED COMPONENTS ${GARRT_CONSUMER_COMPONENTS})
else()
  find_package(garrt 0.1 REQUIRED)  # core, and every further component whose packages are found
endif()
add_executable(garrt-consumer main.cpp)
target_link_libraries(garrt-consumer PRIVATE garrt::core)
if(TARGET garrt::robot)
  # IK alone: garrt::robot needs urdfdom, not OMPL.
  add_executable(garrt-consumer-ik ik.cpp)
  target_link_libraries(garrt-consumer-ik PRIVATE garrt::robot)
endif()
if(TARGET garrt::planning)
  # The planner's context: OMPL's libraries as this machine's find_package(ompl) gives them.
  add_executable(garrt-consumer-plan plan.cpp)
  target_link_libraries(garrt-consumer-plan PRIVATE garrt::planning)
endif()
# Which components were loaded (scripts/test reads this line).
foreach(c core robot scene planning)
  if(garrt_${c}_FOUND)
    list(APPEND loaded ${c})
  endif()
endforeach()
message(STATUS "garrt components: ${loaded}")
