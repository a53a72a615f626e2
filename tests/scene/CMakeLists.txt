garrt_add_test(scene test_collision_world.cpp test_sphere_checker.cpp test_scene.cpp test_render.cpp test_mesh_obstacle.cpp test_robot_meshes.cpp)

# Fuzz driver of the scene, URDF, object and gripper parsers (a deterministic mutation loop).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE garrt::scene garrt_build_flags)
target_compile_definitions(fuzz_scene PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_test(NAME scene.fuzz_scene COMMAND fuzz_scene --runs 2000)
set_tests_properties(scene.fuzz_scene PROPERTIES LABELS unit TIMEOUT 300)
