garrt_add_test(motion
  test_euler.cpp test_recording.cpp test_targets.cpp test_butterworth.cpp test_kinematics.cpp
  test_segmentation.cpp test_smoothness.cpp test_measures.cpp test_analysis.cpp test_trials_csv.cpp test_group_analysis.cpp)
target_link_libraries(test_motion PRIVATE garrt_cohort)  # test_group_analysis builds its input with the cohort generator
