# garrt::motion — reach-to-grasp recordings: filtering, segmentation, measures, group analysis.
garrt_module(motion DEPS garrt::dpmm garrt::io)
