#include "garrt/geometry/units.hpp"

#include <gtest/gtest.h>

namespace {

using garrt::geometry::LengthUnit;
using garrt::geometry::parse_length_unit;
using garrt::geometry::unit_factor;
using garrt::geometry::unit_name;

TEST(Units, NamesRoundTrip) {
  for (LengthUnit u : {LengthUnit::mm, LengthUnit::cm, LengthUnit::m, LengthUnit::inch}) {
    ASSERT_TRUE(parse_length_unit(unit_name(u)).has_value()) << unit_name(u);
    EXPECT_EQ(*parse_length_unit(unit_name(u)), u);
  }
}

TEST(Units, AcceptsCommonSpellingsCaseInsensitively) {
  EXPECT_EQ(parse_length_unit("Inches"), LengthUnit::inch);
  EXPECT_EQ(parse_length_unit("CM"), LengthUnit::cm);
  EXPECT_EQ(parse_length_unit("millimeters"), LengthUnit::mm);
  EXPECT_EQ(parse_length_unit("metre"), LengthUnit::m);
  EXPECT_FALSE(parse_length_unit("furlong").has_value());
  EXPECT_FALSE(parse_length_unit("").has_value());
  EXPECT_FALSE(parse_length_unit("c m").has_value());
}

TEST(Units, Factors) {
  EXPECT_DOUBLE_EQ(unit_factor(LengthUnit::inch, LengthUnit::cm), 2.54);
  EXPECT_DOUBLE_EQ(unit_factor(LengthUnit::m, LengthUnit::mm), 1000.0);
  EXPECT_DOUBLE_EQ(unit_factor(LengthUnit::mm, LengthUnit::cm), 0.1);
  EXPECT_EQ(unit_factor(LengthUnit::cm, LengthUnit::cm), 1.0);
  EXPECT_DOUBLE_EQ(unit_factor(LengthUnit::cm, LengthUnit::inch) * unit_factor(LengthUnit::inch, LengthUnit::cm), 1.0);
}

TEST(Units, MetresPerUnit) {
  using garrt::geometry::metres_per_unit;
  EXPECT_EQ(metres_per_unit(LengthUnit::mm), 0.001);
  EXPECT_EQ(metres_per_unit(LengthUnit::cm), 0.01);
  EXPECT_EQ(metres_per_unit(LengthUnit::m), 1.0);
  EXPECT_EQ(metres_per_unit(LengthUnit::inch), 0.0254);
}

TEST(Units, MetresPerUnitName) {
  using garrt::geometry::metres_per_unit;
  // What garrt::planning accepted (densities' "units"), bit for bit the same factors.
  EXPECT_EQ(metres_per_unit("m"), 1.0);
  EXPECT_EQ(metres_per_unit("cm"), 0.01);
  EXPECT_EQ(metres_per_unit("mm"), 0.001);
  // What the recordings' "# units:" accepted.
  EXPECT_EQ(metres_per_unit("in"), 0.0254);
  EXPECT_EQ(metres_per_unit("Centimetres"), 0.01);
  try {
    metres_per_unit("furlong");
    ADD_FAILURE() << "no exception";
  } catch (const garrt::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "unknown length unit 'furlong' (expected mm, cm, m or in)");
  }
}

}  // namespace
