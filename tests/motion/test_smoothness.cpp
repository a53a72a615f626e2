#include "garrt/motion/smoothness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/motion/detail/fft.hpp"

namespace {

using garrt::motion::log_dimensionless_jerk;
using garrt::motion::sparc;
using garrt::motion::SparcOptions;

struct SmoothnessCase {
  const char* name;
  double fs;
  int padlevel;
  double fc, amp_th;
  std::vector<double> speed;
  double sparc, ldlj;
};

#include "motion/smoothness_oracle.inc"

std::vector<double> gaussian_profile() {
  // v = exp(−5t²), t = −1, −0.99, …, 0.99 (numpy.arange(-1, 1, 0.01): 200 samples).
  std::vector<double> v;
  for (int i = 0; i < 200; ++i) {
    const double t = -1.0 + 0.01 * i;
    v.push_back(std::exp(-5.0 * t * t));
  }
  return v;
}

TEST(Smoothness, ReferenceValuesOfBalasubramanian2015) {
  const std::vector<double> v = gaussian_profile();
  EXPECT_NEAR(sparc(v, 100.0), -1.41403, 5e-6);
  EXPECT_NEAR(log_dimensionless_jerk(v, 100.0), -5.81636, 5e-6);
}

TEST(Smoothness, MatchesTheReferenceAlgorithmOnSeveralProfiles) {
  ASSERT_EQ(kSmoothnessCases.size(), 5u);
  for (const SmoothnessCase& c : kSmoothnessCases) {
    SparcOptions o;
    o.padlevel = c.padlevel;
    o.cutoff_hz = c.fc;
    o.amplitude_threshold = c.amp_th;
    EXPECT_NEAR(sparc(c.speed, c.fs, o), c.sparc, 1e-10 * std::fabs(c.sparc)) << c.name;
    EXPECT_NEAR(log_dimensionless_jerk(c.speed, c.fs), c.ldlj, 1e-10 * std::fabs(c.ldlj)) << c.name;
  }
}

TEST(Smoothness, JerkierProfilesScoreLower) {
  // One minimum-jerk bump against the same bump split into two sub-movements.
  std::vector<double> one, two;
  for (int i = 0; i <= 240; ++i) {
    const double tau = i / 240.0;
    one.push_back(30 * tau * tau * (1 - tau) * (1 - tau));
    const double a = std::min(1.0, tau / 0.6), b = std::max(0.0, (tau - 0.4) / 0.6);
    two.push_back(30 * a * a * (1 - a) * (1 - a) + 0.7 * 30 * b * b * (1 - b) * (1 - b));
  }
  EXPECT_LT(sparc(two, 120.0), sparc(one, 120.0));
  EXPECT_LT(log_dimensionless_jerk(two, 120.0), log_dimensionless_jerk(one, 120.0));
}

TEST(Smoothness, ScaleInvariant) {
  const std::vector<double> v = gaussian_profile();
  std::vector<double> w = v;
  for (double& x : w) x *= 37.5;
  EXPECT_NEAR(sparc(w, 100.0), sparc(v, 100.0), 1e-12);
  EXPECT_NEAR(log_dimensionless_jerk(w, 100.0), log_dimensionless_jerk(v, 100.0), 1e-12);
}

TEST(Smoothness, FftMatchesTheDefinition) {
  std::vector<std::complex<double>> x(16);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::complex<double>(std::sin(0.7 * i) + 0.1 * i, std::cos(1.3 * i));
  std::vector<std::complex<double>> want(16);
  for (std::size_t k = 0; k < 16; ++k) {
    for (std::size_t n = 0; n < 16; ++n) want[k] += x[n] * std::polar(1.0, -2.0 * 3.141592653589793 * k * n / 16.0);
  }
  garrt::motion::detail::fft_in_place(x);
  for (std::size_t k = 0; k < 16; ++k) EXPECT_LT(std::abs(x[k] - want[k]), 1e-12) << k;
  std::vector<std::complex<double>> bad(12);
  EXPECT_THROW(garrt::motion::detail::fft_in_place(bad), garrt::InvalidArgument);
}

TEST(Smoothness, BadInputThrows) {
  using garrt::InvalidArgument;
  EXPECT_THROW(sparc({1.0}, 100.0), InvalidArgument);
  EXPECT_THROW(sparc({0.0, 0.0, 0.0}, 100.0), InvalidArgument);
  EXPECT_THROW(sparc({1.0, std::nan(""), 1.0}, 100.0), InvalidArgument);
  EXPECT_THROW(sparc({1.0, 2.0, 1.0}, 0.0), InvalidArgument);
  EXPECT_THROW(log_dimensionless_jerk({1.0, 2.0}, 100.0), InvalidArgument);
  EXPECT_THROW(log_dimensionless_jerk({0.0, 0.0, 0.0}, 100.0), InvalidArgument);
  SparcOptions o;
  o.amplitude_threshold = 0.0;
  EXPECT_THROW(sparc({1.0, 2.0, 1.0}, 100.0, o), InvalidArgument);
}

}  // namespace
