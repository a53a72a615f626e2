#pragma once
/// @file
/// The two representations behind garrt::stats::log_bessel_i: the ascending power series and the
/// large-argument asymptotic series (Abramowitz & Stegun 9.6.10 and 9.7.1), each kept as a known
/// log-prefactor times a sum, so that ratios and logs never form I_ν itself.

#include <cmath>
#include <limits>

#include "garrt/stats/special.hpp"

namespace garrt::stats::detail {

/// Largest order supported: the power series is summed in double up to x = max(30, ν²), which must
/// not overflow (ν = 25 reaches about 1e233).
inline constexpr double kMaxBesselOrder = 25.0;

/// Where the asymptotic series takes over: its terms shrink from the first while 4ν² < 8x, and at
/// x ≥ 30 the neglected e^{−2x} part is below 1e-26.
inline double bessel_asymptotic_threshold(double nu) { return std::max(30.0, nu * nu); }

/// I_ν(x) = (x/2)^ν / Γ(ν+1) · (1 + tail), tail = Σ_{k≥1} Π_{j≤k} (x²/4)/(j(ν+j)).
/// All terms are positive: no cancellation; the tail is kept apart so log1p(tail) stays exact
/// for tiny x.
inline double bessel_i_series_tail(double nu, double x) {
  const double q = 0.25 * x * x;
  double term = 1.0;
  double tail = 0.0;
  for (int k = 1; k < 2000; ++k) {
    term *= q / (k * (nu + k));
    tail += term;
    if (term <= tail * 1e-17) break;
  }
  return tail;
}

/// I_ν(x) = e^x / √(2πx) · S, S = Σ_k (−1)^k a_k(ν) / x^k, a_k = Π_{j≤k} (4ν² − (2j−1)²) / (k! 8^k).
/// Returns S − 1 (the sum less its leading 1), summed until the terms fall below 1e-17 of the sum.
inline double bessel_i_asymptotic_tail(double nu, double x) {
  const double mu = 4.0 * nu * nu;
  double term = 1.0;
  double tail = 0.0;
  for (int k = 1; k < 500; ++k) {
    const double odd = 2.0 * k - 1.0;
    const double next = -term * (mu - odd * odd) / (8.0 * k * x);
    if (std::fabs(next) > std::fabs(term)) break;  // asymptotic series: stop at the smallest term
    term = next;
    tail += term;
    if (term == 0.0 || std::fabs(term) <= 1e-17 * std::fabs(1.0 + tail)) break;
  }
  return tail;
}

}  // namespace garrt::stats::detail
