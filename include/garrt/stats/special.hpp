#pragma once
/// @file
/// Small special functions, all in log space where it matters: log Γ, log cosh, log-sum-exp.

#include <algorithm>
#include <cmath>
#include <limits>

#include "garrt/constants.hpp"

namespace garrt::stats {

using garrt::kPi;
inline constexpr double kLog2 = 0.693147180559945309417232121458176568;
inline constexpr double kLog2Pi = 1.83787706640934548356065947281123527;
inline constexpr double kLogPi = 1.14472988584940017414342735135305871;

/// log Γ(x) for x > 0, without touching the global `signgam` (so it is safe on threads).
inline double log_gamma(double x) {
#if defined(__GLIBC__)
  int sign = 0;
  return ::lgamma_r(x, &sign);
#else
  return std::lgamma(x);
#endif
}

/// log cosh(x), exact for every finite x: |x| + log1p(e^{−2|x|}) − log 2 (no overflow at |x| > 710).
inline double log_cosh(double x) {
  const double a = std::fabs(x);
  // Beyond |x| = 19, log1p(e^{−2|x|}) < 3e-17 is below half an ulp of |x| − log 2: skip it.
  if (a > 19.0) return a - kLog2;
  return a + std::log1p(std::exp(-2.0 * a)) - kLog2;
}

/// log(e^a + e^b) without overflow.
inline double log_add_exp(double a, double b) {
  if (a == -std::numeric_limits<double>::infinity()) return b;
  if (b == -std::numeric_limits<double>::infinity()) return a;
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(-std::fabs(a - b)));
}

/// log Σ exp(v_i) over [first, last), −∞ for an empty range.
template <class It>
inline double log_sum_exp(It first, It last) {
  double m = -std::numeric_limits<double>::infinity();
  for (It it = first; it != last; ++it) m = std::max(m, static_cast<double>(*it));
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (It it = first; it != last; ++it) s += std::exp(static_cast<double>(*it) - m);
  return m + std::log(s);
}

/// Logistic function 1/(1 + e^{−x}), stable for large |x|.
inline double logistic(double x) {
  if (x > 40.0) return 1.0;  // 1 − σ(x) < 4.3e-18: below the resolution of a 53-bit uniform
  if (x >= 0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

}  // namespace garrt::stats
