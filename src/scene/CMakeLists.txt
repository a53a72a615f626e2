# garrt::scene — scene files, FCL collision checking, SVG pictures. No OMPL.
garrt_module(scene
  SOURCES scene.cpp scene_file.cpp collision_world.cpp sphere_checker.cpp render.cpp
  DEPS garrt::robot garrt::grasp garrt::shape
  PRIVATE_DEPS $<BUILD_INTERFACE:garrt_yaml> yaml-cpp fcl nlohmann_json::nlohmann_json)
# The broad phase's lane loops take square roots; without errno they run on SIMD packets.
set_source_files_properties(sphere_checker.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
