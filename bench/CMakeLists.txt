find_package(benchmark REQUIRED)
add_executable(bench_stats bench_stats.cpp)
target_link_libraries(bench_stats PRIVATE garrt::core benchmark::benchmark garrt_build_flags)
