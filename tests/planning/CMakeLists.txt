# GA-RRT planner, goal regions, metrics and experiments (garrt::planning).
garrt_add_test(planning
  test_metrics.cpp
  test_goal_sampler.cpp
  test_density_goal_region.cpp
  test_ga_rrt.cpp
  test_experiment.cpp
  test_benchmark_log.cpp
  test_planner_harness.cpp
  test_broad_phase.cpp)
