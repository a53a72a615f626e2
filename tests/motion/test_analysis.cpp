#include "garrt/motion/analysis.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "garrt/io/atomic_file.hpp"
#include "motion/synthetic_trial.hpp"

namespace {

using namespace garrt::motion;
namespace syn = garrt::motion::testing;
using ::testing::HasSubstr;

TargetTable targets() {
  TargetTable t;
  t.source = "targets.csv";
  t.entries.push_back({"", "NC", {Eigen::Vector3d(5.0, 40.0, 0.0), garrt::geometry::identity_quaternion()}, 0});
  return t;
}

TrialResult analyse(const TrialRecording& t, const TargetTable& tt = targets(), const AnalysisOptions& o = {},
                    TrialSignals* s = nullptr) {
  return analyse_trial(t, syn::header(), tt, o, s);
}

void erase_frames(SensorTrack& s, std::size_t begin, std::size_t end) {
  auto cut = [&](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end)); };
  cut(s.frame);
  cut(s.time_s);
  cut(s.position);
  cut(s.orientation);
  cut(s.line);
}

SensorTrack& track(TrialRecording& t, const char* name) { return t.sensor_or_add(name); }

TEST(Analysis, AcceptedTrialEventsMeasuresAndPose) {
  const syn::SyntheticTrialSpec spec;
  const TrialRecording trial = syn::make_trial(spec);
  TrialSignals signals;
  const TrialResult r = analyse(trial, targets(), {}, &signals);
  ASSERT_TRUE(r.accepted()) << status_code(r.status) << ": " << r.detail;
  EXPECT_TRUE(r.detail.empty());
  const auto want = syn::expected_events(spec);
  EXPECT_NEAR(r.events.onset_s * spec.fs, static_cast<double>(want.onset), 1.0 + 1e-9);
  EXPECT_NEAR(r.events.offset_s * spec.fs, static_cast<double>(want.offset), 1.0 + 1e-9);
  EXPECT_NEAR(r.events.closure_s * spec.fs, static_cast<double>(want.closure), 1.0 + 1e-9);
  EXPECT_NEAR(r.events.peak_speed_s, spec.t0 + 0.5 * spec.T, 1.0 / spec.fs);
  EXPECT_EQ(r.events.closure_threshold, 0.01);
  // Measures of a single minimum-jerk reach.
  const double distance = (spec.end - spec.start).norm();
  EXPECT_NEAR(r.measures.peak_speed, 1.875 * distance / spec.T, 0.01 * 1.875 * distance / spec.T);
  EXPECT_NEAR(r.measures.movement_time_s, (syn::falling_crossing(0.1) - syn::rising_crossing(0.1)) * spec.T, 2.0 / spec.fs);
  EXPECT_EQ(r.measures.velocity_peaks, 1);
  EXPECT_EQ(r.measures.movement_units, 1);
  EXPECT_NEAR(r.measures.path_length_ratio, 1.0, 1e-3);
  EXPECT_NEAR(r.measures.trunk_displacement, spec.trunk_shift, 0.05 * spec.trunk_shift);
  EXPECT_LT(r.measures.sparc, -1.0);
  EXPECT_GT(r.measures.sparc, -2.0);
  EXPECT_TRUE(std::isfinite(r.measures.ldlj));
  EXPECT_NEAR(r.measures.hand_peak_angular_speed_deg_s, 1.875 * spec.hand_angle / spec.H * 180.0 / 3.141592653589793,
              0.02 * 1.875 * spec.hand_angle / spec.H * 180.0 / 3.141592653589793);
  // Final pose: the wrist is at rest at `end` by closure time; target-centred = minus the target.
  ASSERT_TRUE(r.target_T_wrist.has_value());
  EXPECT_LT((r.target_T_wrist->position - (spec.end - Eigen::Vector3d(5.0, 40.0, 0.0))).norm(), 1e-3);
  EXPECT_LT(garrt::geometry::rotation_angle(r.target_T_wrist->orientation, spec.wrist_orientation), 1e-6);
  EXPECT_GE(r.target_T_wrist->orientation[0], 0.0);
  // Signals for figures.
  EXPECT_EQ(signals.time_s.size(), trial.sensors[0].size());
  EXPECT_EQ(signals.wrist_speed.size(), signals.time_s.size());
  EXPECT_NEAR(*std::max_element(signals.wrist_speed.begin(), signals.wrist_speed.end()), r.measures.peak_speed, 1e-12);
}

TEST(Analysis, TargetFrameWithRotationAndUnits) {
  // A target rotated 90° about z and given in metres: the pose is expressed in its frame, in cm.
  const syn::SyntheticTrialSpec spec;
  TargetTable t;
  t.units = LengthUnit::m;
  const garrt::geometry::Quaternion rz = garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 3.141592653589793 / 2);
  t.entries.push_back({"S1", "NC", {Eigen::Vector3d(0.05, 0.40, 0.0), rz}, 0});
  const TrialResult r = analyse(syn::make_trial(spec), t);
  ASSERT_TRUE(r.accepted()) << r.detail;
  const garrt::geometry::Pose world_T_target{Eigen::Vector3d(5.0, 40.0, 0.0), rz};
  const garrt::geometry::Pose want = world_T_target.inverse() * garrt::geometry::Pose{spec.end, spec.wrist_orientation};
  EXPECT_LT((r.target_T_wrist->position - want.position).norm(), 1e-3);
  EXPECT_LT(garrt::geometry::rotation_angle(r.target_T_wrist->orientation, want.orientation), 1e-6);
}

TEST(Analysis, ShortGapsAreInterpolated) {
  TrialRecording t = syn::make_trial({});
  erase_frames(track(t, "M2"), 100, 104);  // 4 frames ≤ 0.05 s · 120 = 6
  erase_frames(track(t, "M1"), 30, 36);    // 6 frames
  const TrialResult r = analyse(t);
  ASSERT_TRUE(r.accepted()) << r.detail;
  const TrialResult full = analyse(syn::make_trial({}));
  EXPECT_NEAR(r.events.onset_s, full.events.onset_s, 1e-9);
  EXPECT_NEAR(r.measures.peak_speed, full.measures.peak_speed, 0.01 * full.measures.peak_speed);
}

TEST(Analysis, FrameNumbersBeyondTwoToThe53AreExact) {
  // Frames counted from 2⁵³ + 1, where doubles step by 2: the steps must still be one frame each,
  // and the trial the same as from frame 0 but for its times.
  TrialRecording t = syn::make_trial({});
  const TrialResult from_zero = analyse(t);
  ASSERT_TRUE(from_zero.accepted()) << from_zero.detail;
  constexpr std::int64_t kOffset = (std::int64_t{1} << 53) + 1;
  for (SensorTrack& s : t.sensors)
    for (std::int64_t& f : s.frame) f += kOffset;
  const TrialResult far = analyse(t);
  ASSERT_TRUE(far.accepted()) << status_code(far.status) << ": " << far.detail;
  EXPECT_DOUBLE_EQ(far.events.onset_s, from_zero.events.onset_s);
  EXPECT_DOUBLE_EQ(far.measures.peak_speed, from_zero.measures.peak_speed);
  EXPECT_DOUBLE_EQ(far.measures.movement_time_s, from_zero.measures.movement_time_s);
}

// Timestamp jitter of ±0.3 frame (±2.5 ms at 120 Hz) rejected every trial: consecutive steps were
// compared, so two stamps 0.3 frame off either way made a step 0.6 frame off. Each stamp is now
// compared with the line fitted to the sensor's time stamps.
TEST(Analysis, TimeStampJitterWithinHalfAFrameIsAccepted) {
  TrialRecording t = syn::make_trial({});
  for (SensorTrack& s : t.sensors)
    for (std::size_t i = 0; i < s.size(); ++i) s.time_s[i] += (i % 2 == 0 ? 0.3 : -0.3) / 120.0;
  const TrialResult r = analyse(t);
  EXPECT_TRUE(r.accepted()) << status_code(r.status) << ": " << r.detail;
  track(t, "M2").time_s[50] += 0.35 / 120.0;  // 0.65 frame late, still before frame 51's stamp
  const TrialResult late = analyse(t);
  EXPECT_EQ(late.status, TrialStatus::sampling_mismatch);
  EXPECT_THAT(late.detail, HasSubstr("sensor M2: time 0.42208333 s of frame 50 is 0.6"));
  EXPECT_THAT(late.detail, HasSubstr(" frames from the line fitted to the sensor's time stamps (at most 0.5 at 120 Hz)"));
}

// A header rate 25 % off the time stamps' was accepted (each step within half a frame): every time
// and speed was wrong. The overall rate must now be the header's within 1 %.
TEST(Analysis, TimeStampsAtAnotherRateThanTheHeadersAreRejected) {
  const TrialRecording t = syn::make_trial({});
  const TrialResult r = analyse_trial(t, syn::header(150.0), targets());
  EXPECT_EQ(r.status, TrialStatus::sampling_mismatch) << r.detail;
  EXPECT_EQ(r.detail, "sensor M2: the time stamps show 120 Hz (2.492 s for frames 0 to 299), the header 150 Hz "
                      "(more than 1 % apart)");
  EXPECT_TRUE(analyse_trial(t, syn::header(120.0 * 1.008), targets()).accepted());  // within 1 %
  EXPECT_EQ(analyse_trial(t, syn::header(120.0 * 1.012), targets()).status, TrialStatus::sampling_mismatch);
}

// The same as a property of the file: when most of its sensor tracks disagree with the header,
// the header is wrong and the recording is refused (ParseError: exit 2 in garrt-stroke); a trial
// whose clock alone disagrees is rejected.
TEST(Analysis, AHeaderRateTheTimeStampsContradictIsRefused) {
  Recording rec;
  rec.source = "rec.csv";
  rec.header = syn::header(150.0);
  rec.trials = {syn::make_trial({}, "S1", "1"), syn::make_trial({}, "S1", "2")};
  try {
    analyse_recording(rec, targets());
    ADD_FAILURE() << "no ParseError";
  } catch (const garrt::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "rec.csv: the header's sampling rate, 150 Hz, disagrees with the time stamps, which "
                                     "show 120 Hz (median of 6 sensor tracks; 6 more than 1 % from the header): correct "
                                     "'# sampling_rate_hz'");
  }
  rec.header = syn::header(120.0);
  for (SensorTrack& s : rec.trials[1].sensors)
    for (double& x : s.time_s) x *= 0.8;
  const TrialAnalysis a = analyse_recording(rec, targets());
  EXPECT_TRUE(a.trials[0].accepted());
  EXPECT_EQ(a.trials[1].status, TrialStatus::sampling_mismatch);
}

// Rows dropped for their quaternion's length were reported only as "N frames missing".
TEST(Analysis, AGapSaysHowManyRowsWereDroppedForTheQuaternionLength) {
  TrialRecording t = syn::make_trial({});
  SensorTrack& s = track(t, "M2");
  erase_frames(s, 100, 120);
  s.missing = s.bad_quaternion = 20;
  s.first_missing_line = s.first_bad_quaternion_line = 304;
  s.first_bad_quaternion_length = 0.0;
  const TrialResult r = analyse(t);
  EXPECT_EQ(r.status, TrialStatus::gap);
  EXPECT_THAT(r.detail, HasSubstr("missing after t = 0.825 s; 20 rows of the sensor dropped for a quaternion length not "
                                  "within 1e-3 of 1, the first (line 304) of length 0"));
  TrialRecording u = syn::make_trial({});
  SensorTrack& hand = track(u, "M1");
  erase_frames(hand, 0, 30);
  hand.missing = hand.bad_quaternion = 30;
  hand.first_missing_line = hand.first_bad_quaternion_line = 7;
  hand.first_bad_quaternion_length = 2.5;
  hand.bad_quaternion = 1;  // the other 29 rows were empty
  EXPECT_THAT(analyse(u).detail, HasSubstr("sensor M1 starts 30 frames (0.25 s) after the other sensors; 1 row of the "
                                           "sensor dropped for a quaternion length not within 1e-3 of 1, the first (line "
                                           "7) of length 2.5"));
}

// A per-subject target row whose subject the recordings spell otherwise (P1 for P01) was silently
// passed over for the shared row: such rows are listed.
TEST(Analysis, PerSubjectTargetRowsNoTrialUsesAreListed) {
  Recording rec;
  rec.header = syn::header();
  rec.trials = {syn::make_trial({}, "S01", "1")};
  TargetTable t = targets();
  t.entries.push_back({"S1", "NC", {}, 3});
  t.entries.push_back({"S01", "FC", {}, 4});
  t.entries.push_back({"", "FC", {}, 5});  // shared rows are defaults: never listed
  t.entries.push_back({"S01", "NC", {Eigen::Vector3d(5.0, 40.0, 0.0), garrt::geometry::identity_quaternion()}, 6});
  const TrialAnalysis a = analyse_recording(rec, t);
  ASSERT_EQ(a.unused_target_rows.size(), 2u);
  EXPECT_EQ(a.unused_target_rows[0].subject, "S1");
  EXPECT_EQ(a.unused_target_rows[0].line, 3u);
  EXPECT_EQ(a.unused_target_rows[1].target, "FC");
  EXPECT_EQ(a.unused_target_rows[1].line, 4u);
}

TEST(Analysis, RejectsWithReasons) {
  struct Case {
    const char* what;
    TrialStatus status;
    const char* detail;
    std::function<void(TrialRecording&)> spoil;
  };
  const std::vector<Case> cases = {
      {"missing sensor", TrialStatus::missing_sensor, "sensor M5 has no rows",
       [](TrialRecording& t) { t.sensors.pop_back(); }},
      {"empty sensor", TrialStatus::recording_failure, "sensor M1 has no valid sample (7 rows",
       [](TrialRecording& t) {
         SensorTrack& s = track(t, "M1");
         erase_frames(s, 0, s.size());
         s.missing = 7;
       }},
      {"time not increasing", TrialStatus::time_not_increasing, "sensor M2: time 0.8333333",
       [](TrialRecording& t) { track(t, "M2").time_s[101] = track(t, "M2").time_s[100]; }},
      {"frame not increasing", TrialStatus::time_not_increasing, "sensor M1: frame 99 does not follow frame 99",
       [](TrialRecording& t) { track(t, "M1").frame[100] = 99; }},
      {"gap", TrialStatus::gap, "sensor M2: 20 frames (0.1667 s) missing after t = 0.825 s",
       [](TrialRecording& t) { erase_frames(track(t, "M2"), 100, 120); }},
      {"late sensor", TrialStatus::gap, "sensor M5 starts 30 frames (0.25 s) after the other sensors",
       [](TrialRecording& t) { erase_frames(track(t, "M5"), 0, 30); }},
      {"early end", TrialStatus::gap, "sensor M1 ends 40 frames",
       [](TrialRecording& t) {
         SensorTrack& s = track(t, "M1");
         erase_frames(s, s.size() - 40, s.size());
       }},
      {"sampling", TrialStatus::sampling_mismatch, "sensor M2: the time stamps show 60 Hz (4.983 s for frames 0 to 299), the header 120 Hz",
       [](TrialRecording& t) {
         for (double& x : track(t, "M2").time_s) x *= 2.0;
       }},
      {"jump", TrialStatus::recording_failure, "sensor M2 jumps 50 cm",
       [](TrialRecording& t) { track(t, "M2").position[10] += Eigen::Vector3d(50, 0, 0); }},
      {"flip", TrialStatus::recording_failure, "sensor M1 turns 180 deg",
       [](TrialRecording& t) {
         auto& q = track(t, "M1").orientation[10];
         q = garrt::geometry::multiply(garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitX(), 3.141592653589793), q);
       }},
      {"too short", TrialStatus::too_short, "9 frames; the zero-phase filter needs more than 9",
       [](TrialRecording& t) {
         for (SensorTrack& s : t.sensors) erase_frames(s, 9, s.size());
       }},
      {"unknown target", TrialStatus::unknown_target, "target 'XX' is not in targets.csv for subject 'S1'",
       [](TrialRecording& t) { t.target = "XX"; }},
      {"inconsistent", TrialStatus::inconsistent_metadata, "column target",
       [](TrialRecording& t) { t.problem = "column target is 'NC' on line 4 but 'FC' on line 5"; }},
  };
  for (const Case& c : cases) {
    TrialRecording t = syn::make_trial({});
    c.spoil(t);
    const TrialResult r = analyse(t);
    EXPECT_EQ(r.status, c.status) << c.what << ": " << r.detail;
    EXPECT_THAT(r.detail, HasSubstr(c.detail)) << c.what;
    EXPECT_FALSE(r.target_T_wrist.has_value()) << c.what;
  }
}

TEST(Analysis, RejectsKinematicFailures) {
  {  // No movement: the wrist stays put.
    syn::SyntheticTrialSpec s;
    s.end = s.start;
    s.jitter_cm = 0.04;
    const TrialResult r = analyse(syn::make_trial(s));
    EXPECT_EQ(r.status, TrialStatus::no_movement) << r.detail;
    EXPECT_THAT(r.detail, HasSubstr("peak wrist speed"));
  }
  {  // The recording starts during the movement.
    TrialRecording t = syn::make_trial({});
    for (SensorTrack& s : t.sensors) erase_frames(s, 0, 90);
    EXPECT_EQ(analyse(t).status, TrialStatus::movement_at_start);
  }
  {  // The recording ends during the movement.
    TrialRecording t = syn::make_trial({});
    for (SensorTrack& s : t.sensors) erase_frames(s, 150, s.size());
    const TrialResult r = analyse(t);
    EXPECT_EQ(r.status, TrialStatus::no_offset) << r.detail;
    EXPECT_TRUE(std::isfinite(r.events.onset_s));  // what was found before is kept
    EXPECT_TRUE(std::isnan(r.events.offset_s));
  }
  {  // The hand keeps turning: no closure.
    syn::SyntheticTrialSpec s;
    s.H = 5.0;  // still turning fast at the end of the 2.5 s recording
    s.hand_angle = 8.0;
    const TrialResult r = analyse(syn::make_trial(s));
    EXPECT_EQ(r.status, TrialStatus::no_closure) << r.detail;
    EXPECT_TRUE(std::isfinite(r.measures.sparc));  // measures were computed
  }
  {  // The hand does not rotate at all.
    syn::SyntheticTrialSpec s;
    s.hand_angle = 0.0;
    const TrialResult r = analyse(syn::make_trial(s));
    EXPECT_EQ(r.status, TrialStatus::no_closure);
    EXPECT_THAT(r.detail, HasSubstr("does not rotate"));
  }
}

TEST(Analysis, TrunkSensorOptional) {
  TrialRecording t = syn::make_trial({});
  t.sensors.pop_back();
  AnalysisOptions o;
  o.trunk_sensor.clear();
  const TrialResult r = analyse(t, targets(), o);
  ASSERT_TRUE(r.accepted()) << r.detail;
  EXPECT_TRUE(std::isnan(r.measures.trunk_displacement));
}

TEST(Analysis, InvalidOptionsThrow) {
  AnalysisOptions o;
  o.filter_order = 0;
  EXPECT_THROW(analyse(syn::make_trial({}), targets(), o), garrt::InvalidArgument);
  o = {};
  o.wrist_sensor.clear();
  EXPECT_THROW(analyse(syn::make_trial({}), targets(), o), garrt::InvalidArgument);
  o = {};
  o.cutoff_hz = 70.0;
  EXPECT_THROW(analyse(syn::make_trial({}), targets(), o), garrt::InvalidArgument);
}

// One sensor named for two roles was accepted and gave measures of nothing (the hand's rotation
// as the wrist's, a trunk displacement that is the wrist's path).
TEST(Analysis, OneSensorInTwoRolesIsRefusedNamingBoth) {
  auto message = [](const AnalysisOptions& o) {
    try {
      analyse(syn::make_trial({}), targets(), o);
    } catch (const garrt::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  AnalysisOptions o;
  o.hand_sensor = o.wrist_sensor;
  EXPECT_THAT(message(o), HasSubstr("wrist_sensor and hand_sensor both name sensor 'M2'"));
  o = {};
  o.trunk_sensor = o.wrist_sensor;
  EXPECT_THAT(message(o), HasSubstr("trunk_sensor and wrist_sensor both name sensor 'M2'"));
  o = {};
  o.trunk_sensor = o.hand_sensor;
  EXPECT_THAT(message(o), HasSubstr("trunk_sensor and hand_sensor both name sensor 'M1'"));
  o = {};
  o.trunk_sensor.clear();
  EXPECT_EQ(message(o), "(no error)");
}

TEST(Analysis, WholeRecordingFromFiles) {
  const std::filesystem::path dir = std::filesystem::path(GARRT_BINARY_DIR) / "motion_test_analysis";
  std::filesystem::create_directories(dir);
  Recording rec;
  rec.header = syn::header();
  rec.trials.push_back(syn::make_trial({}, "S1", "1"));
  rec.trials.push_back(syn::make_trial({}, "S1", "2"));
  rec.trials[1].target = "FR";
  write_recording(dir / "rec.csv", rec);
  write_targets(dir / "targets.csv", targets());
  const TrialAnalysis a = analyse_files(dir / "rec.csv", dir / "targets.csv");
  ASSERT_EQ(a.trials.size(), 2u);
  EXPECT_EQ(a.accepted_count(), 1u);
  EXPECT_EQ(a.trials[1].status, TrialStatus::unknown_target);
  EXPECT_EQ(a.units, LengthUnit::cm);
  EXPECT_EQ(a.sampling_rate_hz, 120.0);
  EXPECT_EQ(a.trials[0].first_line, 4u);
  // A file that cannot be parsed is an error naming line and column.
  garrt::io::write_file_atomically(dir / "bad.csv",
                                   "# sampling_rate_hz: 120\n# units: cm\n"
                                   "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz\n"
                                   "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\nS,g,,1,NC,M2,1,0.0083,1,2,3,one,0,0,0\n");
  try {
    analyse_files(dir / "bad.csv", dir / "targets.csv");
    ADD_FAILURE() << "no ParseError";
  } catch (const garrt::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.csv").string() + ":5: column qw: not a number: 'one'");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
