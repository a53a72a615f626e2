#pragma once
/// @file
/// Zero-phase Butterworth low-pass filtering: the digital design of scipy.signal.butter, the
/// direct-form-II-transposed recursion of scipy.signal.lfilter, its steady-state initial state
/// (scipy.signal.lfilter_zi), and forward–backward filtering (scipy.signal.filtfilt) with either
/// scipy's or MATLAB's edge padding.
///
/// Each step follows scipy's order of floating-point operations where that is cheap to do, so
/// coefficients and outputs agree with scipy 1.10 to about 1e-15 relative (tests require 1e-12).
///
/// Zero-phase filtering applies the filter twice: the magnitude response is |H|², so the gain at
/// the cut-off is 1/2 (−6 dB) rather than 1/√2, and the effective order is twice `order`.

#include <cstddef>
#include <vector>
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Transfer-function coefficients of a digital IIR filter, H(z) = Σ b_k z⁻ᵏ / Σ a_k z⁻ᵏ.
struct IirCoefficients {
  std::vector<double> b;  ///< numerator, b_0 first
  std::vector<double> a;  ///< denominator, a_0 first (1 for designed filters)
  /// Number of taps, max(len(a), len(b)): order + 1.
  std::size_t taps() const { return b.size() > a.size() ? b.size() : a.size(); }
};

/// Edge handling of filtfilt().
enum class FiltfiltPadding {
  /// scipy.signal.filtfilt defaults: odd extension of 3·taps samples at each end.
  scipy,
  /// MATLAB's filtfilt: odd extension of 3·(taps − 1) = 3·order samples at each end (otherwise the
  /// same algorithm; equal to scipy's filtfilt with padlen = 3·(taps − 1)).
  matlab,
};

/// Number of samples filtfilt() adds at each end for `taps` taps and `padding`.
inline std::size_t filtfilt_pad_length(std::size_t taps, FiltfiltPadding padding) {
  return padding == FiltfiltPadding::scipy ? 3 * taps : 3 * (taps - 1);
}

/// Digital Butterworth low-pass design by the bilinear transform with frequency prewarping, as
/// scipy.signal.butter(order, cutoff_hz, fs=sampling_rate_hz) (analogue prototype poles
/// −exp(iπm/(2N)), m = −N+1, −N+3, …, N−1; prewarped cut-off 4·tan(πW/2) with W = 2·fc/fs;
/// bilinear transform at fs = 2; zeros at z = −1).
/// @param order filter order N ≥ 1 (any order; ba coefficients lose accuracy beyond N ≈ 10 at
///        low cut-offs, as in scipy).
/// @param cutoff_hz −3 dB frequency of a single pass, 0 < cutoff_hz < sampling_rate_hz / 2.
/// @param sampling_rate_hz sampling rate, > 0.
/// @throws InvalidArgument for parameters outside those ranges.
IirCoefficients butterworth_lowpass(int order, double cutoff_hz, double sampling_rate_hz);

/// Filters x with the direct form II transposed recursion, as scipy.signal.lfilter(b, a, x, zi=zi).
/// @param f the filter (normalised by a_0 internally).
/// @param x input samples.
/// @param zi initial state, taps − 1 values; empty means zero state.
/// @param zf if not null, receives the final state.
/// @throws InvalidArgument for empty coefficients, a_0 = 0, or zi of the wrong size.
std::vector<double> lfilter(const IirCoefficients& f, const std::vector<double>& x,
                            const std::vector<double>& zi = {}, std::vector<double>* zf = nullptr);

/// Initial state of lfilter() for the step response steady state, as scipy.signal.lfilter_zi:
/// the solution of (I − Aᵀ) zi = b[1:] − a[1:]·b_0, A the companion matrix of a, solved as
/// numpy.linalg.solve does (LU in the operation order of LAPACK dgesv). Scaled by x[0] it starts the filter as if the
/// input had been x[0] forever.
/// @throws InvalidArgument for empty coefficients or a_0 = 0.
std::vector<double> lfilter_zi(const IirCoefficients& f);

/// Zero-phase forward–backward filtering, as scipy.signal.filtfilt(b, a, x, padtype='odd',
/// padlen=P, method='pad'), P = 3·taps (scipy) or 3·(taps − 1) (MATLAB):
///  1. odd extension: P samples 2·x[0] − x[P..1] before, 2·x[n−1] − x[n−2..n−1−P] after;
///  2. forward lfilter from the state lfilter_zi()·(first extended sample);
///  3. backward lfilter of the reversed result from lfilter_zi()·(its first sample);
///  4. reverse and drop the P padding samples at each end.
/// @param f the filter.
/// @param x input samples; x.size() must exceed P (scipy raises the same error).
/// @param padding scipy (default) or MATLAB edge handling.
/// @throws InvalidArgument if x is too short, or as lfilter().
std::vector<double> filtfilt(const IirCoefficients& f, const std::vector<double>& x,
                             FiltfiltPadding padding = FiltfiltPadding::scipy);

/// Zero-phase Butterworth low-pass: filtfilt(butterworth_lowpass(order, cutoff_hz, fs), x, padding).
/// @throws InvalidArgument as butterworth_lowpass() and filtfilt().
std::vector<double> butterworth_filtfilt(const std::vector<double>& x, int order, double cutoff_hz,
                                         double sampling_rate_hz,
                                         FiltfiltPadding padding = FiltfiltPadding::scipy);

}  // namespace garrt::motion
