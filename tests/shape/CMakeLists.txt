garrt_add_test(shape test_shape.cpp test_mesh_file.cpp test_mesh_pipe.cpp)
