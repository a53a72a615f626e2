garrt_add_test(density test_mixture.cpp test_density_json.cpp test_sampling.cpp)
