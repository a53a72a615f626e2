#include "garrt/motion/units.hpp"

#include <gtest/gtest.h>

namespace {

using garrt::motion::LengthUnit;
using garrt::motion::parse_length_unit;
using garrt::motion::unit_factor;
using garrt::motion::unit_name;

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

}  // namespace
