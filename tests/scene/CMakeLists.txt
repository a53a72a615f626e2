garrt_add_test(scene
  test_shape.cpp
  test_collision_world.cpp
  test_scene.cpp
  test_render.cpp
  test_mug.cpp
  test_gripper.cpp)
target_link_libraries(test_scene PRIVATE garrt::planning)
if(TARGET garrt-scene)
  target_sources(test_scene PRIVATE test_garrt_scene.cpp)
  target_compile_definitions(test_scene PRIVATE GARRT_SCENE_EXE="$<TARGET_FILE:garrt-scene>")
  add_dependencies(test_scene garrt-scene)
endif()

# Fuzz driver of the scene, URDF, object and gripper parsers (a deterministic mutation loop).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE garrt::planning garrt_build_flags)
target_compile_definitions(fuzz_scene PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME scene.fuzz_scene COMMAND fuzz_scene --runs 2000)
set_tests_properties(scene.fuzz_scene PROPERTIES LABELS unit TIMEOUT 300)
