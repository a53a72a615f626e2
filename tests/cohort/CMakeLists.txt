# The synthetic cohort generator (src/cohort/, target garrt_cohort).
garrt_add_test(cohort test_cohort.cpp)
target_link_libraries(test_cohort PRIVATE garrt_cohort)
