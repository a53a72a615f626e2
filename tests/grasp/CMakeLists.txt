# The mug and gripper models, grasp quality, graspability maps, grade look-up, GR-RRT goal model.
garrt_add_test(grasp test_mug.cpp test_gripper.cpp test_grasp_quality.cpp test_graspmap.cpp test_grade_lookup.cpp
               test_gr_rrt_goal_model.cpp test_mesh_grasp.cpp)
