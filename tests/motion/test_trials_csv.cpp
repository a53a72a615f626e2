#include "garrt/motion/trials_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "garrt/io/csv.hpp"
#include "motion/synthetic_trial.hpp"

namespace {

using namespace garrt::motion;
namespace syn = garrt::motion::testing;
using ::testing::HasSubstr;

TrialAnalysis two_trials() {
  Recording rec;
  rec.source = "rec.csv";
  rec.header = syn::header();
  rec.trials.push_back(syn::make_trial({}, "S1", "1"));
  rec.trials.push_back(syn::make_trial({}, "S1", "2"));
  rec.trials[1].target = "XX, unknown";
  TargetTable t;
  t.source = "targets.csv";
  t.entries.push_back({"", "NC", {Eigen::Vector3d(5, 40, 0), garrt::geometry::identity_quaternion()}, 0});
  return analyse_recording(rec, t);
}

TEST(TrialsCsv, ColumnsRowsAndEmptyFields) {
  const TrialAnalysis a = two_trials();
  std::ostringstream os;
  write_trials_csv(os, a);
  const std::string text = os.str();
  EXPECT_THAT(text, HasSubstr("# units: cm (x, y, z, trunk_displacement), cm/s (peak_speed)"));
  EXPECT_THAT(text, HasSubstr("# recordings: rec.csv\n# targets: targets.csv\n"));
  EXPECT_THAT(text, HasSubstr("Butterworth low-pass order 2, 6 Hz, zero phase (filtfilt, scipy padding)"));
  const garrt::io::CsvTable csv = garrt::io::parse_csv(text, "trials.csv");
  EXPECT_EQ(csv.header, trials_csv_columns());
  ASSERT_EQ(csv.rows.size(), 2u);
  auto col = [&](const std::string& name) {
    const auto it = std::find(csv.header.begin(), csv.header.end(), name);
    EXPECT_NE(it, csv.header.end()) << name;
    return static_cast<std::size_t>(it - csv.header.begin());
  };
  const auto& ok = csv.rows[0];
  const auto& bad = csv.rows[1];
  EXPECT_EQ(ok[col("accepted")], "1");
  EXPECT_EQ(ok[col("reason")], "");
  EXPECT_EQ(bad[col("accepted")], "0");
  EXPECT_EQ(bad[col("reason")], "unknown_target");
  EXPECT_EQ(bad[col("target")], "XX, unknown");  // quoted and read back
  EXPECT_THAT(bad[col("detail")], HasSubstr("is not in targets.csv"));
  EXPECT_EQ(bad[col("x")], "");
  EXPECT_EQ(bad[col("movement_units")], "");
  // Numbers read back to the same doubles.
  const TrialResult& r = a.trials[0];
  EXPECT_EQ(garrt::io::parse_double(ok[col("onset_s")], "t", 1, "onset_s"), r.events.onset_s);
  EXPECT_EQ(garrt::io::parse_double(ok[col("sparc")], "t", 1, "sparc"), r.measures.sparc);
  EXPECT_EQ(garrt::io::parse_double(ok[col("qw")], "t", 1, "qw"), r.target_T_wrist->orientation[0]);
  EXPECT_EQ(ok[col("velocity_peaks")], "1");
}

TEST(TrialsCsv, AcceptedPosesForTheFit) {
  const TrialAnalysis a = two_trials();
  const garrt::io::PoseTable p = accepted_poses(a);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.extra_names, (std::vector<std::string>{"subject", "group", "affected_side", "target", "trial"}));
  EXPECT_EQ(p.extra_values[0][4], "1");
  EXPECT_EQ(p.poses[0].position, a.trials[0].target_T_wrist->position);
  EXPECT_EQ(accepted_poses(a, "patient").size(), 0u);
  EXPECT_EQ(accepted_poses(a, "control").size(), 1u);
  // It is a valid pose table: write it and read it back.
  std::ostringstream os;
  garrt::io::write_pose_csv(os, p);
  EXPECT_EQ(garrt::io::parse_pose_csv(os.str(), "poses.csv").size(), 1u);
}

TEST(TrialsCsv, FileOutputIsAtomic) {
  const std::filesystem::path dir = std::filesystem::path(GARRT_BINARY_DIR) / "motion_test_trials_csv";
  std::filesystem::create_directories(dir);
  write_trials_csv(dir / "trials.csv", two_trials());
  EXPECT_EQ(garrt::io::read_csv(dir / "trials.csv").rows.size(), 2u);
  EXPECT_THROW(write_trials_csv(dir / "missing-dir" / "trials.csv", two_trials()), garrt::IoError);
  std::filesystem::remove_all(dir);
}

}  // namespace
