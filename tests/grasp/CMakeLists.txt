# Grasp quality, graspability maps and grade look-up (garrt::planning).

# Grade look-up and the GR-RRT goal model (engineer B).
garrt_add_test(lookup test_grade_lookup.cpp test_gr_rrt_goal_model.cpp)
target_link_libraries(test_lookup PRIVATE garrt::planning)

# Grasp quality, graspability maps and garrt-graspmap (engineer A).
garrt_add_test(grasp test_grasp_quality.cpp test_graspmap.cpp)
target_link_libraries(test_grasp PRIVATE garrt::planning)
if(TARGET garrt-graspmap)
  target_sources(test_grasp PRIVATE test_garrt_graspmap.cpp)
  target_compile_definitions(test_grasp PRIVATE GARRT_GRASPMAP_EXE="$<TARGET_FILE:garrt-graspmap>")
  add_dependencies(test_grasp garrt-graspmap)
endif()
