#pragma once
/// @file
/// A SYNTHETIC reach-to-grasp cohort shaped like the thesis's (ch. 5): patients after stroke and
/// healthy controls reach from rest beside the body to four targets (NC, FC, FL, FR) and grasp
/// them, recorded by five 6-DOF sensors at 120 Hz (M1 index MCP, M2 distal forearm, M3 upper arm,
/// M4 acromion, M5 sternum). Used to test the analysis end to end; data/recordings/README.md
/// describes the bundled output and the structure put in.
///
/// World frame: x to the subject's right, y forward, z up, origin at the front edge of the
/// table's top, centimetres. Structure of the final wrist (M2) configurations, target-centred:
///  - controls reach with the right hand; NC, FC and FL share one grasp configuration, FR has
///    another (about 7 cm and 40° away);
///  - patients reach with the affected arm; their grasp does not depend on the target but on the
///    side (right arm vs left arm: mirror-image configurations, about 18 cm and 68° apart);
///  - patients vary much more (per trial and per subject) than controls.
/// Kinematics: minimum-jerk transport (Flash & Hogan 1985) with a curved path; patients make 2–4
/// overlapping sub-movements (a primary one aimed with an error, then corrections), are slower
/// and more variable, and move the trunk more; hand closure follows the end of transport.
/// Tracker: static error (about 2 mm, 0.5° RMS, constant within a trial), white jitter, rounded
/// output, occasional dropped frames; a few defective trials (sensor drop-out, subject not waiting,
/// no movement, duplicated time stamp) that the analysis must reject.
///
/// Every trial draws from its own stream make_engine(seed, stream(subject, target, repetition)),
/// so a cohort with fewer repetitions is an exact subset of the full one.
///
/// Private to the project (target garrt_cohort, src/cohort/): used by the garrt-cohort tool and
/// its tests, neither installed nor exported. Namespace garrt::motion, next to the types it fills.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "garrt/geometry/pose.hpp"
#include "garrt/motion/recording.hpp"
#include "garrt/motion/targets.hpp"

namespace garrt::motion {

/// What to generate.
struct CohortSpec {
  std::uint64_t seed = 1;
  int patients = 15;                 ///< thesis: 15 patients (9 right-affected, 6 left, Table 13)
  int controls = 13;                 ///< thesis: 13 right-handed controls
  int repetitions_per_target = 20;   ///< repetitions generated per target; trial numbers stay those of a
                                     ///< 2 × 40-trial session (two sets of 10 per target, shuffled)
  int session_repetitions = 20;      ///< repetitions per target in the full session (trial numbering)
  double sampling_rate_hz = 120.0;
  std::vector<std::string> sensors = {"M1", "M2", "M5"};  ///< which of M1..M5 to write
  double static_position_error_cm = 0.2;   ///< RMS of the per-trial static position error (3-D)
  double static_orientation_error_deg = 0.5;  ///< RMS of the per-trial static rotation error
  double jitter_position_cm = 0.04;        ///< white noise per axis and sample
  double jitter_orientation_deg = 0.05;    ///< white rotation noise per axis and sample
  double dropped_frame_probability = 0.004;  ///< a frame missing for all sensors (bursts of 1–4)
  bool defects = true;                      ///< inject the defective trials
  int threads = 1;                          ///< subjects generated in parallel; the output does not depend on it
};

/// What was put into one trial: labels, the generating structure, and the events and final pose
/// of the noiseless, unfiltered signals under the analysis's definitions (10 % / 1 %).
struct TrialTruth {
  std::string subject, group, affected_side, target, trial;
  std::string cluster;        ///< control_A (NC, FC, FL), control_FR, patient_R, patient_L
  std::string defect;         ///< empty, or dropout, no_wait, no_movement, time_glitch
  int submovements = 0;
  double onset_s = std::numeric_limits<double>::quiet_NaN();
  double offset_s = std::numeric_limits<double>::quiet_NaN();
  double closure_s = std::numeric_limits<double>::quiet_NaN();
  double peak_speed = std::numeric_limits<double>::quiet_NaN();         ///< cm/s
  double trunk_displacement = std::numeric_limits<double>::quiet_NaN(); ///< cm, generated
  /// M2 pose at the truth closure (noiseless), target-centred, w ≥ 0: the generated grasp
  /// configuration, less any final adjustment still to come (the grasp itself when closure is NaN).
  geometry::Pose target_T_wrist;
};

/// A generated cohort.
struct SyntheticCohort {
  Recording recording;
  TargetTable targets;
  std::vector<TrialTruth> truth;  ///< one per trial, in recording order
};

/// Generates the cohort described in the file comment.
/// @throws InvalidArgument for non-positive counts, repetitions above session_repetitions, a
///         non-positive sampling rate, or a sensor name other than M1..M5; whatever generating a
///         subject throws (std::bad_alloc), in every thread, the first subject's in subject order.
SyntheticCohort generate_cohort(const CohortSpec& spec);

/// The cohort without its trials: the recording's header (no trials) and the targets, as
/// generate_cohort() gives them. @throws InvalidArgument as generate_cohort().
SyntheticCohort cohort_frame(const CohortSpec& spec);

/// Receives one subject's trials and their truth (in recording order); may move from them.
using SubjectSink = std::function<void(std::vector<TrialRecording>& trials, std::vector<TrialTruth>& truth)>;

/// Generates the cohort's trials subject by subject and hands each subject's to `sink` in subject
/// order, so that memory holds only the subjects being generated (one per thread, about 10 MB each
/// at 20 repetitions) instead of the whole cohort (28 subjects: 280 MB). cohort_frame() plus these
/// trials is generate_cohort(). A subject that throws in a worker thread (std::bad_alloc) ends the
/// generation after the other workers' subjects: the first exception in subject order is rethrown.
/// @throws InvalidArgument as generate_cohort(); what `sink` or generating a subject throws.
void generate_cohort_subjects(const CohortSpec& spec, const SubjectSink& sink);

/// Number formatting of the bundled cohort files: positions to 0.01 cm, quaternion components to
/// 1e-4 and times to 0.1 ms, far below the tracker noise put in (2 mm, 0.5°), at half the size of
/// shortest exact text.
RecordingWriteOptions cohort_write_options();

/// Writes the generator's truth table: labels, cluster, defect, sub-movements, truth events,
/// peak speed, trunk displacement and the noiseless wrist pose at closure (target-centred).
void write_truth_csv(std::ostream& os, const std::vector<TrialTruth>& truth);

/// The comment lines and the header row of write_truth_csv(), and its rows, for writing the table
/// subject by subject.
void write_truth_header(std::ostream& os);
void write_truth_rows(std::ostream& os, const std::vector<TrialTruth>& truth);

/// Writes the truth table to a file through io::AtomicFile.
/// @throws IoError if the file cannot be written.
void write_truth_csv(const std::filesystem::path& path, const std::vector<TrialTruth>& truth);

}  // namespace garrt::motion
