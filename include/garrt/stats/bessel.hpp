#pragma once
/// @file
/// log I_ν(x), the ratio I_{ν+1}/I_ν, the von Mises–Fisher normaliser log C_p(κ), the mean
/// resultant length A_p(κ) and its inverse.
///
/// Accuracy: ≤ 1e-12 relative (checked against mpmath in tests/stats/test_bessel.cpp) for
/// 0 ≤ ν ≤ 25 and 0 ≤ x ≤ 1e300; no overflow anywhere (Boost.Math's cyl_bessel_i(1, x) overflows
/// at x ≈ 714, which is why this file exists). Method: the ascending series below
/// x = max(30, ν²), the asymptotic series above it, both as log-prefactor × sum.

#include <cmath>
#include <limits>

#include "garrt/error.hpp"
#include "garrt/stats/detail/bessel_series.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::stats {

namespace detail {
inline void check_bessel_args(const char* where, double nu, double x) {
  check_arg(nu >= 0.0 && nu <= kMaxBesselOrder, where, "order nu must be in [0, 25], got ", nu);
  check_arg(x >= 0.0 && !std::isnan(x), where, "argument must be >= 0, got ", x);
}
}  // namespace detail

/// log I_ν(x), the modified Bessel function of the first kind, for 0 ≤ ν ≤ 25 and x ≥ 0.
/// log I_0(0) = 0 and log I_ν(0) = −∞ for ν > 0; +∞ only for x = +∞.
/// @throws InvalidArgument for ν outside [0, 25], x < 0 or NaN.
inline double log_bessel_i(double nu, double x) {
  detail::check_bessel_args("garrt::stats::log_bessel_i", nu, x);
  if (x == 0.0) return nu == 0.0 ? 0.0 : -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  if (x < detail::bessel_asymptotic_threshold(nu)) {
    return nu * std::log(0.5 * x) - log_gamma(nu + 1.0) + std::log1p(detail::bessel_i_series_tail(nu, x));
  }
  return x - 0.5 * (kLog2Pi + std::log(x)) + std::log1p(detail::bessel_i_asymptotic_tail(nu, x));
}

/// I_{ν+1}(x) / I_ν(x) for 0 ≤ ν ≤ 24, x ≥ 0, with no overflow for any x.
/// @throws InvalidArgument for ν outside [0, 24], x < 0 or NaN.
inline double bessel_i_ratio(double nu, double x) {
  detail::check_bessel_args("garrt::stats::bessel_i_ratio", nu + 1.0, x);
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (x < detail::bessel_asymptotic_threshold(nu + 1.0)) {
    const double t1 = detail::bessel_i_series_tail(nu + 1.0, x);
    const double t0 = detail::bessel_i_series_tail(nu, x);
    return (0.5 * x / (nu + 1.0)) * ((1.0 + t1) / (1.0 + t0));
  }
  const double s1 = detail::bessel_i_asymptotic_tail(nu + 1.0, x);
  const double s0 = detail::bessel_i_asymptotic_tail(nu, x);
  return (1.0 + s1) / (1.0 + s0);
}

/// log C_p(κ), the normaliser of the von Mises–Fisher density on S^{p−1}:
/// C_p(κ) = κ^{p/2−1} / ((2π)^{p/2} I_{p/2−1}(κ)), so that f(x) = C_p(κ) e^{κ μᵀx}.
/// At κ = 0 it is −log |S^{p−1}|, reached continuously.
/// @throws InvalidArgument for p outside [2, 52] or κ < 0.
inline double log_vmf_normalizer(int p, double kappa) {
  check_arg(p >= 2 && p <= 52, "garrt::stats::log_vmf_normalizer", "dimension p must be in [2, 52], got ", p);
  check_arg(kappa >= 0.0 && std::isfinite(kappa), "garrt::stats::log_vmf_normalizer",
            "kappa must be finite and >= 0, got ", kappa);
  const double nu = 0.5 * p - 1.0;
  const double half_p_log_2pi = 0.5 * p * kLog2Pi;
  if (kappa < detail::bessel_asymptotic_threshold(nu)) {
    // ν log κ − log I_ν(κ) = ν log 2 + log Γ(ν+1) − log1p(tail): no cancellation as κ → 0.
    return nu * kLog2 + log_gamma(nu + 1.0) - half_p_log_2pi - std::log1p(detail::bessel_i_series_tail(nu, kappa));
  }
  return nu * std::log(kappa) - half_p_log_2pi - kappa + 0.5 * (kLog2Pi + std::log(kappa)) -
         std::log1p(detail::bessel_i_asymptotic_tail(nu, kappa));
}

/// log C_p(κ) + κ, the vMF log density at its mean, computed without the −κ of log C_p(κ): the sum
/// log C_p(κ) + κ μᵀx of two terms near ±κ kept no digit at κ = 1e18 (the density's log at its mean
/// came out as the Gaussian term alone). Same domain and errors as log_vmf_normalizer.
inline double log_vmf_normalizer_plus_kappa(int p, double kappa) {
  check_arg(p >= 2 && p <= 52, "garrt::stats::log_vmf_normalizer_plus_kappa", "dimension p must be in [2, 52], got ", p);
  check_arg(kappa >= 0.0 && std::isfinite(kappa), "garrt::stats::log_vmf_normalizer_plus_kappa",
            "kappa must be finite and >= 0, got ", kappa);
  const double nu = 0.5 * p - 1.0;
  if (kappa < detail::bessel_asymptotic_threshold(nu)) return log_vmf_normalizer(p, kappa) + kappa;
  return nu * std::log(kappa) - 0.5 * p * kLog2Pi + 0.5 * (kLog2Pi + std::log(kappa)) -
         std::log1p(detail::bessel_i_asymptotic_tail(nu, kappa));
}

/// Mean resultant length A_p(κ) = E[μᵀx] = I_{p/2}(κ) / I_{p/2−1}(κ) of vMF(μ, κ) on S^{p−1}.
/// @throws InvalidArgument for p outside [2, 50] or κ < 0.
inline double mean_resultant_length(int p, double kappa) {
  check_arg(p >= 2 && p <= 50, "garrt::stats::mean_resultant_length", "dimension p must be in [2, 50], got ", p);
  check_arg(kappa >= 0.0 && !std::isnan(kappa), "garrt::stats::mean_resultant_length", "kappa must be >= 0, got ",
            kappa);
  return bessel_i_ratio(0.5 * p - 1.0, kappa);
}

/// The κ with A_p(κ) = r, the maximum-likelihood concentration for mean resultant length r:
/// Banerjee et al. (2005) approximation r(p − r²)/(1 − r²), refined by Newton steps on
/// A_p(κ) − r with A_p'(κ) = 1 − A_p² − (p−1)A_p/κ (Sra 2012). Returns 0 for r = 0 and +∞ for r = 1.
/// @throws InvalidArgument for r outside [0, 1] or p outside [2, 50].
inline double inverse_mean_resultant_length(int p, double r) {
  check_arg(p >= 2 && p <= 50, "garrt::stats::inverse_mean_resultant_length", "dimension p must be in [2, 50], got ",
            p);
  check_arg(r >= 0.0 && r <= 1.0, "garrt::stats::inverse_mean_resultant_length", "r must be in [0, 1], got ", r);
  if (r == 0.0) return 0.0;
  if (r == 1.0) return std::numeric_limits<double>::infinity();
  double kappa = r * (p - r * r) / ((1.0 - r) * (1.0 + r));
  for (int it = 0; it < 100; ++it) {
    const double a = mean_resultant_length(p, kappa);
    double slope = 1.0 - a * a - (p - 1.0) * a / kappa;
    if (!(slope > 0.0)) slope = 0.5 * (p - 1.0) / (kappa * kappa);  // large-κ limit, when rounding ate it
    double next = kappa - (a - r) / slope;
    if (!(next > 0.0)) next = 0.5 * kappa;
    const bool done = std::fabs(next - kappa) <= 1e-15 * kappa;
    kappa = next;
    if (done) break;
  }
  return kappa;
}

}  // namespace garrt::stats
