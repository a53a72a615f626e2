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

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "garrt/error.hpp"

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
inline IirCoefficients butterworth_lowpass(int order, double cutoff_hz, double sampling_rate_hz) {
  constexpr const char* kWhere = "garrt::motion::butterworth_lowpass";
  check_arg(order >= 1, kWhere, "order must be at least 1, got ", order);
  check_arg(std::isfinite(sampling_rate_hz) && sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive, got ",
            sampling_rate_hz);
  check_arg(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sampling_rate_hz, kWhere,
            "cut-off must lie in (0, ", 0.5 * sampling_rate_hz, ") Hz, got ", cutoff_hz);
  using C = std::complex<double>;
  const double pi = 3.141592653589793;
  const double wn = 2.0 * cutoff_hz / sampling_rate_hz;  // scipy: Wn = 2*Wn/fs
  const double fs_design = 2.0;
  const double warped = 2.0 * fs_design * std::tan(pi * wn / fs_design);

  // Analogue prototype (scipy.signal.buttap), scaled to the prewarped cut-off (lp2lp_zpk).
  std::vector<C> poles;
  poles.reserve(static_cast<std::size_t>(order));
  for (int m = -order + 1; m < order; m += 2) {
    // numpy divides a complex by a real as Smith's algorithm does: multiply by 1/(2N).
    const C arg(0.0, (pi * static_cast<double>(m)) * (1.0 / static_cast<double>(2 * order)));
    poles.push_back(-std::exp(arg) * warped);
  }
  const double k_analog = std::pow(warped, order);

  // Bilinear transform (scipy.signal.bilinear_zpk with fs = 2): z = (4 + s)/(4 − s).
  const double fs2 = 2.0 * fs_design;
  C denominator(1.0, 0.0);
  std::vector<C> poles_z;
  poles_z.reserve(poles.size());
  for (const C& p : poles) {
    poles_z.push_back((fs2 + p) / (fs2 - p));
    denominator *= (fs2 - p);
  }
  const double k_digital = k_analog * (C(1.0, 0.0) / denominator).real();

  // zpk → tf (numpy.poly): expand Π(1 − r z⁻¹) by repeated convolution with [1, −r].
  auto poly = [](const std::vector<C>& roots) {
    std::vector<C> c{C(1.0, 0.0)};
    for (const C& r : roots) {
      std::vector<C> next(c.size() + 1, C(0.0, 0.0));
      for (std::size_t i = 0; i < c.size(); ++i) {
        next[i] += c[i];
        next[i + 1] += c[i] * (-r);
      }
      c.swap(next);
    }
    return c;
  };
  const std::vector<C> a_c = poly(poles_z);
  const std::vector<C> b_c = poly(std::vector<C>(static_cast<std::size_t>(order), C(-1.0, 0.0)));
  IirCoefficients f;
  f.b.resize(b_c.size());
  f.a.resize(a_c.size());
  // The poles come in exact conjugate pairs (and one real pole for odd N): the imaginary parts
  // of the expansion are rounding noise, dropped as numpy.poly does.
  for (std::size_t i = 0; i < b_c.size(); ++i) f.b[i] = k_digital * b_c[i].real();
  for (std::size_t i = 0; i < a_c.size(); ++i) f.a[i] = a_c[i].real();
  return f;
}

namespace detail {

/// Checks a filter and returns copies of b and a normalised by a_0 and padded to equal length.
inline void normalised_taps(const IirCoefficients& f, std::vector<double>& b, std::vector<double>& a,
                            const char* where) {
  check_arg(!f.a.empty() && !f.b.empty(), where, "empty coefficient vector");
  check_arg(f.a[0] != 0.0 && std::isfinite(f.a[0]), where, "a[0] must be non-zero and finite");
  const std::size_t n = f.taps();
  b.assign(n, 0.0);
  a.assign(n, 0.0);
  for (std::size_t i = 0; i < f.b.size(); ++i) b[i] = f.b[i] / f.a[0];
  for (std::size_t i = 0; i < f.a.size(); ++i) a[i] = f.a[i] / f.a[0];
}

/// lfilter on normalised, equal-length taps, state z (size taps − 1) updated in place.
/// Same recursion and operation order as scipy's C implementation.
inline void lfilter_in_place(const std::vector<double>& b, const std::vector<double>& a, std::vector<double>& x,
                             std::vector<double>& z) {
  const std::size_t n = b.size();
  if (n == 1) {
    for (double& v : x) v = v * b[0];
    return;
  }
  for (double& v : x) {
    const double xn = v;
    const double yn = z[0] + b[0] * xn;
    for (std::size_t k = 0; k + 2 < n; ++k) z[k] = z[k + 1] + xn * b[k + 1] - yn * a[k + 1];
    z[n - 2] = xn * b[n - 1] - yn * a[n - 1];
    v = yn;
  }
}

}  // namespace detail

/// Filters x with the direct form II transposed recursion, as scipy.signal.lfilter(b, a, x, zi=zi).
/// @param f the filter (normalised by a_0 internally).
/// @param x input samples.
/// @param zi initial state, taps − 1 values; empty means zero state.
/// @param zf if not null, receives the final state.
/// @throws InvalidArgument for empty coefficients, a_0 = 0, or zi of the wrong size.
inline std::vector<double> lfilter(const IirCoefficients& f, const std::vector<double>& x,
                                   const std::vector<double>& zi = {}, std::vector<double>* zf = nullptr) {
  constexpr const char* kWhere = "garrt::motion::lfilter";
  std::vector<double> b, a;
  detail::normalised_taps(f, b, a, kWhere);
  const std::size_t n = b.size();
  check_arg(zi.empty() || zi.size() == n - 1, kWhere, "zi has ", zi.size(), " values, expected ", n - 1);
  std::vector<double> z = zi.empty() ? std::vector<double>(n - 1, 0.0) : zi;
  std::vector<double> y = x;
  detail::lfilter_in_place(b, a, y, z);
  if (zf != nullptr) *zf = z;
  return y;
}

namespace detail {

/// Solves A x = b (A n×n, column-major, overwritten) by LU with partial pivoting in exactly the
/// floating-point operation order of reference (netlib) LAPACK's dgesv: recursive dgetrf2
/// (column scaled by the reciprocal pivot, dtrsm/dgemm updates), then dgetrs (row swaps, unit
/// lower and upper triangular solves). numpy.linalg.solve calls dgesv, so for the ill-conditioned
/// systems of high-order, low-cut-off filters (condition number ~1/Σa, 1e7 and more) this gives
/// scipy's lfilter_zi to the last bits, where any other elimination order would differ by
/// cond·ε ≈ 1e-9. Singular pivots are left as zeros (the filter designs here never have them).
inline void lapack_getrf2(std::size_t m, std::size_t n, double* a, std::size_t lda, std::size_t* ipiv) {
  auto at = [&](std::size_t i, std::size_t j) -> double& { return a[i + j * lda]; };
  if (m == 0 || n == 0) return;
  if (m == 1) {  // one row (dgetrf2 checks M = 1 first): nothing to eliminate
    ipiv[0] = 0;
    return;
  }
  if (n == 1) {
    std::size_t imax = 0;
    double amax = std::fabs(at(0, 0));
    for (std::size_t i = 1; i < m; ++i) {
      if (std::fabs(at(i, 0)) > amax) {
        amax = std::fabs(at(i, 0));
        imax = i;
      }
    }
    ipiv[0] = imax;
    if (at(imax, 0) != 0.0) {
      if (imax != 0) std::swap(at(0, 0), at(imax, 0));
      if (std::fabs(at(0, 0)) >= std::numeric_limits<double>::min()) {
        const double r = 1.0 / at(0, 0);
        for (std::size_t i = 1; i < m; ++i) at(i, 0) *= r;
      } else {
        for (std::size_t i = 1; i < m; ++i) at(i, 0) /= at(0, 0);
      }
    }
    return;
  }
  const std::size_t n1 = std::min(m, n) / 2;
  const std::size_t n2 = n - n1;
  lapack_getrf2(m, n1, a, lda, ipiv);
  // Apply the pivots to [A12; A22].
  for (std::size_t i = 0; i < n1; ++i) {
    if (ipiv[i] != i) {
      for (std::size_t j = n1; j < n; ++j) std::swap(at(i, j), at(ipiv[i], j));
    }
  }
  // A12 = L11⁻¹ A12 (dtrsm Left, Lower, NoTrans, Unit).
  for (std::size_t j = n1; j < n; ++j) {
    for (std::size_t k = 0; k < n1; ++k) {
      if (at(k, j) != 0.0) {
        for (std::size_t i = k + 1; i < n1; ++i) at(i, j) -= at(k, j) * at(i, k);
      }
    }
  }
  // A22 −= A21 A12 (dgemm, alpha = −1, beta = 1: temp = −B(l, j), C(i, j) += temp·A(i, l)).
  for (std::size_t j = n1; j < n; ++j) {
    for (std::size_t l = 0; l < n1; ++l) {
      const double temp = -at(l, j);
      for (std::size_t i = n1; i < m; ++i) at(i, j) += temp * at(i, l);
    }
  }
  lapack_getrf2(m - n1, n2, &at(n1, n1), lda, ipiv + n1);
  for (std::size_t i = n1; i < std::min(m, n); ++i) ipiv[i] += n1;
  // Apply the second block's pivots to A21.
  for (std::size_t i = n1; i < std::min(m, n); ++i) {
    if (ipiv[i] != i) {
      for (std::size_t j = 0; j < n1; ++j) std::swap(at(i, j), at(ipiv[i], j));
    }
  }
}

inline std::vector<double> lapack_gesv(std::size_t n, std::vector<double> a, std::vector<double> b) {
  std::vector<std::size_t> ipiv(n);
  lapack_getrf2(n, n, a.data(), n, ipiv.data());
  auto at = [&](std::size_t i, std::size_t j) { return a[i + j * n]; };
  for (std::size_t i = 0; i < n; ++i) {
    if (ipiv[i] != i) std::swap(b[i], b[ipiv[i]]);
  }
  for (std::size_t k = 0; k < n; ++k) {  // dtrsm Left, Lower, NoTrans, Unit
    if (b[k] != 0.0) {
      for (std::size_t i = k + 1; i < n; ++i) b[i] -= b[k] * at(i, k);
    }
  }
  for (std::size_t k = n; k-- > 0;) {  // dtrsm Left, Upper, NoTrans, Non-unit
    if (b[k] != 0.0) {
      b[k] /= at(k, k);
      for (std::size_t i = 0; i < k; ++i) b[i] -= b[k] * at(i, k);
    }
  }
  return b;
}

}  // namespace detail

/// Initial state of lfilter() for the step response steady state, as scipy.signal.lfilter_zi:
/// the solution of (I − Aᵀ) zi = b[1:] − a[1:]·b_0, A the companion matrix of a, solved as
/// numpy.linalg.solve does (detail::lapack_gesv). Scaled by x[0] it starts the filter as if the
/// input had been x[0] forever.
/// @throws InvalidArgument for empty coefficients or a_0 = 0.
inline std::vector<double> lfilter_zi(const IirCoefficients& f) {
  std::vector<double> b, a;
  detail::normalised_taps(f, b, a, "garrt::motion::lfilter_zi");
  const std::size_t n = b.size();
  if (n == 1) return {};
  const std::size_t m = n - 1;
  // companion(a).T has −a[1:] in the first column and ones on the superdiagonal (column-major).
  std::vector<double> i_minus_a(m * m, 0.0);
  for (std::size_t r = 0; r < m; ++r) i_minus_a[r + r * m] = 1.0;
  for (std::size_t r = 0; r < m; ++r) i_minus_a[r] = i_minus_a[r] - (-a[r + 1]);
  for (std::size_t r = 0; r + 1 < m; ++r) i_minus_a[r + (r + 1) * m] = 0.0 - 1.0;
  std::vector<double> rhs(m);
  for (std::size_t r = 0; r < m; ++r) rhs[r] = b[r + 1] - a[r + 1] * b[0];
  return detail::lapack_gesv(m, std::move(i_minus_a), std::move(rhs));
}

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
inline std::vector<double> filtfilt(const IirCoefficients& f, const std::vector<double>& x,
                                    FiltfiltPadding padding = FiltfiltPadding::scipy) {
  constexpr const char* kWhere = "garrt::motion::filtfilt";
  std::vector<double> b, a;
  detail::normalised_taps(f, b, a, kWhere);
  const std::size_t taps = b.size();
  const std::size_t pad = filtfilt_pad_length(taps, padding);
  const std::size_t n = x.size();
  check_arg(n > pad, kWhere, "the input has ", n, " samples; it must have more than ", pad,
            " (the padding length) for a filter of ", taps, " taps");
  const std::vector<double> zi = lfilter_zi(f);

  std::vector<double> ext;
  ext.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) ext.push_back(2.0 * x[0] - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) ext.push_back(2.0 * x[n - 1] - x[n - 1 - i]);

  std::vector<double> z(zi.size());
  for (std::size_t k = 0; k < zi.size(); ++k) z[k] = zi[k] * ext.front();
  detail::lfilter_in_place(b, a, ext, z);
  std::vector<double> rev(ext.rbegin(), ext.rend());
  for (std::size_t k = 0; k < zi.size(); ++k) z[k] = zi[k] * rev.front();
  detail::lfilter_in_place(b, a, rev, z);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = rev[rev.size() - 1 - pad - i];
  return y;
}

/// Zero-phase Butterworth low-pass: filtfilt(butterworth_lowpass(order, cutoff_hz, fs), x, padding).
/// @throws InvalidArgument as butterworth_lowpass() and filtfilt().
inline std::vector<double> butterworth_filtfilt(const std::vector<double>& x, int order, double cutoff_hz,
                                                double sampling_rate_hz,
                                                FiltfiltPadding padding = FiltfiltPadding::scipy) {
  return filtfilt(butterworth_lowpass(order, cutoff_hz, sampling_rate_hz), x, padding);
}

}  // namespace garrt::motion
