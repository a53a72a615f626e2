#include "garrt/motion/recording.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

#include "garrt/motion.hpp"  // the umbrella compiles and is self-contained
#include "garrt/stats/random.hpp"
#include "motion/synthetic_trial.hpp"

namespace {

using garrt::motion::LengthUnit;
using garrt::motion::OrientationFormat;
using garrt::motion::parse_recording;
using garrt::motion::Recording;
using ::testing::HasSubstr;

constexpr const char* kHeaderRow = "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz\n";

std::string error_of(const std::string& text, const garrt::motion::RecordingReadOptions& o = {}) {
  try {
    parse_recording(text, "rec.csv", o);
  } catch (const garrt::ParseError& e) {
    return e.what();
  }
  return "<no error>";
}

std::uint64_t bits(double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

TEST(Recording, ParsesHeaderCommentAndRows) {
  const std::string text = std::string("# sampling_rate_hz: 120\n# units: in; source: Polhemus G4\n# free text\n") + kHeaderRow +
                           "P01,patient,R,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "P01,patient,R,1,NC,M1,0,0,4,5,6,0,1,0,0\n"
                           "P01,patient,R,1,NC,M2,1,0.0083333,1.5,2,3,0.5,0.5,0.5,0.5\n"
                           "P01,patient,R,2,FR,M2,0,0,7,8,9,1,0,0,0\n";
  const Recording r = parse_recording(text, "rec.csv");
  EXPECT_EQ(r.header.sampling_rate_hz, 120.0);
  EXPECT_EQ(r.header.units, LengthUnit::inch);
  EXPECT_EQ(r.header.orientation, OrientationFormat::quaternion);
  ASSERT_EQ(r.header.comments.size(), 2u);
  EXPECT_EQ(r.header.comments[0], std::make_pair(std::string("source"), std::string("Polhemus G4")));
  EXPECT_EQ(r.header.comments[1].second, "free text");
  ASSERT_EQ(r.trials.size(), 2u);
  const auto& t = r.trials[0];
  EXPECT_EQ(t.subject, "P01");
  EXPECT_EQ(t.group, "patient");
  EXPECT_EQ(t.affected_side, "R");
  EXPECT_EQ(t.target, "NC");
  EXPECT_EQ(t.first_line, 5u);
  ASSERT_EQ(t.sensors.size(), 2u);
  const auto* m2 = t.sensor("M2");
  ASSERT_NE(m2, nullptr);
  ASSERT_EQ(m2->size(), 2u);
  EXPECT_EQ(m2->frame[1], 1);
  EXPECT_EQ(m2->time_s[1], 0.0083333);
  EXPECT_EQ(m2->position[1], Eigen::Vector3d(1.5, 2, 3));
  EXPECT_EQ(m2->line[1], 7u);
  EXPECT_EQ(r.trials[1].target, "FR");
  EXPECT_EQ(t.sensor("M5"), nullptr);
}

TEST(Recording, ColumnsInAnyOrderAndExtraColumnsIgnored) {
  const std::string text =
      "# sampling_rate: 100 Hz\n# units: mm\n"
      "qz,qy,qx,qw,z,y,x,time_s,frame,sensor,target,trial,affected_side,group,subject,comment\n"
      "0,0,0,1,3,2,1,0.5,50,M2,FC,7,,control,C01,hello\n";
  const Recording r = parse_recording(text, "rec.csv");
  EXPECT_EQ(r.header.sampling_rate_hz, 100.0);
  EXPECT_EQ(r.header.units, LengthUnit::mm);
  ASSERT_EQ(r.trials.size(), 1u);
  EXPECT_EQ(r.trials[0].affected_side, "");
  EXPECT_EQ(r.trials[0].sensors[0].position[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.trials[0].sensors[0].frame[0], 50);
}

TEST(Recording, EulerColumnsAreDetectedFromTheHeader) {
  const std::string text =
      "# sampling_rate_hz: 120\n# units: cm\n"
      "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,az,el,ro\n"
      "S,g,L,1,NC,M2,0,0,0,0,0,30,-20,110\n";
  const Recording r = parse_recording(text, "rec.csv");
  EXPECT_EQ(r.header.orientation, OrientationFormat::az_el_ro);
  const auto& q = r.trials[0].sensors[0].orientation[0];
  EXPECT_LT(garrt::geometry::rotation_angle(q, garrt::motion::quaternion_from_az_el_ro(30, -20, 110)), 1e-14);
  // Radians on request.
  const std::string rad =
      "# sampling_rate_hz: 120\n# units: cm\n# angle_units: rad\n"
      "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,az,el,ro\n"
      "S,g,L,1,NC,M2,0,0,0,0,0,0.5235987755982988,-0.3490658503988659,1.9198621771937625\n";
  const Recording rr = parse_recording(rad, "rec.csv");
  const auto& qr = rr.trials[0].sensors[0].orientation[0];
  EXPECT_LT(garrt::geometry::rotation_angle(qr, q), 1e-12);
}

TEST(Recording, MissingValuesAndBrokenQuaternionsAreMissingSamples) {
  const std::string text = std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow +
                           "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "S,g,,1,NC,M2,1,0.00833,,,,,,,\n"
                           "S,g,,1,NC,M2,2,0.01667,NaN,2,3,1,0,0,0\n"
                           "S,g,,1,NC,M2,3,0.025,1,2,3,0,0,0,0\n"
                           "S,g,,1,NC,M2,4,0.0333,1,2,3,1.0004,0,0,0\n";
  const Recording r = parse_recording(text, "rec.csv");
  const auto& s = r.trials[0].sensors[0];
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.missing, 3u);
  EXPECT_EQ(s.first_missing_line, 5u);
  EXPECT_EQ(s.frame[1], 4);
  EXPECT_NEAR(s.orientation[1].norm(), 1.0, 1e-15);  // within 1e-3 of unit length: normalised
}

// Rows dropped for their quaternion's length were reported later only as "N frames missing":
// the reader counts them apart, with the first one's line and length, for the analysis to say so.
TEST(Recording, RowsDroppedForTheQuaternionLengthAreCountedWithTheFirstLineAndLength) {
  const std::string text = std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow +
                           "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "S,g,,1,NC,M2,1,0.00833,,,,,,,\n"
                           "S,g,,1,NC,M2,2,0.01667,1,2,3,0.5,0,0,0\n"
                           "S,g,,1,NC,M2,3,0.025,1,2,3,0,0,0,0\n";
  const Recording r = parse_recording(text, "rec.csv");  // kept: a reference into a temporary dangled
  const auto& s = r.trials[0].sensors[0];
  EXPECT_EQ(s.missing, 3u);
  EXPECT_EQ(s.bad_quaternion, 2u);
  EXPECT_EQ(s.first_bad_quaternion_line, 6u);
  EXPECT_EQ(s.first_bad_quaternion_length, 0.5);
}

TEST(Recording, InconsistentLabelsWithinATrialAreRecordedNotThrown) {
  const std::string text = std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow +
                           "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "S,g,,1,FC,M2,1,0.00833,1,2,3,1,0,0,0\n";
  const Recording r = parse_recording(text, "rec.csv");
  ASSERT_EQ(r.trials.size(), 1u);
  EXPECT_THAT(r.trials[0].problem, HasSubstr("column target is 'NC' on line 4 but 'FC' on line 5"));
}

TEST(Recording, RowsOfATrialNeedNotBeContiguous) {
  const std::string text = std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow +
                           "A,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "B,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"
                           "A,g,,1,NC,M2,1,0.0083,1,2,3,1,0,0,0\n"
                           "A,g,,2,NC,M2,0,0,1,2,3,1,0,0,0\n";
  const Recording r = parse_recording(text, "rec.csv");
  ASSERT_EQ(r.trials.size(), 3u);
  EXPECT_EQ(r.trials[0].sensors[0].size(), 2u);
  EXPECT_EQ(r.trials[1].subject, "B");
  EXPECT_EQ(r.trials[2].trial, "2");
}

TEST(Recording, ErrorsNameFileLineAndColumn) {
  const std::string head = std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow;
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,0,1,abc,3,1,0,0,0\n"), "rec.csv:4: column y: not a number: 'abc'");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\nS,g,,1,NC,M2,1.5,0,1,2,3,1,0,0,0\n"),
            "rec.csv:5: column frame: not an integer: '1.5'");
  // 2⁶³ is an integer, beyond int64: it used to be called "not an integer".
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,9223372036854775808,0,1,2,3,1,0,0,0\n"),
            "rec.csv:4: column frame: out of range (beyond 64-bit integers): '9223372036854775808'");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,-9223372036854775809,0,1,2,3,1,0,0,0\n"),
            "rec.csv:4: column frame: out of range (beyond 64-bit integers): '-9223372036854775809'");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,,1,2,3,1,0,0,0\n"), "rec.csv:4: column time_s: empty");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,inf\n"), "rec.csv:4: column qz: not finite: 'inf'");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,0,1,2,3,1,0,0\n"), "rec.csv:4: expected 15 fields, found 14");
  EXPECT_EQ(error_of(head + ",g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"), "rec.csv:4: column subject: empty");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,,0,0,1,2,3,1,0,0,0\n"), "rec.csv:4: column sensor: empty");
  EXPECT_EQ(error_of(head + "S,g,,1,NC,M2,0,0,1e999,2,3,1,0,0,0\n"), "rec.csv:4: column x: not finite: '1e999'");
  EXPECT_EQ(error_of(head + "S,\"g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n"), "rec.csv:4: unterminated quoted field");
}

TEST(Recording, HeaderErrors) {
  EXPECT_EQ(error_of(""), "rec.csv: empty file: no header row");
  EXPECT_EQ(error_of("# sampling_rate_hz: 120\n# units: cm\n"), "rec.csv: empty file: no header row");
  EXPECT_THAT(error_of(std::string("# units: cm\n") + kHeaderRow), HasSubstr("rec.csv: no sampling rate"));
  EXPECT_THAT(error_of(std::string("# sampling_rate_hz: 120\n") + kHeaderRow), HasSubstr("rec.csv: no units"));
  EXPECT_EQ(error_of(std::string("# sampling_rate_hz: fast\n# units: cm\n") + kHeaderRow),
            "rec.csv:1: column sampling_rate_hz (header comment): not a number: 'fast'");
  EXPECT_EQ(error_of(std::string("# sampling_rate_hz: -5\n# units: cm\n") + kHeaderRow),
            "rec.csv:1: sampling rate must lie in (0, 1e6] Hz, got '-5'");
  EXPECT_EQ(error_of(std::string("# sampling_rate_hz: 120\n# units: furlong\n") + kHeaderRow),
            "rec.csv:2: unknown units 'furlong' (mm, cm, m, in)");
  const std::string c = "# sampling_rate_hz: 120\n# units: cm\n";
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,x,y,z,qw,qx,qy,qz\n"),
            "rec.csv:3: missing required column 'time_s'");
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z\n"),
            "rec.csv:3: missing orientation columns: qw,qx,qy,qz or az,el,ro");
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy\n"),
            "rec.csv:3: missing required column 'qz'");
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz,az,el,ro\n"),
            "rec.csv:3: both quaternion (qw,qx,qy,qz) and Euler (az,el,ro) columns");
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz,x\n"),
            "rec.csv:3: duplicate column 'x' (columns 9 and 16)");
  EXPECT_EQ(error_of(c + "subject,group,affected_side,trial,target,sensor,frame,time_s,x,y,z,qw,qx,qy,qz,\n"),
            "rec.csv:3: column 16 has an empty name");
}

TEST(Recording, ReadOptionsFillWhatTheHeaderLacks) {
  garrt::motion::RecordingReadOptions o;
  o.sampling_rate_hz = 240.0;
  o.units = LengthUnit::m;
  const Recording r = parse_recording(std::string(kHeaderRow) + "S,g,,1,NC,M2,0,0,1,2,3,1,0,0,0\n", "rec.csv", o);
  EXPECT_EQ(r.header.sampling_rate_hz, 240.0);
  EXPECT_EQ(r.header.units, LengthUnit::m);
  // The file's own values win.
  const Recording s = parse_recording(std::string("# sampling_rate_hz: 120\n# units: cm\n") + kHeaderRow, "rec.csv", o);
  EXPECT_EQ(s.header.sampling_rate_hz, 120.0);
  EXPECT_EQ(s.header.units, LengthUnit::cm);
}

TEST(Recording, WriteReadRoundTripIsBitExact) {
  garrt::motion::testing::SyntheticTrialSpec spec;
  spec.jitter_cm = 0.05;
  spec.jitter_deg = 0.1;
  spec.duration = 0.5;
  Recording rec;
  rec.header = garrt::motion::testing::header();
  rec.header.comments = {{"source", "test"}, {"", "free text"}};
  rec.trials.push_back(garrt::motion::testing::make_trial(spec, "S1", "1"));
  rec.trials.push_back(garrt::motion::testing::make_trial(spec, "S \"quoted\", name", "2"));
  rec.trials[1].affected_side = "L";
  std::ostringstream os;
  garrt::motion::write_recording(os, rec);
  const Recording back = parse_recording(os.str(), "rt.csv");
  EXPECT_EQ(back.header.sampling_rate_hz, 120.0);
  EXPECT_EQ(back.header.comments, rec.header.comments);
  ASSERT_EQ(back.trials.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(back.trials[t].subject, rec.trials[t].subject);
    EXPECT_EQ(back.trials[t].affected_side, rec.trials[t].affected_side);
    ASSERT_EQ(back.trials[t].sensors.size(), 3u);
    for (std::size_t s = 0; s < 3; ++s) {
      const auto& a = rec.trials[t].sensors[s];
      const auto& b = back.trials[t].sensors[s];
      EXPECT_EQ(a.name, b.name);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a.frame[i], b.frame[i]);
        EXPECT_EQ(bits(a.time_s[i]), bits(b.time_s[i]));
        for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(a.position[i][k]), bits(b.position[i][k]));
        // Unit quaternions are renormalised on read: equal to the last bit or two.
        EXPECT_LT((a.orientation[i] - b.orientation[i]).norm(), 1e-15);
      }
    }
  }
}

TEST(Recording, WritesRoundedAndEulerFormats) {
  garrt::motion::testing::SyntheticTrialSpec spec;
  spec.duration = 0.2;
  Recording rec;
  rec.header = garrt::motion::testing::header();
  rec.trials.push_back(garrt::motion::testing::make_trial(spec));
  garrt::motion::RecordingWriteOptions o;
  o.orientation = OrientationFormat::az_el_ro;
  o.position_decimals = 2;
  o.orientation_decimals = 3;
  o.time_decimals = 4;
  std::ostringstream os;
  garrt::motion::write_recording(os, rec, o);
  EXPECT_THAT(os.str(), HasSubstr("x,y,z,az,el,ro\n"));
  EXPECT_THAT(os.str(), HasSubstr("\nS1,control,,1,NC,M1,1,0.0083,"));
  const Recording back = parse_recording(os.str(), "rt.csv");
  EXPECT_EQ(back.header.orientation, OrientationFormat::az_el_ro);
  const auto& a = rec.trials[0].sensors[1];
  const auto& b = back.trials[0].sensors[1];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE((a.position[i] - b.position[i]).cwiseAbs().maxCoeff(), 0.005 + 1e-12);
    EXPECT_LT(garrt::geometry::rotation_angle(a.orientation[i], b.orientation[i]), 0.002 * 3.141592653589793 / 180.0);
  }
}

TEST(Recording, WriterRejectsInconsistentTracks) {
  Recording rec;
  rec.header = garrt::motion::testing::header();
  rec.trials.push_back(garrt::motion::testing::make_trial({}));
  rec.trials[0].sensors[0].time_s.pop_back();
  std::ostringstream os;
  EXPECT_THROW(garrt::motion::write_recording(os, rec), garrt::InvalidArgument);
  rec.header.sampling_rate_hz = 0.0;
  EXPECT_THROW(garrt::motion::write_recording(os, rec), garrt::InvalidArgument);
}

TEST(Recording, FileRoundTripAndMissingFile) {
  const std::filesystem::path dir = std::filesystem::path(GARRT_BINARY_DIR) / "motion_test_recording";
  std::filesystem::create_directories(dir);
  Recording rec;
  rec.header = garrt::motion::testing::header();
  garrt::motion::testing::SyntheticTrialSpec spec;
  spec.duration = 0.3;
  rec.trials.push_back(garrt::motion::testing::make_trial(spec));
  garrt::motion::write_recording(dir / "r.csv", rec);
  const Recording back = garrt::motion::read_recording(dir / "r.csv");
  EXPECT_EQ(back.source, (dir / "r.csv").string());
  EXPECT_EQ(back.trials.at(0).sensors.at(0).size(), rec.trials[0].sensors[0].size());
  EXPECT_THROW(garrt::motion::read_recording(dir / "absent.csv"), garrt::IoError);
  std::filesystem::remove_all(dir);
}

TEST(Recording, MutatedFilesParseOrThrowParseErrorAndNeverBreakTheAnalysis) {
  // A deterministic mutation fuzzer: every mutant either parses, and then every trial is analysed
  // to some status, or throws ParseError. Anything else (another exception, a sanitizer report,
  // a crash) fails.
  garrt::motion::testing::SyntheticTrialSpec spec;
  spec.duration = 1.6;
  spec.t0 = 0.3, spec.T = 0.6, spec.h0 = 0.4, spec.H = 0.6;
  spec.jitter_cm = 0.04;
  Recording rec;
  rec.header = garrt::motion::testing::header();
  rec.trials.push_back(garrt::motion::testing::make_trial(spec, "S1", "1"));
  std::ostringstream os;
  garrt::motion::RecordingWriteOptions rounded;  // the cohort generator's rounding (cohort_write_options())
  rounded.position_decimals = 2;
  rounded.orientation_decimals = 4;
  rounded.time_decimals = 4;
  garrt::motion::write_recording(os, rec, rounded);
  const std::string base = os.str();
  garrt::motion::TargetTable targets;
  targets.entries.push_back({"", "NC", {}, 0});
  {
    const Recording r = parse_recording(base, "base.csv");
    ASSERT_TRUE(garrt::motion::analyse_recording(r, targets).trials.at(0).accepted());
  }
  const std::string charset = "0123456789.-+eE,\n\"#nNaI \rM";
  const char* tokens[] = {"1e308", "-1e308", "9223372036854775807", "-9223372036854775808", "99999999999999999999",
                          "nan", "", "0", "1e-320", "M2", "M5", "NC", "FR"};
  auto g = garrt::stats::make_engine(2024);
  int parsed = 0, rejected_by_parser = 0;
  std::map<std::string, int> statuses;
  for (int iter = 0; iter < 1500; ++iter) {
    std::string text = base;
    const int mutations = 1 + static_cast<int>(garrt::stats::uniform_index(g, 4));
    for (int k = 0; k < mutations; ++k) {
      const std::size_t pos = garrt::stats::uniform_index(g, text.size());
      switch (garrt::stats::uniform_index(g, 5)) {
        case 0: text[pos] = charset[garrt::stats::uniform_index(g, charset.size())]; break;
        case 1: text.erase(pos, 1); break;
        case 2: {  // replace the field at pos by a token
          std::size_t b = text.rfind(',', pos), e = text.find_first_of(",\n", pos);
          b = b == std::string::npos ? 0 : b + 1;
          if (e == std::string::npos) e = text.size();
          if (b <= e) text.replace(b, e - b, tokens[garrt::stats::uniform_index(g, std::size(tokens))]);
          break;
        }
        case 3: {  // duplicate the line at pos
          const std::size_t b = text.rfind('\n', pos), e = text.find('\n', pos);
          if (b != std::string::npos && e != std::string::npos) text.insert(e, text.substr(b, e - b));
          break;
        }
        default: {  // delete a block of lines
          const std::size_t b = text.rfind('\n', pos);
          const std::size_t e = text.find('\n', pos + static_cast<std::size_t>(garrt::stats::uniform_index(g, 3000)));
          if (b != std::string::npos && e != std::string::npos && e > b) text.erase(b, e - b);
        }
      }
      if (text.empty()) text = base;
    }
    Recording r;
    try {
      r = parse_recording(text, "mutant.csv");
    } catch (const garrt::ParseError& e) {
      ++rejected_by_parser;
      EXPECT_THAT(e.what(), ::testing::StartsWith("mutant.csv")) << e.what();
      continue;
    }
    ++parsed;
    garrt::motion::TrialAnalysis a;
    try {
      a = garrt::motion::analyse_recording(r, targets);
    } catch (const garrt::ParseError& e) {  // the file contradicts itself (a rate its time stamps do not show)
      ++rejected_by_parser;
      EXPECT_THAT(e.what(), ::testing::StartsWith("mutant.csv")) << e.what();
      continue;
    }
    for (const auto& t : a.trials) ++statuses[garrt::motion::status_code(t.status)];
  }
  // The fuzzer reaches both sides and several kinds of rejection.
  EXPECT_GT(parsed, 50);
  EXPECT_GT(rejected_by_parser, 50);
  EXPECT_GE(statuses.size(), 4u);
}

}  // namespace
