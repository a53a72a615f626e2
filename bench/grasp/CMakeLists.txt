# Grasp grading and grade look-up benchmarks.

# Grade look-up (engineer B): GradeLookup::nearest on a 20,000-entry map, and the tree's build time.
add_executable(bench_lookup bench_lookup.cpp)
target_link_libraries(bench_lookup PRIVATE garrt::grasp benchmark::benchmark garrt_build_flags)

# Grasp grading (engineer A): GraspQuality::grade over the standard map's candidates, and the map.
add_executable(bench_grasp bench_grasp.cpp)
target_link_libraries(bench_grasp PRIVATE garrt::grasp benchmark::benchmark garrt_build_flags)
target_compile_definitions(bench_grasp PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
