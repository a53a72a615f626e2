#include "garrt/motion/butterworth.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::motion {

namespace {


/// Checks a filter and returns copies of b and a normalised by a_0 and padded to equal length.
void normalised_taps(const IirCoefficients& f, std::vector<double>& b, std::vector<double>& a,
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
void lfilter_in_place(const std::vector<double>& b, const std::vector<double>& a, std::vector<double>& x,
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



/// Solves A x = b (A n×n, column-major, overwritten) by LU with partial pivoting in exactly the
/// floating-point operation order of reference (netlib) LAPACK's dgesv: recursive dgetrf2
/// (column scaled by the reciprocal pivot, dtrsm/dgemm updates), then dgetrs (row swaps, unit
/// lower and upper triangular solves). numpy.linalg.solve calls dgesv, so for the ill-conditioned
/// systems of high-order, low-cut-off filters (condition number ~1/Σa, 1e7 and more) this gives
/// scipy's lfilter_zi to the last bits, where any other elimination order would differ by
/// cond·ε ≈ 1e-9. Singular pivots are left as zeros (the filter designs here never have them).
void lapack_getrf2(std::size_t m, std::size_t n, double* a, std::size_t lda, std::size_t* ipiv) {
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

std::vector<double> lapack_gesv(std::size_t n, std::vector<double> a, std::vector<double> b) {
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


using Complex = std::complex<double>;

/// Analogue Butterworth prototype (scipy.signal.buttap) scaled to the cut-off `warped`
/// (lp2lp_zpk): poles −exp(iπm/(2N))·warped, m = −N+1, −N+3, …, N−1.
std::vector<Complex> analogue_poles(int order, double warped) {
  std::vector<Complex> poles;
  poles.reserve(static_cast<std::size_t>(order));
  for (int m = -order + 1; m < order; m += 2) {
    // numpy divides a complex by a real as Smith's algorithm does: multiply by 1/(2N).
    const Complex arg(0.0, (kPi * static_cast<double>(m)) * (1.0 / static_cast<double>(2 * order)));
    poles.push_back(-std::exp(arg) * warped);
  }
  return poles;
}

/// zpk → tf (numpy.poly): expands Π(1 − r z⁻¹) by repeated convolution with [1, −r].
std::vector<Complex> poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{Complex(1.0, 0.0)};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, Complex(0.0, 0.0));
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] += c[i] * (-r);
    }
    c.swap(next);
  }
  return c;
}

}  // namespace

IirCoefficients butterworth_lowpass(int order, double cutoff_hz, double sampling_rate_hz) {
  constexpr const char* kWhere = "garrt::motion::butterworth_lowpass";
  check_arg(order >= 1, kWhere, "order must be at least 1, got ", order);
  check_arg(std::isfinite(sampling_rate_hz) && sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive, got ",
            sampling_rate_hz);
  check_arg(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sampling_rate_hz, kWhere,
            "cut-off must lie in (0, ", 0.5 * sampling_rate_hz, ") Hz, got ", cutoff_hz);
  const double wn = 2.0 * cutoff_hz / sampling_rate_hz;  // scipy: Wn = 2*Wn/fs
  const double fs_design = 2.0;
  const double warped = 2.0 * fs_design * std::tan(kPi * wn / fs_design);
  const std::vector<Complex> poles = analogue_poles(order, warped);
  const double k_analog = std::pow(warped, order);

  // Bilinear transform (scipy.signal.bilinear_zpk with fs = 2): z = (4 + s)/(4 − s).
  const double fs2 = 2.0 * fs_design;
  Complex denominator(1.0, 0.0);
  std::vector<Complex> poles_z;
  poles_z.reserve(poles.size());
  for (const Complex& p : poles) {
    poles_z.push_back((fs2 + p) / (fs2 - p));
    denominator *= (fs2 - p);
  }
  const double k_digital = k_analog * (Complex(1.0, 0.0) / denominator).real();

  const std::vector<Complex> a_c = poly(poles_z);
  const std::vector<Complex> b_c = poly(std::vector<Complex>(static_cast<std::size_t>(order), Complex(-1.0, 0.0)));
  IirCoefficients f;
  f.b.resize(b_c.size());
  f.a.resize(a_c.size());
  // The poles come in exact conjugate pairs (and one real pole for odd N): the imaginary parts
  // of the expansion are rounding noise, dropped as numpy.poly does.
  for (std::size_t i = 0; i < b_c.size(); ++i) f.b[i] = k_digital * b_c[i].real();
  for (std::size_t i = 0; i < a_c.size(); ++i) f.a[i] = a_c[i].real();
  return f;
}

std::vector<double> lfilter(const IirCoefficients& f, const std::vector<double>& x,
                            const std::vector<double>& zi, std::vector<double>* zf) {
  constexpr const char* kWhere = "garrt::motion::lfilter";
  std::vector<double> b, a;
  normalised_taps(f, b, a, kWhere);
  const std::size_t n = b.size();
  check_arg(zi.empty() || zi.size() == n - 1, kWhere, "zi has ", zi.size(), " values, expected ", n - 1);
  std::vector<double> z = zi.empty() ? std::vector<double>(n - 1, 0.0) : zi;
  std::vector<double> y = x;
  lfilter_in_place(b, a, y, z);
  if (zf != nullptr) *zf = z;
  return y;
}

std::vector<double> lfilter_zi(const IirCoefficients& f) {
  std::vector<double> b, a;
  normalised_taps(f, b, a, "garrt::motion::lfilter_zi");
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
  return lapack_gesv(m, std::move(i_minus_a), std::move(rhs));
}

std::vector<double> filtfilt(const IirCoefficients& f, const std::vector<double>& x,
                             FiltfiltPadding padding) {
  constexpr const char* kWhere = "garrt::motion::filtfilt";
  std::vector<double> b, a;
  normalised_taps(f, b, a, kWhere);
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
  lfilter_in_place(b, a, ext, z);
  std::vector<double> rev(ext.rbegin(), ext.rend());
  for (std::size_t k = 0; k < zi.size(); ++k) z[k] = zi[k] * rev.front();
  lfilter_in_place(b, a, rev, z);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = rev[rev.size() - 1 - pad - i];
  return y;
}

std::vector<double> butterworth_filtfilt(const std::vector<double>& x, int order, double cutoff_hz,
                                         double sampling_rate_hz,
                                         FiltfiltPadding padding) {
  return filtfilt(butterworth_lowpass(order, cutoff_hz, sampling_rate_hz), x, padding);
}

}  // namespace garrt::motion
