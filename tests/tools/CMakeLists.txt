garrt_add_test(tools test_garrt_sample.cpp test_garrt_fit.cpp test_garrt_stroke.cpp)
target_compile_definitions(test_tools PRIVATE GARRT_SAMPLE_EXE="$<TARGET_FILE:garrt-sample>"
                                              GARRT_FIT_EXE="$<TARGET_FILE:garrt-fit>"
                                              GARRT_STROKE_EXE="$<TARGET_FILE:garrt-stroke>")
add_dependencies(test_tools garrt-sample garrt-fit garrt-stroke)
