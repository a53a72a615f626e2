#pragma once
/// @file
/// Umbrella header of garrt::io: atomic file output, CSV tables, grasp / pose CSV files.

#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"
#include "garrt/io/pose_csv.hpp"
