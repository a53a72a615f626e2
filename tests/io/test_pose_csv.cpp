#include "garrt/io/pose_csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/io.hpp"  // the umbrella compiles and is self-contained

namespace fs = std::filesystem;
using garrt::geometry::Pose;
using garrt::geometry::Quaternion;
using garrt::io::parse_pose_csv;
using garrt::io::PoseTable;
using ::testing::StartsWith;

namespace {

constexpr const char* kHeader = "x,y,z,qw,qx,qy,qz";

std::string pose_error(std::string_view text) {
  try {
    parse_pose_csv(text, "grasps.csv");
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

/// Every number of a and b equal bit for bit, and the text columns equal.
void expect_identical(const PoseTable& a, const PoseTable& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.quality.size(), b.quality.size());
  EXPECT_EQ(a.extra_names, b.extra_names);
  EXPECT_EQ(a.extra_values, b.extra_values);
  for (std::size_t r = 0; r < a.size(); ++r) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bits(a.poses[r].position[k]), bits(b.poses[r].position[k])) << r;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(bits(a.poses[r].orientation[k]), bits(b.poses[r].orientation[k])) << r;
    if (!a.quality.empty()) {
      ASSERT_EQ(bits(a.quality[r]), bits(b.quality[r])) << r;
    }
  }
}

std::string to_text(const PoseTable& t) {
  std::ostringstream os;
  garrt::io::write_pose_csv(os, t);
  return os.str();
}

/// Random table: positions over many magnitudes, random unit quaternions (not exactly unit
/// length in floating point), grades, and awkward extra text.
PoseTable random_table(std::size_t n, std::uint64_t seed, bool with_quality, bool with_extras) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  PoseTable t;
  if (with_extras) t.extra_names = {"type", "note, with comma", "id"};
  const std::vector<std::string> notes = {"", "plain", "a,b", "\"quoted\"", " spaced ", "two\nlines", "#hash", "ünïcode"};
  for (std::size_t i = 0; i < n; ++i) {
    Pose p;
    for (int k = 0; k < 3; ++k) p.position[k] = normal(rng) * std::pow(10.0, exponent(rng));
    Quaternion q(normal(rng), normal(rng), normal(rng), normal(rng));
    p.orientation = q / q.norm();
    t.poses.push_back(p);
    if (with_quality) t.quality.push_back(i % 17 == 0 ? 1.0 : (i % 19 == 0 ? 0.0 : unit(rng)));
    if (with_extras) {
      t.extra_values.push_back({i % 2 ? "power" : "precision", notes[i % notes.size()], std::to_string(i)});
    }
  }
  return t;
}

/// A fresh directory under the system temporary directory, unique per test, removed afterwards.
class PoseCsvFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("garrt-io-") + info->test_suite_name() + "-" + info->name() + "-" +
                                        std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// ---------------------------------------------------------------------------------------------
// Reading

TEST(PoseCsv, ReadsPosesInFileOrder) {
  const PoseTable t = parse_pose_csv(std::string(kHeader) + "\n1,2,3,1,0,0,0\n-4.5,5e2,0.25,0,0,0,-1\n", "g.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_FALSE(t.has_quality());
  EXPECT_TRUE(t.extra_names.empty());
  EXPECT_TRUE(t.extra_values.empty());
  EXPECT_EQ(t.poses[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.poses[0].orientation, Quaternion(1, 0, 0, 0));
  EXPECT_EQ(t.poses[1].position, Eigen::Vector3d(-4.5, 500, 0.25));
  EXPECT_EQ(t.poses[1].orientation, Quaternion(0, 0, 0, -1));  // sign kept, not canonicalised
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{2, 3}));
}

TEST(PoseCsv, ColumnsInAnotherOrderWithQualityAndExtras) {
  const std::string text =
      "# wrist poses, object frame, cm\n"
      "type,qz,quality,x,qy,subject,y,qx,z,qw\n"
      "power,0.5,0.9,10,0.5,s01,20,0.5,30,0.5\n"
      "precision,0,0.25,-1,1,s02,-2,0,-3,0\n";
  const PoseTable t = parse_pose_csv(text, "g.csv");
  ASSERT_EQ(t.size(), 2u);
  ASSERT_TRUE(t.has_quality());
  EXPECT_EQ(t.quality, (std::vector<double>{0.9, 0.25}));
  EXPECT_EQ(t.poses[0].position, Eigen::Vector3d(10, 20, 30));
  EXPECT_EQ(t.poses[0].orientation, Quaternion(0.5, 0.5, 0.5, 0.5));
  EXPECT_EQ(t.poses[1].position, Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(t.poses[1].orientation, Quaternion(0, 0, 1, 0));
  EXPECT_EQ(t.extra_names, (std::vector<std::string>{"type", "subject"}));
  EXPECT_EQ(t.extra_values, (std::vector<std::vector<std::string>>{{"power", "s01"}, {"precision", "s02"}}));
  EXPECT_EQ(t.extra_index("type"), std::optional<std::size_t>(0));
  EXPECT_EQ(t.extra_index("subject"), std::optional<std::size_t>(1));
  EXPECT_EQ(t.extra_index("Type"), std::nullopt);
  EXPECT_EQ(t.extra_index("x"), std::nullopt);
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{3, 4}));
}

TEST(PoseCsv, CommentsBlankLinesCrLfAndQuotedFields) {
  const std::string text =
      "\xEF\xBB\xBF# exported\r\n"
      "\r\n"
      " x , y ,z,\"qw\",qx,qy,qz,type\r\n"
      "  # a comment between rows\r\n"
      "\"1.5\", 2 ,3,1,0,0,0,\"power, cylindrical\"\r\n"
      "\r\n"
      "4,5,6,0,1,0,0,\"say \"\"hi\"\"\"\r\n";
  const PoseTable t = parse_pose_csv(text, "g.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.poses[0].position, Eigen::Vector3d(1.5, 2, 3));
  EXPECT_EQ(t.poses[1].orientation, Quaternion(0, 1, 0, 0));
  EXPECT_EQ(t.extra_values[0][0], "power, cylindrical");
  EXPECT_EQ(t.extra_values[1][0], "say \"hi\"");
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{5, 7}));
}

TEST(PoseCsv, HeaderOnlyIsAnEmptyTable) {
  const PoseTable t = parse_pose_csv("# nothing yet\nqw,qx,qy,qz,x,y,z,quality,type\n", "g.csv");
  EXPECT_EQ(t.size(), 0u);
  EXPECT_FALSE(t.has_quality());
  EXPECT_EQ(t.extra_names, (std::vector<std::string>{"type"}));
  EXPECT_TRUE(t.lines.empty());
}

TEST(PoseCsv, NearUnitQuaternionIsNormalised) {
  // Length 1.0005, inside the 1e-3 tolerance.
  const double s = 1.0005 / 2.0;
  const std::string row = "0,0,0," + garrt::io::format_double(s) + "," + garrt::io::format_double(s) + "," +
                          garrt::io::format_double(s) + "," + garrt::io::format_double(s);
  const PoseTable t = parse_pose_csv(std::string(kHeader) + "\n" + row + "\n", "g.csv");
  const Quaternion& q = t.poses[0].orientation;
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k], 0.5, 1e-15);
  EXPECT_NE(q[0], s);  // it was divided

  const PoseTable low = parse_pose_csv(std::string(kHeader) + "\n0,0,0,0.9991,0,0,0\n", "g.csv");
  EXPECT_EQ(low.poses[0].orientation, Quaternion(1, 0, 0, 0));
}

TEST(PoseCsv, UnitQuaternionKeptBitForBit) {
  const std::string qs[4] = {"0.18257418583505536", "0.3651483716701107", "0.5477225575051661", "0.7302967433402214"};
  const PoseTable t =
      parse_pose_csv(std::string(kHeader) + "\n0,0,0," + qs[0] + "," + qs[1] + "," + qs[2] + "," + qs[3] + "\n", "g.csv");
  for (int k = 0; k < 4; ++k) EXPECT_EQ(garrt::io::format_double(t.poses[0].orientation[k]), qs[k]);
}

// ---------------------------------------------------------------------------------------------
// Errors: each names file, line and column

TEST(PoseCsvErrors, EmptyFile) {
  EXPECT_EQ(pose_error(""), "grasps.csv: empty file: no header row");
  EXPECT_EQ(pose_error("# only a comment\n\n"), "grasps.csv: empty file: no header row");
}

TEST(PoseCsvErrors, MissingColumn) {
  EXPECT_EQ(pose_error("# c\nx,y,z,qx,qy,qz\n1,2,3,0,0,0\n"), "grasps.csv:2: missing required column 'qw'");
  EXPECT_EQ(pose_error("x,y,qw,qx,qy,qz\n"), "grasps.csv:1: missing required column 'z'");
  // Matching is case-sensitive: 'X' is an extra column, 'x' is missing.
  EXPECT_EQ(pose_error("X,y,z,qw,qx,qy,qz\n"), "grasps.csv:1: missing required column 'x'");
}

TEST(PoseCsvErrors, DuplicateColumn) {
  EXPECT_EQ(pose_error("x,y,z,qw,qx,qy,qz,x\n"), "grasps.csv:1: duplicate column 'x' (columns 1 and 8)");
  EXPECT_EQ(pose_error("x,y,z,qw,qx,qy,qz,type,type\n"), "grasps.csv:1: duplicate column 'type' (columns 8 and 9)");
  EXPECT_EQ(pose_error("quality,x,y,z,qw,qx,qy,qz,quality\n"),
            "grasps.csv:1: duplicate column 'quality' (columns 1 and 9)");
}

TEST(PoseCsvErrors, EmptyColumnName) {
  EXPECT_EQ(pose_error("x,y,z,qw,qx,qy,qz,\n"), "grasps.csv:1: column 8 has an empty name");
}

TEST(PoseCsvErrors, BadNumbers) {
  const std::string h = std::string(kHeader) + "\n1,2,3,1,0,0,0\n";
  EXPECT_EQ(pose_error(h + "1,2,3,1,nan,0,0\n"), "grasps.csv:3: column qx: not finite: 'nan'");
  EXPECT_EQ(pose_error(h + "1,2,inf,1,0,0,0\n"), "grasps.csv:3: column z: not finite: 'inf'");
  EXPECT_EQ(pose_error(h + "1e400,2,3,1,0,0,0\n"), "grasps.csv:3: column x: not finite: '1e400'");
  EXPECT_EQ(pose_error(h + "1,2,3,abc,0,0,0\n"), "grasps.csv:3: column qw: not a number: 'abc'");
  EXPECT_EQ(pose_error(h + "1,,3,1,0,0,0\n"), "grasps.csv:3: column y: empty");
  EXPECT_EQ(pose_error(h + "1,2,3,1,0,0,0x0\n"), "grasps.csv:3: column qz: not a number: '0x0'");
}

TEST(PoseCsvErrors, WrongFieldCount) {
  EXPECT_EQ(pose_error(std::string(kHeader) + "\n1,2,3,1,0,0\n"), "grasps.csv:2: expected 7 fields, found 6");
  EXPECT_EQ(pose_error(std::string(kHeader) + ",type\n# c\n1,2,3,1,0,0,0,a,b\n"),
            "grasps.csv:3: expected 8 fields, found 9");
}

TEST(PoseCsvErrors, QuaternionLength) {
  const std::string h = std::string(kHeader) + "\n";
  EXPECT_EQ(pose_error(h + "1,2,3,0,0,0,0\n"),
            "grasps.csv:2: columns qw,qx,qy,qz: quaternion length 0 is not within 1e-3 of 1");
  EXPECT_EQ(pose_error(h + "1,2,3,0.5,0,0,0\n"),
            "grasps.csv:2: columns qw,qx,qy,qz: quaternion length 0.5 is not within 1e-3 of 1");
  EXPECT_EQ(pose_error(h + "1,2,3,0,0,2,0\n"),
            "grasps.csv:2: columns qw,qx,qy,qz: quaternion length 2 is not within 1e-3 of 1");
  EXPECT_EQ(pose_error(h + "1,2,3,1.002,0,0,0\n"),
            "grasps.csv:2: columns qw,qx,qy,qz: quaternion length 1.002 is not within 1e-3 of 1");
  EXPECT_EQ(pose_error(h + "1,2,3,1e200,1e200,0,0\n"),
            "grasps.csv:2: columns qw,qx,qy,qz: quaternion length inf is not within 1e-3 of 1");
}

TEST(PoseCsvErrors, QualityOutOfRange) {
  const std::string h = "x,y,z,qw,qx,qy,qz,quality\n";
  EXPECT_EQ(pose_error(h + "1,2,3,1,0,0,0,1.5\n"), "grasps.csv:2: column quality: not in [0, 1]: '1.5'");
  EXPECT_EQ(pose_error(h + "1,2,3,1,0,0,0,-0.1\n"), "grasps.csv:2: column quality: not in [0, 1]: '-0.1'");
  EXPECT_EQ(pose_error(h + "1,2,3,1,0,0,0,nan\n"), "grasps.csv:2: column quality: not finite: 'nan'");
  EXPECT_EQ(pose_error(h + "1,2,3,1,0,0,0,\n"), "grasps.csv:2: column quality: empty");
  const PoseTable ends = parse_pose_csv(h + "1,2,3,1,0,0,0,0\n1,2,3,1,0,0,0,1\n", "g.csv");
  EXPECT_EQ(ends.quality, (std::vector<double>{0.0, 1.0}));
}

TEST(PoseCsvErrors, QuotingErrorsNameTheLine) {
  EXPECT_EQ(pose_error(std::string(kHeader) + ",type\n1,2,3,1,0,0,0,\"open\n"),
            "grasps.csv:2: unterminated quoted field");
}

// ---------------------------------------------------------------------------------------------
// Writing and round trips

TEST(PoseCsvWrite, HeaderAndNumberFormat) {
  PoseTable t;
  t.poses.push_back(Pose{Eigen::Vector3d(0.1, -0.0, 1e21), Quaternion(1, 0, 0, 0)});
  t.quality = {0.5};
  t.extra_names = {"type", "note"};
  t.extra_values = {{"power", "a,b"}};
  EXPECT_EQ(to_text(t), "x,y,z,qw,qx,qy,qz,quality,type,note\n0.1,-0,1e+21,1,0,0,0,0.5,power,\"a,b\"\n");
}

TEST(PoseCsvWrite, RoundTripBitIdentical) {
  for (const bool quality : {false, true}) {
    for (const bool extras : {false, true}) {
      const PoseTable original = random_table(2000, 7 + quality + 2 * extras, quality, extras);
      const std::string text = to_text(original);
      const PoseTable read = parse_pose_csv(text, "rt.csv");
      expect_identical(original, read);
      EXPECT_EQ(read.lines.size(), read.size());
      EXPECT_EQ(to_text(read), text);  // and writing again is byte-identical
    }
  }
}

TEST(PoseCsvWrite, ReorderedInputComesOutInCanonicalOrder) {
  const std::string text = "type,qz,quality,x,qy,y,qx,z,qw\npower,0,0.75,1,0,2,0,3,1\n";
  EXPECT_EQ(to_text(parse_pose_csv(text, "g.csv")), "x,y,z,qw,qx,qy,qz,quality,type\n1,2,3,1,0,0,0,0.75,power\n");
}

TEST(PoseCsvWrite, EmptyTable) {
  PoseTable t;
  t.extra_names = {"type"};
  const std::string text = to_text(t);
  EXPECT_EQ(text, "x,y,z,qw,qx,qy,qz,type\n");
  const PoseTable read = parse_pose_csv(text, "e.csv");
  EXPECT_EQ(read.size(), 0u);
  EXPECT_EQ(read.extra_names, t.extra_names);
}

TEST(PoseCsvWrite, InconsistentTablesAreRejected) {
  const PoseTable good = random_table(3, 1, true, true);
  std::ostringstream os;
  PoseTable t = good;
  t.quality.pop_back();
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.quality[1] = 1.5;
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_values[2].pop_back();
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_values.pop_back();
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_names[0] = "qw";
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_names[0] = "quality";
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_names[1] = t.extra_names[0];
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.extra_names[1].clear();
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  t = good;
  t.poses[0].position.x() = std::nan("");
  EXPECT_THROW(garrt::io::write_pose_csv(os, t), garrt::InvalidArgument);
  EXPECT_TRUE(os.str().empty());  // nothing written before the check
  EXPECT_NO_THROW(garrt::io::write_pose_csv(os, good));
}

TEST_F(PoseCsvFiles, FileRoundTripThroughAtomicFile) {
  const PoseTable original = random_table(500, 99, true, true);
  const fs::path path = dir_ / "poses.csv";
  garrt::io::write_pose_csv(path, original);
  const PoseTable read = garrt::io::read_pose_csv(path);
  expect_identical(original, read);
  std::vector<fs::path> entries(fs::directory_iterator(dir_), fs::directory_iterator{});
  EXPECT_EQ(entries, std::vector<fs::path>{path});  // no temporary left behind
}

TEST_F(PoseCsvFiles, LargeFileRoundTrip) {
  // The size garrt-fit reads; correctness only, speed is for bench/.
  const PoseTable original = random_table(100000, 5, true, false);
  const fs::path path = dir_ / "large.csv";
  garrt::io::write_pose_csv(path, original);
  const PoseTable read = garrt::io::read_pose_csv(path);
  expect_identical(original, read);
  EXPECT_EQ(read.lines.back(), 100001u);
}

TEST_F(PoseCsvFiles, ErrorsNameThePathAsGiven) {
  const fs::path path = dir_ / "bad.csv";
  garrt::io::write_file_atomically(path, std::string(kHeader) + "\n1,2,3,1,0,0,0\n1,2,3,abc,0,0,0\n");
  try {
    garrt::io::read_pose_csv(path);
    FAIL() << "expected ParseError";
  } catch (const garrt::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":3: column qw: not a number: 'abc'");
  }
  EXPECT_THROW(garrt::io::read_pose_csv(dir_ / "missing.csv"), garrt::IoError);
}

TEST_F(PoseCsvFiles, WriteIntoMissingDirectoryFails) {
  const PoseTable t = random_table(3, 2, false, false);
  try {
    garrt::io::write_pose_csv(dir_ / "nope" / "out.csv", t);
    FAIL() << "expected IoError";
  } catch (const garrt::IoError& e) {
    EXPECT_THAT(e.what(), StartsWith((dir_ / "nope" / "out.csv").string() + ": "));
  }
}

TEST_F(PoseCsvFiles, InvalidTableLeavesExistingFileUntouched) {
  const fs::path path = dir_ / "out.csv";
  garrt::io::write_file_atomically(path, "old");
  PoseTable t = random_table(3, 3, true, false);
  t.quality[2] = -1.0;
  EXPECT_THROW(garrt::io::write_pose_csv(path, t), garrt::InvalidArgument);
  EXPECT_EQ(garrt::io::read_text_file(path), "old");
  std::vector<fs::path> entries(fs::directory_iterator(dir_), fs::directory_iterator{});
  EXPECT_EQ(entries.size(), 1u);
}

}  // namespace
