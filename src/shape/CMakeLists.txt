# garrt::shape — collision primitives and triangle meshes (below robot, grasp and scene).
garrt_module(shape SOURCES shape.cpp DEPS garrt::base Eigen3::Eigen)
