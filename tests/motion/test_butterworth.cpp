#include "garrt/motion/butterworth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "garrt/error.hpp"

namespace {

using garrt::motion::butterworth_lowpass;
using garrt::motion::FiltfiltPadding;
using garrt::motion::IirCoefficients;

struct FilterCase {
  int order;
  double fs, fc;
  std::vector<double> b, a, zi, y_lfilter, y_scipy, y_matlab;
};

#include "motion/butterworth_oracle.inc"

constexpr double kTol = 1e-12;

/// max |got − want| / max(1, max |want|): relative to the signal's scale, absolute near zero.
double scaled_error(const std::vector<double>& got, const std::vector<double>& want) {
  EXPECT_EQ(got.size(), want.size());
  double scale = 1.0, err = 0.0;
  for (double w : want) scale = std::max(scale, std::fabs(w));
  for (std::size_t i = 0; i < std::min(got.size(), want.size()); ++i) err = std::max(err, std::fabs(got[i] - want[i]));
  return err / scale;
}

std::string label(const FilterCase& c) {
  return "order " + std::to_string(c.order) + ", fc " + std::to_string(c.fc) + " Hz, fs " + std::to_string(c.fs) + " Hz";
}

TEST(Butterworth, IssueCoefficientsOrder2At6HzOf120Hz) {
  const IirCoefficients f = butterworth_lowpass(2, 6.0, 120.0);
  ASSERT_EQ(f.b.size(), 3u);
  ASSERT_EQ(f.a.size(), 3u);
  const double b[] = {0.02008336556421124, 0.04016673112842247, 0.02008336556421124};
  const double a[] = {1.0, -1.5610180758007182, 0.6413515380575631};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.b[i], b[i], 1e-16) << i;
    EXPECT_NEAR(f.a[i], a[i], 1e-15) << i;
  }
}

TEST(Butterworth, CoefficientsMatchScipyButter) {
  ASSERT_EQ(kCases.size(), 27u);
  for (const FilterCase& c : kCases) {
    const IirCoefficients f = butterworth_lowpass(c.order, c.fc, c.fs);
    ASSERT_EQ(f.b.size(), static_cast<std::size_t>(c.order + 1)) << label(c);
    EXPECT_LE(scaled_error(f.b, c.b), kTol) << label(c);
    EXPECT_LE(scaled_error(f.a, c.a), kTol) << label(c);
  }
}

TEST(Butterworth, UnitGainAtZeroFrequencyAndHalfPowerAtCutoff) {
  // Checked where the transfer-function form is well conditioned: Σa = Π(1 − p_k) loses about
  // −log10(Σa) digits, e.g. 9 at order 8 and 1 Hz of 120 Hz.
  for (int order = 1; order <= 8; ++order) {
    for (double fc : {1.0, 6.0, 30.0}) {
      if (fc == 1.0 && order > 3) continue;
      const IirCoefficients f = butterworth_lowpass(order, fc, 120.0);
      double sb = 0.0, sa = 0.0;
      for (double v : f.b) sb += v;
      for (double v : f.a) sa += v;
      EXPECT_NEAR(sb / sa, 1.0, 1e-9) << order << " " << fc;
      // |H(e^{iω})|² = 1/2 at the cut-off (prewarping puts it exactly there).
      const double w = 2.0 * 3.141592653589793 * fc / 120.0;
      std::complex<double> num(0.0), den(0.0);
      for (std::size_t k = 0; k < f.b.size(); ++k) num += f.b[k] * std::polar(1.0, -w * static_cast<double>(k));
      for (std::size_t k = 0; k < f.a.size(); ++k) den += f.a[k] * std::polar(1.0, -w * static_cast<double>(k));
      EXPECT_NEAR(std::norm(num / den), 0.5, 1e-9) << order << " " << fc;
    }
  }
}

TEST(Butterworth, LfilterZiMatchesScipy) {
  for (const FilterCase& c : kCases) {
    const IirCoefficients f{c.b, c.a};
    EXPECT_LE(scaled_error(garrt::motion::lfilter_zi(f), c.zi), kTol) << label(c);
  }
}

TEST(Butterworth, LfilterMatchesScipy) {
  for (const FilterCase& c : kCases) {
    const IirCoefficients f{c.b, c.a};
    EXPECT_LE(scaled_error(garrt::motion::lfilter(f, kInput), c.y_lfilter), kTol) << label(c);
  }
}

TEST(Butterworth, FiltfiltMatchesScipyDefaultPadding) {
  for (const FilterCase& c : kCases) {
    const IirCoefficients f{c.b, c.a};  // scipy's coefficients: tests filtfilt alone
    EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, kInput, FiltfiltPadding::scipy), c.y_scipy), kTol) << label(c);
  }
}

TEST(Butterworth, FiltfiltMatchesMatlabPadding) {
  for (const FilterCase& c : kCases) {
    const IirCoefficients f{c.b, c.a};
    EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, kInput, FiltfiltPadding::matlab), c.y_matlab), kTol) << label(c);
  }
}

TEST(Butterworth, DesignedFilterMatchesScipyEndToEnd) {
  // Our own coefficients agree with scipy's to an ulp or two (numpy's complex products may be
  // FMA-contracted, ours are not). The transfer-function form amplifies such differences by about
  // 1/Σa, Σa = Π(1 − p_k), which is 1e-6 at order 6 and 2 Hz of 120 Hz: there the tolerance is
  // 1e-14/Σa; wherever Σa ≥ 1e-2 it is 1e-12 (18 of the 27 cases: every order at 15 and 40 Hz,
  // orders ≤ 3 at 6 Hz, orders ≤ 2 at 2 Hz, of 120 Hz).
  int strict = 0;
  for (const FilterCase& c : kCases) {
    const IirCoefficients f = butterworth_lowpass(c.order, c.fc, c.fs);
    double sum_a = 0.0;
    for (double v : c.a) sum_a += v;
    const double tol = std::max(kTol, 1e-14 / sum_a);
    strict += tol == kTol;
    EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, kInput, FiltfiltPadding::scipy), c.y_scipy), tol) << label(c);
    EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, kInput, FiltfiltPadding::matlab), c.y_matlab), tol) << label(c);
  }
  EXPECT_EQ(strict, 18);
}

TEST(Butterworth, PaddingModesDiffer) {
  // Guards the oracle itself: the two modes must give different edges.
  const IirCoefficients f = butterworth_lowpass(2, 6.0, 120.0);
  const auto s = garrt::motion::filtfilt(f, kInput, FiltfiltPadding::scipy);
  const auto m = garrt::motion::filtfilt(f, kInput, FiltfiltPadding::matlab);
  EXPECT_GT(std::fabs(s.front() - m.front()), 1e-6);
}

TEST(Butterworth, ShortestInputsMatchScipy) {
  const IirCoefficients f = butterworth_lowpass(2, 6.0, 120.0);
  EXPECT_EQ(garrt::motion::filtfilt_pad_length(f.taps(), FiltfiltPadding::scipy), 9u);
  EXPECT_EQ(garrt::motion::filtfilt_pad_length(f.taps(), FiltfiltPadding::matlab), 6u);
  const std::vector<double> xs(kInput.begin(), kInput.begin() + 10), xm(kInput.begin(), kInput.begin() + 7);
  EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, xs, FiltfiltPadding::scipy), kShortScipy), kTol);
  EXPECT_LE(scaled_error(garrt::motion::filtfilt(f, xm, FiltfiltPadding::matlab), kShortMatlab), kTol);
  // One sample fewer is rejected, as scipy does.
  EXPECT_THROW(garrt::motion::filtfilt(f, std::vector<double>(xs.begin(), xs.end() - 1)), garrt::InvalidArgument);
  EXPECT_THROW(garrt::motion::filtfilt(f, std::vector<double>(xm.begin(), xm.end() - 1), FiltfiltPadding::matlab),
               garrt::InvalidArgument);
}

TEST(Butterworth, ZeroPhaseKeepsConstantsAndLinesAndTheTimingOfAPeak) {
  const IirCoefficients f = butterworth_lowpass(4, 6.0, 120.0);
  // A constant is a steady state from the first sample on (lfilter_zi).
  const auto c = garrt::motion::filtfilt(f, std::vector<double>(50, -7.25));
  for (double v : c) EXPECT_NEAR(v, -7.25, 1e-12);
  // A line passes unchanged once the start-up transients have died out: the backward pass undoes
  // the forward pass's delay.
  std::vector<double> line(300);
  for (std::size_t i = 0; i < line.size(); ++i) line[i] = 3.0 - 0.25 * static_cast<double>(i);
  const auto y = garrt::motion::filtfilt(f, line);
  for (std::size_t i = 100; i < 200; ++i) EXPECT_NEAR(y[i], line[i], 1e-6) << i;
  // A symmetric pulse stays centred: no phase lag.
  std::vector<double> bumpy(241);
  for (std::size_t i = 0; i < bumpy.size(); ++i) {
    const double t = (static_cast<double>(i) - 120.0) / 120.0;
    bumpy[i] = std::exp(-t * t / 0.02);
  }
  const auto z = garrt::motion::filtfilt(f, bumpy);
  EXPECT_EQ(std::max_element(z.begin(), z.end()) - z.begin(), 120);
}

TEST(Butterworth, BadParametersThrow) {
  using garrt::InvalidArgument;
  EXPECT_THROW(butterworth_lowpass(0, 6.0, 120.0), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(2, 0.0, 120.0), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(2, 60.0, 120.0), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(2, 6.0, -1.0), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(2, std::nan(""), 120.0), InvalidArgument);
  EXPECT_THROW(garrt::motion::lfilter(IirCoefficients{{1.0}, {0.0}}, {1.0}), InvalidArgument);
  EXPECT_THROW(garrt::motion::lfilter(IirCoefficients{{1.0, 1.0}, {1.0}}, {1.0}, {1.0, 2.0}), InvalidArgument);
}

}  // namespace
