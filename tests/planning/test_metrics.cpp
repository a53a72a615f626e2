#include "garrt/planning/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace garrt::planning {
namespace {

constexpr double kRad = 3.14159265358979323846 / 180.0;

robot::Joints6 deg(double a, double b, double c = 0, double d = 0, double e = 0, double f = 0) {
  robot::Joints6 q;
  q << a, b, c, d, e, f;
  return q * kRad;
}

TEST(PathMetrics, StraightLineIsZeroAndLineOfSight) {
  const auto m = path_metrics({deg(0, 0), deg(30, 40)});
  EXPECT_EQ(m.vertices, 2u);
  EXPECT_NEAR(m.length_deg, 50.0, 1e-12);
  EXPECT_NEAR(m.nd_e, 0.0, 1e-12);
  EXPECT_NEAR(m.nd_cb, 0.0, 1e-12);
  EXPECT_TRUE(m.line_of_sight);
}

TEST(PathMetrics, DetourMatchesEquations26And27) {
  // (0,0) → (30,40) → (60,0): Euclidean 50 + 50 over 60; city block 70 + 70 over 60.
  const auto m = path_metrics({deg(0, 0), deg(30, 40), deg(60, 0)});
  EXPECT_NEAR(m.length_deg, 100.0, 1e-12);
  EXPECT_NEAR(m.nd_e, 100.0 / 60.0 - 1.0, 1e-12);
  EXPECT_NEAR(m.nd_cb, 140.0 / 60.0 - 1.0, 1e-12);
  EXPECT_FALSE(m.line_of_sight);
}

TEST(PathMetrics, CollinearVerticesGiveZeroButNotLineOfSight) {
  const auto m = path_metrics({deg(0, 0, 0), deg(10, 10, 10), deg(20, 20, 20)});
  EXPECT_NEAR(m.nd_e, 0.0, 1e-12);
  EXPECT_NEAR(m.nd_cb, 0.0, 1e-12);
  EXPECT_FALSE(m.line_of_sight);
}

TEST(PathMetrics, SixJointCityBlock) {
  // Every joint moves 10° then back 5°: L1 per segment 60 and 30, direct 30 → ND_cb = 2.
  const auto m = path_metrics({deg(0, 0, 0, 0, 0, 0), deg(10, 10, 10, 10, 10, 10), deg(5, 5, 5, 5, 5, 5)});
  EXPECT_NEAR(m.nd_cb, 2.0, 1e-12);
  EXPECT_NEAR(m.nd_e, 2.0, 1e-12);  // the same ratio for the Euclidean norm (all joints equal)
}

TEST(PathMetrics, DegenerateInputs) {
  EXPECT_EQ(path_metrics({}).vertices, 0u);
  const auto loop = path_metrics({deg(0, 0), deg(10, 0), deg(0, 0)});
  EXPECT_EQ(loop.nd_e, 0.0);  // ends coincide: by convention
  EXPECT_NEAR(loop.length_deg, 20.0, 1e-12);
}

}  // namespace
}  // namespace garrt::planning
