# garrt::grasp — the mug and gripper models, the grasp-quality measure, graspability maps, the
# grade look-up and the GR-RRT goal model. No OMPL.
garrt_module(grasp
  SOURCES mug.cpp object.cpp mesh_solid.cpp gripper.cpp grade_lookup.cpp grasp_quality.cpp graspmap.cpp
  DEPS garrt::robot garrt::shape garrt::io garrt::density
  PRIVATE_DEPS $<BUILD_INTERFACE:garrt_yaml> yaml-cpp $<BUILD_INTERFACE:nanoflann::nanoflann>)
