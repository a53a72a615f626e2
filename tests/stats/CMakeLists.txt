garrt_add_test(stats
  test_random.cpp test_special.cpp test_bessel.cpp test_von_mises_fisher.cpp test_gaussian.cpp
  test_gamma.cpp test_wishart.cpp test_adaptive_rejection.cpp test_slice.cpp)
