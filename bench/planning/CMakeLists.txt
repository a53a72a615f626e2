# Planning benchmarks: one GA-RRT plan in env1 and env4.
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE garrt::planning benchmark::benchmark garrt_build_flags)
target_compile_definitions(bench_planning PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
