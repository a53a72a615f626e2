# garrt::shape — collision primitives and triangle meshes (below robot, grasp and scene); mesh
# files through assimp (private: assimp stays out of the headers).
garrt_module(shape SOURCES shape.cpp mesh_file.cpp DEPS garrt::base Eigen3::Eigen PRIVATE_DEPS assimp::assimp)
