add_executable(bench_robot bench_robot.cpp)
target_link_libraries(bench_robot PRIVATE garrt::scene benchmark::benchmark garrt_build_flags)
target_compile_definitions(bench_robot PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
