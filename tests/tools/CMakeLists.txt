garrt_add_test(tools test_garrt_sample.cpp)
target_compile_definitions(test_tools PRIVATE GARRT_SAMPLE_EXE="$<TARGET_FILE:garrt-sample>")
add_dependencies(test_tools garrt-sample)
