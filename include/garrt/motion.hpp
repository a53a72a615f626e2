#pragma once
/// @file
/// Umbrella header of garrt::motion: reach-to-grasp recordings and targets, zero-phase
/// Butterworth filtering, kinematics, segmentation, smoothness and other measures, the per-trial
/// analysis with its trials.csv, and the group analysis of the stroke report.

#include "garrt/motion/analysis.hpp"
#include "garrt/motion/butterworth.hpp"
#include "garrt/motion/euler.hpp"
#include "garrt/motion/group_analysis.hpp"
#include "garrt/motion/kinematics.hpp"
#include "garrt/motion/measures.hpp"
#include "garrt/motion/recording.hpp"
#include "garrt/motion/segmentation.hpp"
#include "garrt/motion/smoothness.hpp"
#include "garrt/motion/targets.hpp"
#include "garrt/motion/trials_csv.hpp"
#include "garrt/motion/units.hpp"
