#include "garrt/motion/measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace garrt::motion;

std::vector<double> bumps(const std::vector<double>& heights, int width, double floor_value = 0.0) {
  std::vector<double> v;
  for (double h : heights) {
    for (int i = 0; i < width; ++i) v.push_back(floor_value + h * std::pow(std::sin(3.141592653589793 * i / width), 2));
  }
  v.push_back(floor_value);
  return v;
}

TEST(Measures, FindPeaksLikeScipy) {
  // scipy.signal.find_peaks([0, 1, 0, 2, 2, 2, 0, 3, 4, 4]) -> [1, 4]: a plateau at its middle,
  // no peak at the end.
  const std::vector<double> v = {0, 1, 0, 2, 2, 2, 0, 3, 4, 4};
  EXPECT_EQ(find_peaks(v, 0, v.size()), (std::vector<std::size_t>{1, 4}));
  // Prominences there are 1 and 2.
  EXPECT_EQ(find_peaks(v, 0, v.size(), 1.5), (std::vector<std::size_t>{4}));
  EXPECT_EQ(find_peaks(v, 2, v.size()), (std::vector<std::size_t>{4}));
  EXPECT_THROW(find_peaks(v, 3, 3), garrt::InvalidArgument);
  EXPECT_THROW(find_peaks(v, 0, 11), garrt::InvalidArgument);
}

TEST(Measures, VelocityPeaksAndMovementUnits) {
  const double fs = 120.0;
  const std::vector<double> one = bumps({100}, 120);
  EXPECT_EQ(count_velocity_peaks(one, 0, one.size()), 1u);
  EXPECT_EQ(count_movement_units(one, 0, one.size(), fs, 2.0), 1u);
  // Three sub-movements separated by deep dips.
  const std::vector<double> three = bumps({80, 40, 20}, 60);
  EXPECT_EQ(count_velocity_peaks(three, 0, three.size()), 3u);
  EXPECT_EQ(count_movement_units(three, 0, three.size(), fs, 2.0), 3u);
  // A ripple of less than 2 cm/s on a rising top gives velocity peaks but no movement unit (the
  // 20 mm/s rule), and its peaks have prominences below 2.
  std::vector<double> ripple = one;
  for (std::size_t i = 50; i < 70; ++i) {
    const double k = static_cast<double>(i) - 50.0;
    ripple[i] = 100.0 + 0.05 * k + 0.7 * std::sin(2.0 * 3.141592653589793 * k / 5.0);
  }
  EXPECT_EQ(count_velocity_peaks(ripple, 0, ripple.size()), 4u);
  EXPECT_EQ(count_velocity_peaks(ripple, 0, ripple.size(), 2.0), 1u);
  EXPECT_EQ(count_movement_units(ripple, 0, ripple.size(), fs, 2.0), 1u);
  // Two units closer than 150 ms merge.
  const std::vector<double> close = bumps({50, 50}, 12);  // peaks 100 ms apart
  EXPECT_EQ(count_movement_units(close, 0, close.size(), fs, 2.0, 0.15), 1u);
  EXPECT_EQ(count_movement_units(close, 0, close.size(), fs, 2.0, 0.05), 2u);
  // A window that ends on a rise still counts the unit in progress.
  EXPECT_EQ(count_movement_units(three, 0, 75, fs, 2.0), 2u);
  EXPECT_THROW(count_movement_units(three, 0, 10, fs, 0.0), garrt::InvalidArgument);
}

TEST(Measures, PathLengthRatio) {
  std::vector<Eigen::Vector3d> straight, detour;
  for (int i = 0; i <= 10; ++i) straight.emplace_back(i, 0, 0);
  EXPECT_NEAR(path_length(straight, 0, 11), 10.0, 1e-12);
  EXPECT_NEAR(path_length_ratio(straight, 0, 11), 1.0, 1e-12);
  EXPECT_NEAR(path_length_ratio(straight, 2, 5), 1.0, 1e-12);
  // Half circle of radius 1: π / 2.
  for (int i = 0; i <= 1000; ++i) {
    const double a = 3.141592653589793 * i / 1000.0;
    detour.emplace_back(1.0 - std::cos(a), std::sin(a), 0.0);
  }
  EXPECT_NEAR(path_length_ratio(detour, 0, detour.size()), 3.141592653589793 / 2.0, 1e-5);
  const std::vector<Eigen::Vector3d> loop = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0)};
  EXPECT_TRUE(std::isnan(path_length_ratio(loop, 0, 3)));
}

TEST(Measures, MaxDisplacementFromTheStart) {
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 4, 5), Eigen::Vector3d(1, 2, 1)};
  EXPECT_NEAR(max_displacement(p, 0, 3), 5.0, 1e-12);
  EXPECT_NEAR(max_displacement(p, 1, 3), std::sqrt(20.0), 1e-12);
  EXPECT_THROW(max_displacement(p, 2, 1), garrt::InvalidArgument);
}

}  // namespace
