garrt_add_test(tools test_garrt_sample.cpp test_garrt_fit.cpp)
target_compile_definitions(test_tools PRIVATE GARRT_SAMPLE_EXE="$<TARGET_FILE:garrt-sample>"
                                              GARRT_FIT_EXE="$<TARGET_FILE:garrt-fit>")
add_dependencies(test_tools garrt-sample garrt-fit)
