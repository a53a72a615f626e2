garrt_add_test(shape test_shape.cpp)
