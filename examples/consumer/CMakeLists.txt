# A separate project that uses an installed GARRT: find_package(garrt), then a module target.
cmake_minimum_required(VERSION 3.16)
project(garrt_consumer LANGUAGES CXX)
find_package(garrt 0.1 REQUIRED)
add_executable(garrt-consumer main.cpp)
target_link_libraries(garrt-consumer PRIVATE garrt::core)
if(TARGET garrt::robot)
  # IK alone: garrt::robot needs urdfdom, not OMPL.
  add_executable(garrt-consumer-ik ik.cpp)
  target_link_libraries(garrt-consumer-ik PRIVATE garrt::robot)
endif()
