garrt_add_test(geometry test_quaternion.cpp test_pose.cpp test_units.cpp)
