# garrt::motion — reach-to-grasp recordings: filtering, segmentation, measures, group analysis.
garrt_module(motion
  SOURCES analysis.cpp butterworth.cpp csv_fields.hpp euler.cpp fft.cpp format.cpp group_analysis.cpp
          header_comment.cpp header_comment.hpp kinematics.cpp measures.cpp recording.cpp segmentation.cpp
          smoothness.cpp targets.cpp trials_csv.cpp
  DEPS garrt::dpmm garrt::io garrt::geometry Eigen3::Eigen)
