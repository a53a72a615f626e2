#pragma once
/// @file
/// trials.csv of the stroke report (docs/stroke.md; columns in docs/motion.md) and
/// the accepted final wrist poses as a pose table for garrt-fit.
///
/// One row per trial, in recording order: labels, `accepted` (1/0), `reason` (status_code(),
/// empty when accepted), `detail`, event times, measures, and the wrist pose at closure in the
/// target-centred frame (x,y,z,qw,qx,qy,qz, w ≥ 0). Values that were not computed are empty
/// fields. Numbers are written as shortest exact text.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "garrt/io/pose_csv.hpp"
#include "garrt/motion/analysis.hpp"
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// The columns of trials.csv, in order.
const std::vector<std::string>& trials_csv_columns();

/// Writes trials.csv: a header comment (sources, sampling rate, units, filter), the header row
/// and one row per trial. The stream's state is left for the caller to check.
void write_trials_csv(std::ostream& os, const TrialAnalysis& analysis);

/// Writes trials.csv through io::AtomicFile (the file appears only when complete).
/// @throws IoError if the file cannot be created or written.
void write_trials_csv(const std::filesystem::path& path, const TrialAnalysis& analysis);

/// The final wrist poses of the accepted trials as a pose table (the input of garrt-fit), with the
/// extra columns subject, group, affected_side, target, trial.
/// @param group if not empty, only trials of this group.
io::PoseTable accepted_poses(const TrialAnalysis& analysis, const std::string& group = {});

}  // namespace garrt::motion
