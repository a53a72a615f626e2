garrt_add_test(robot
  test_robot_model.cpp
  test_ik_solutions.cpp
  test_opw_kinematics.cpp
  test_numerical_ik.cpp
  test_inverse_kinematics.cpp
  test_ur5.cpp
  test_urdf_mesh.cpp)
