#include "garrt/motion/targets.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

namespace {

using garrt::motion::parse_targets;
using garrt::motion::TargetTable;
using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  try {
    parse_targets(text, "targets.csv");
  } catch (const garrt::ParseError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Targets, SubjectRowsOverrideSharedRows) {
  const TargetTable t = parse_targets(
      "# units: in\n"
      "subject,target,x,y,z,qw,qx,qy,qz\n"
      ",NC,0,35,0,1,0,0,0\n"
      "*,FC,0,52,0,1,0,0,0\n"
      "P01,NC,0.5,34,0,0,0,0,1\n",
      "targets.csv");
  ASSERT_TRUE(t.units.has_value());
  EXPECT_EQ(*t.units, garrt::motion::LengthUnit::inch);
  ASSERT_NE(t.find("P01", "NC"), nullptr);
  EXPECT_EQ(t.find("P01", "NC")->position, Eigen::Vector3d(0.5, 34, 0));
  EXPECT_EQ(t.find("P01", "NC")->orientation, garrt::geometry::Quaternion(0, 0, 0, 1));
  EXPECT_EQ(t.find("P02", "NC")->position, Eigen::Vector3d(0, 35, 0));
  EXPECT_EQ(t.find("P01", "FC")->position, Eigen::Vector3d(0, 52, 0));  // "*" is shared
  EXPECT_EQ(t.find("P01", "FL"), nullptr);
  EXPECT_EQ(t.find_entry("P01", "NC"), &t.entries[2]);
  EXPECT_EQ(t.find_entry("P02", "NC"), &t.entries[0]);
  EXPECT_EQ(t.target_names(), (std::vector<std::string>{"NC", "FC"}));
}

TEST(Targets, OptionalColumns) {
  // No subject, no orientation: identity; Euler angles accepted.
  const TargetTable a = parse_targets("target,x,y,z\nNC,1,2,3\n", "t.csv");
  EXPECT_FALSE(a.units.has_value());
  EXPECT_EQ(a.find("anyone", "NC")->orientation, garrt::geometry::identity_quaternion());
  const TargetTable b = parse_targets("target,x,y,z,az,el,ro\nNC,1,2,3,90,0,0\n", "t.csv");
  EXPECT_LT(garrt::geometry::rotation_angle(b.find("s", "NC")->orientation,
                                            garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 3.141592653589793 / 2)),
            1e-14);
}

// "# angle_units: rad" was ignored (the angles read as degrees) and a second units line replaced
// the first: both as the recordings' header comment now, with the same keys and values.
TEST(Targets, AngleUnitsAndRepeatedUnitsAsInRecordings) {
  const garrt::geometry::Quaternion rz = garrt::geometry::from_axis_angle(Eigen::Vector3d::UnitZ(), 3.141592653589793 / 2);
  for (const char* comment : {"# angle_units: rad\n", "# Angles: Radians\n", "# units: cm; angle_units: radian\n"}) {
    const TargetTable t = parse_targets(std::string(comment) + "target,x,y,z,az,el,ro\nNC,1,2,3,1.5707963267948966,0,0\n", "t.csv");
    EXPECT_LT(garrt::geometry::rotation_angle(t.find("s", "NC")->orientation, rz), 1e-14) << comment;
  }
  const TargetTable deg = parse_targets("# angle_units: deg\ntarget,x,y,z,az,el,ro\nNC,1,2,3,90,0,0\n", "t.csv");
  EXPECT_LT(garrt::geometry::rotation_angle(deg.find("s", "NC")->orientation, rz), 1e-14);
  EXPECT_EQ(error_of("# angle_units: grad\ntarget,x,y,z\n"), "targets.csv:1: unknown angle units 'grad' (deg, rad)");
  EXPECT_EQ(error_of("# units: cm\n# units: mm\ntarget,x,y,z\n"),
            "targets.csv:2: the units given a second time (first on line 1)");
  EXPECT_EQ(error_of("# angle_units: rad\n# angles: deg\ntarget,x,y,z\n"),
            "targets.csv:2: the angle units given a second time (first on line 1)");
}

TEST(Targets, Errors) {
  EXPECT_EQ(error_of(""), "targets.csv: empty file: no header row");
  EXPECT_EQ(error_of("subject,x,y,z\n"), "targets.csv:1: missing required column 'target'");
  EXPECT_EQ(error_of("target,x,y\n"), "targets.csv:1: missing required column 'z'");
  EXPECT_EQ(error_of("target,x,y,z,qw,qx\n"), "targets.csv:1: incomplete orientation columns: have qw,qx, missing qy,qz");
  EXPECT_EQ(error_of("target,x,y,z\nNC,1,abc,3\n"), "targets.csv:2: column y: not a number: 'abc'");
  EXPECT_EQ(error_of("target,x,y,z\n,1,2,3\n"), "targets.csv:2: column target: empty");
  EXPECT_EQ(error_of("target,x,y,z,qw,qx,qy,qz\nNC,1,2,3,0.5,0,0,0\n"),
            "targets.csv:2: columns qw,qx,qy,qz: quaternion length 0.5 is not within 1e-3 of 1");
  EXPECT_EQ(error_of("subject,target,x,y,z\nP1,NC,1,2,3\nP1,NC,1,2,3\n"),
            "targets.csv:3: duplicate target 'NC' for subject 'P1' (first on line 2)");
  EXPECT_EQ(error_of("target,x,y,z\nNC,1,2,3\nNC,1,2,3\n"),
            "targets.csv:3: duplicate target 'NC' for all subjects (first on line 2)");
  EXPECT_EQ(error_of("# units: furlong\ntarget,x,y,z\n"), "targets.csv:1: unknown units 'furlong' (mm, cm, m, in)");
  EXPECT_EQ(error_of("target,x,y,z\nNC,1,2\n"), "targets.csv:2: expected 4 fields, found 3");
}

// A target at 1e300 was read and failed later, in the fit, without file, line or column
// ("garrt::dpmm::make_fit_data: pose 0: a position coordinate is beyond +-1e+30"). Target
// positions are refused beyond 10 km from the origin, as the recordings' coordinates are.
TEST(Targets, PositionsBeyondTenKilometresAreRefusedNamingLineAndColumn) {
  EXPECT_EQ(error_of("subject,target,x,y,z\n,FC,0,40,1e300\n"),
            "targets.csv:2: column z: '1e300' is beyond 10 km from the origin (at most 1e+07 with no '# units:', "
            "10 km in mm)");
  EXPECT_EQ(error_of("# units: cm\ntarget,x,y,z\nNC,0,0,0\nFC,-1000001,40,0\n"),
            "targets.csv:4: column x: '-1000001' is beyond 10 km from the origin (at most 1e+06 cm)");
  EXPECT_EQ(error_of("# units: m\ntarget,x,y,z\nNC,0,10001,0\n"),
            "targets.csv:3: column y: '10001' is beyond 10 km from the origin (at most 10000 m)");
  EXPECT_EQ(error_of("# units: m\ntarget,x,y,z\nNC,0,-10000,0\n"), "<no error>");
  EXPECT_EQ(error_of("target,x,y,z\nNC,1e7,0,-1e7\n"), "<no error>");
}

TEST(Targets, WriteReadRoundTrip) {
  TargetTable t;
  t.units = garrt::motion::LengthUnit::cm;
  t.entries.push_back({"", "NC", {Eigen::Vector3d(0.1, 22.3, -0.7), garrt::geometry::identity_quaternion()}, 0});
  t.entries.push_back({"P01", "FR, far right", {Eigen::Vector3d(25.123456789, 36, 1e-9),
                                                garrt::geometry::from_rpy(0.1, 0.2, 0.3)}, 0});
  std::ostringstream os;
  garrt::motion::write_targets(os, t);
  const TargetTable back = parse_targets(os.str(), "rt.csv");
  ASSERT_EQ(back.entries.size(), 2u);
  EXPECT_EQ(*back.units, garrt::motion::LengthUnit::cm);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.entries[i].subject, t.entries[i].subject);
    EXPECT_EQ(back.entries[i].target, t.entries[i].target);
    EXPECT_EQ(back.entries[i].world_T_target.position, t.entries[i].world_T_target.position);
    EXPECT_LT((back.entries[i].world_T_target.orientation - t.entries[i].world_T_target.orientation).norm(), 1e-15);
  }
  t.entries[0].target.clear();
  EXPECT_THROW(garrt::motion::write_targets(os, t), garrt::InvalidArgument);
}

TEST(Targets, ReadFileNamesThePath) {
  const std::filesystem::path dir = std::filesystem::path(GARRT_BINARY_DIR) / "motion_test_targets";
  std::filesystem::create_directories(dir);
  TargetTable t;
  t.entries.push_back({"", "NC", {}, 0});
  garrt::motion::write_targets(dir / "t.csv", t);
  EXPECT_EQ(garrt::motion::read_targets(dir / "t.csv").entries.size(), 1u);
  EXPECT_THROW(garrt::motion::read_targets(dir / "none.csv"), garrt::IoError);
  std::filesystem::remove_all(dir);
}

}  // namespace
