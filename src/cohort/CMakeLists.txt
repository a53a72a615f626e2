# The SYNTHETIC reach-to-grasp cohort generator (garrt-cohort and its tests): a plain static
# library, private to the project (not a garrt_module: neither installed nor exported). Users
# include "cohort/cohort.hpp".
add_library(garrt_cohort STATIC cohort.cpp)
target_include_directories(garrt_cohort PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(garrt_cohort PUBLIC garrt::motion garrt::stats PRIVATE garrt_build_flags)
target_compile_features(garrt_cohort PUBLIC cxx_std_17)
