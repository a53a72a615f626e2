# GA-RRT planner, goal regions, metrics and experiments (garrt::planning).
garrt_add_test(planning
  test_metrics.cpp
  test_goal_sampler.cpp
  test_density_goal_region.cpp
  test_ga_rrt.cpp
  test_experiment.cpp
  test_benchmark_log.cpp)
target_link_libraries(test_planning PRIVATE garrt::planning)
if(TARGET garrt-plan)
  target_sources(test_planning PRIVATE test_garrt_plan.cpp)
  target_compile_definitions(test_planning PRIVATE GARRT_PLAN_EXE="$<TARGET_FILE:garrt-plan>")
  add_dependencies(test_planning garrt-plan)
endif()
