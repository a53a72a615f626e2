garrt_add_test(motion
  test_euler.cpp test_recording.cpp test_targets.cpp test_butterworth.cpp test_kinematics.cpp
  test_segmentation.cpp test_smoothness.cpp test_measures.cpp test_analysis.cpp test_trials_csv.cpp test_cohort.cpp test_group_analysis.cpp)
