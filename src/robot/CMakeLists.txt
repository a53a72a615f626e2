# garrt::robot — URDF robot model, forward kinematics, OPW and numerical inverse kinematics.
garrt_module(robot
  SOURCES robot_model.cpp urdf_mesh.cpp kinematic_chain.cpp opw_kinematics.cpp numerical_ik.cpp inverse_kinematics.cpp
  DEPS garrt::shape garrt::geometry
  PRIVATE_DEPS garrt::io urdfdom::urdfdom_model)
