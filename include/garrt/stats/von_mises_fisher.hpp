#pragma once
/// @file
/// The von Mises–Fisher distribution on S^{P−1} and its antipodally symmetric variant.
///
/// vMF(μ, κ): f(x) = C_P(κ) exp(κ μᵀx). Antipodal: f(x) = ½[vMF(μ, κ) + vMF(−μ, κ)]
/// = C_P(κ) cosh(κ μᵀx), the right likelihood for unit quaternions, where q and −q are one rotation.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "garrt/error.hpp"
#include "garrt/stats/bessel.hpp"
#include "garrt/stats/detail/gauss_legendre.hpp"
#include "garrt/stats/gamma.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::stats {

namespace detail {

/// Angle θ = acos(μᵀx) of vMF(μ, κ) on S^{P−1} has density ∝ e^{κ(cos θ − 1)} sin^{P−2}θ on [0, π];
/// folded (antipodal) it is θ' = acos|μᵀx| on [0, π/2] with density ∝ [e^{κ(cos θ−1)} +
/// e^{−κ(cos θ+1)}] sin^{P−2}θ. Returns the θ with P(angle ≤ θ) = prob, by composite
/// Gauss–Legendre quadrature over the region that holds the mass and bisection within a panel;
/// the result is accurate to about 1e-10 of the peak width.
inline double vmf_angle_quantile(int p, double kappa, bool folded, double prob) {
  const double range = folded ? 0.5 * kPi : kPi;
  // Beyond 12/√κ the first exponential is below e^{−70}: nothing of the mass is left there.
  const double hi = kappa > 0.0 ? std::min(range, 14.0 / std::sqrt(kappa)) : range;
  auto density = [=](double t) {
    const double s = std::sin(0.5 * t), c = std::cos(0.5 * t);
    // κ · (2 s²), not 2κ · s²: 2κ overflows at the largest double.
    double d = std::exp(-kappa * (2.0 * s * s));
    if (folded) d += std::exp(-kappa * (2.0 * c * c));
    // sin θ / hi rather than sin θ: for κ ≥ 1e200 the unscaled integrand underflows to 0.
    return d * std::pow(std::sin(t) / hi, p - 2);
  };
  constexpr int kPanels = 64;
  std::array<double, kPanels + 1> cum{};
  const double h = hi / kPanels;
  for (int i = 0; i < kPanels; ++i) cum[i + 1] = cum[i] + gauss_legendre(density, i * h, (i + 1) * h);
  const double target = prob * cum[kPanels];
  int k = 0;
  while (k < kPanels - 1 && cum[k + 1] < target) ++k;
  double a = k * h, b = (k + 1) * h;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + b);
    (cum[k] + gauss_legendre(density, k * h, m) < target ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace detail

/// vMF(μ, κ) on the unit sphere S^{P−1} ⊂ R^P (P = 4 for quaternions, P = 3 for directions).
template <int P>
class VonMisesFisher {
  static_assert(P >= 2 && P <= 50, "garrt::stats::VonMisesFisher: dimension P must be in [2, 50]");

 public:
  using Vector = Eigen::Matrix<double, P, 1>;

  /// @param mean any non-zero finite vector; it is normalised
  /// @param kappa concentration, finite and ≥ 0 (κ = 0 is the uniform distribution)
  /// @throws InvalidArgument otherwise.
  VonMisesFisher(const Vector& mean, double kappa) : kappa_(kappa) {
    check_arg(mean.allFinite() && !mean.isZero(0.0), "garrt::stats::VonMisesFisher", "mean must be a finite non-zero vector");
    check_arg(std::isfinite(kappa) && kappa >= 0.0, "garrt::stats::VonMisesFisher",
              "kappa must be finite and >= 0, got ", kappa);
    const double n = mean.norm();
    if (std::isfinite(n) && n >= 1e-150) {
      mean_ = mean / n;
    } else {
      // Entries near the largest double overflow the norm (near the smallest it underflows):
      // scale by the largest entry first.
      const Vector scaled = mean / mean.cwiseAbs().maxCoeff();
      mean_ = scaled / scaled.norm();
    }
    log_c_ = log_vmf_normalizer(P, kappa_);
    log_mode_ = log_vmf_normalizer_plus_kappa(P, kappa_);
    // Wood (1994) constants, b in the cancellation-free form (P−1)/(2κ + √(4κ² + (P−1)²)); above
    // κ = 1e150, where 4κ² would overflow and make b = 0 (a rejection loop that never accepts), as
    // r/(1 + √(1 + r²)) with r = (P−1)/(2κ), which keeps b > 0 up to the largest double.
    const double pm1 = P - 1.0;
    if (kappa_ < 1e150) {
      b_ = pm1 / (2.0 * kappa_ + std::sqrt(4.0 * kappa_ * kappa_ + pm1 * pm1));
    } else {
      const double r = 0.5 * pm1 / kappa_;  // not pm1 / (2κ): 2κ overflows at the largest double
      b_ = r / (1.0 + std::sqrt(1.0 + r * r));
    }
    one_minus_x0_ = 2.0 * b_ / (1.0 + b_);
    x0_ = (1.0 - b_) / (1.0 + b_);
    log_1mx0sq_ = std::log(4.0 * b_) - 2.0 * std::log1p(b_);
    // Householder reflection taking e1 to ±μ, built from whichever of e1 ± μ is longer.
    flip_ = mean_[0] >= 0.0;
    house_ = mean_;
    house_[0] += flip_ ? 1.0 : -1.0;
    if (!flip_) house_ = -house_;
    house_scale_ = 2.0 / house_.squaredNorm();
  }

  const Vector& mean() const { return mean_; }
  double kappa() const { return kappa_; }
  /// log C_P(κ).
  double log_normalizer() const { return log_c_; }
  /// κ μᵀx: the log density less its normaliser.
  double log_kernel(const Vector& x) const { return kappa_ * mean_.dot(x); }
  /// log C_P(κ) + κ: the log density at the mean.
  double log_mode() const { return log_mode_; }
  /// 1 − cos∠(μ, x), x taken on the sphere (x/‖x‖; 1 for x = 0, NaN for NaN), without the cancellation of
  /// 1 − μᵀx near the mean: ‖x − (μᵀx)μ‖² / (‖x‖(‖x‖ + μᵀx)) where μᵀx > 0.
  double one_minus_cosine(const Vector& x) const {
    const double n = x.norm(), d = mean_.dot(x);
    if (n == 0.0) return 1.0;
    if (std::isnan(n)) return n;  // NaN stays NaN
    if (!(d > 0.0)) return 1.0 - d / n;
    return (x - d * mean_).squaredNorm() / (n * (n + d));
  }
  /// log C_P(κ) + κ cos∠(μ, x), as log_mode() − κ(1 − cos): accurate for any κ, where log C_P(κ) +
  /// κ μᵀx loses ~κ·1e-16 (every digit at κ = 1e18). x is taken on the sphere (x/‖x‖).
  double log_pdf(const Vector& x) const { return log_mode_ - kappa_ * one_minus_cosine(x); }
  /// log C_P(κ) cosh(κ cos∠(μ, x)), the antipodally symmetric density, as accurately:
  /// κ|c| − log 2 + log1p(e^{−2κ|c|}) for log cosh(κc), with 1 − |c| from one_minus_cosine(±x).
  double log_pdf_antipodal(const Vector& x) const {
    const double d = mean_.dot(x) >= 0.0 ? one_minus_cosine(x) : one_minus_cosine(-x);
    return log_mode_ - kappa_ * d - kLog2 + std::log1p(std::exp(-2.0 * kappa_ * (1.0 - d)));
  }
  /// E[μᵀx] = A_P(κ).
  double mean_resultant_length() const { return stats::mean_resultant_length(P, kappa_); }
  /// The angle θ from the mean, acos(μᵀx), below which a fraction `prob` of the mass lies.
  double angle_quantile(double prob) const {
    check_arg(prob > 0.0 && prob < 1.0, "garrt::stats::VonMisesFisher::angle_quantile", "prob must be in (0, 1)");
    return detail::vmf_angle_quantile(P, kappa_, false, prob);
  }

  /// Wood (1994): w = μᵀx by rejection from a Beta envelope, then a uniform tangent direction.
  template <class URBG>
  Vector sample(URBG& g) const {
    double one_minus_w;  // 1 − w, kept apart from w so that κ = 1e6 keeps its digits
    if constexpr (P == 3) {
      // S²: the inverse CDF of w is exact, w = 1 + log(u + (1−u)e^{−2κ})/κ.
      const double u = uniform_open01(g);
      one_minus_w = kappa_ > 0.0 ? -std::log1p((1.0 - u) * std::expm1(-2.0 * kappa_)) / kappa_ : 2.0 * u;
    } else {
      for (;;) {
        const double z = beta_half_pm1(g);
        const double den = 1.0 - (1.0 - b_) * z;
        one_minus_w = 2.0 * b_ * z / den;
        // κw + (P−1) log(1 − x0 w) − c ≥ log u, with c = κ x0 + (P−1) log(1 − x0²).
        const double one_minus_x0w = one_minus_x0_ + x0_ * one_minus_w;
        const double t = kappa_ * (one_minus_x0_ - one_minus_w) + (P - 1.0) * (std::log(one_minus_x0w) - log_1mx0sq_);
        if (t >= std::log(uniform_open01(g))) break;
      }
    }
    return point_at(g, one_minus_w);
  }

  /// A uniformly random point x with 1 − μᵀx = `one_minus_w` (in [0, 2]): the last step of
  /// sample(), for samplers that draw the angle from the mean themselves (truncated draws).
  template <class URBG>
  Vector point_at(URBG& g, double one_minus_w) const {
    const double w = 1.0 - one_minus_w;
    const double radial = std::sqrt(std::max(0.0, one_minus_w * (2.0 - one_minus_w)));
    Vector x;
    x[0] = w;
    unit_tangent(g, x, radial);
    // Reflect e1 to μ: x ← H x with H = I − 2 h hᵀ/hᵀh; when H maps e1 to −μ, negate.
    const Vector y = x - (house_scale_ * house_.dot(x)) * house_;
    return flip_ ? Vector(-y) : y;
  }

 private:
  /// z ~ Beta((P−1)/2, (P−1)/2).
  template <class URBG>
  static double beta_half_pm1(URBG& g) {
    if constexpr (P == 4) {
      // Beta(3/2, 3/2) is the semicircle law on [0, 1]: the abscissa of a uniform point in the disk.
      double u, v;
      do {
        u = 2.0 * uniform01(g) - 1.0;
        v = 2.0 * uniform01(g) - 1.0;
      } while (u * u + v * v >= 1.0);
      return 0.5 * (1.0 + u);
    } else {
      const Gamma gam(0.5 * (P - 1), 1.0);
      const double a = gam.sample(g), b = gam.sample(g);
      return a / (a + b);
    }
  }

  /// Fills x[1..P) with a uniform direction on S^{P−2} scaled by `radial`.
  template <class URBG>
  static void unit_tangent(URBG& g, Vector& x, double radial) {
    if constexpr (P == 2) {
      x[1] = uniform01(g) < 0.5 ? -radial : radial;
    } else if constexpr (P == 3) {
      double u, v;
      const double s = uniform_in_disc(g, u, v);
      x[1] = radial * (u * u - v * v) / s;
      x[2] = radial * 2.0 * u * v / s;
    } else if constexpr (P == 4) {
      // Marsaglia (1972): a uniform point on S².
      double u, v;
      const double s = uniform_in_disc(g, u, v, /*reject_centre=*/false);
      const double r = 2.0 * std::sqrt(1.0 - s);
      x[1] = radial * u * r;
      x[2] = radial * v * r;
      x[3] = radial * (1.0 - 2.0 * s);
    } else {
      Eigen::Matrix<double, P - 1, 1> z;
      double n2;
      do {
        standard_normals(g, z, P - 1);
        n2 = z.squaredNorm();
      } while (n2 == 0.0);
      x.template tail<P - 1>() = (radial / std::sqrt(n2)) * z;
    }
  }

  Vector mean_;
  double kappa_;
  double log_c_ = 0.0;
  double log_mode_ = 0.0;
  double b_ = 1.0, x0_ = 0.0, one_minus_x0_ = 1.0, log_1mx0sq_ = 0.0;
  Vector house_;
  double house_scale_ = 1.0;
  bool flip_ = true;
};

/// The antipodally symmetric vMF ½[vMF(μ, κ) + vMF(−μ, κ)], density C_P(κ) cosh(κ μᵀx):
/// x and −x are equally likely, as q and −q are for quaternions. The mean is reported with its
/// first coordinate ≥ 0.
template <int P>
class AntipodalVonMisesFisher {
 public:
  using Vector = typename VonMisesFisher<P>::Vector;

  /// @throws InvalidArgument as VonMisesFisher.
  AntipodalVonMisesFisher(const Vector& mean, double kappa) : vmf_(canonical_sign(mean), kappa) {}

  const Vector& mean() const { return vmf_.mean(); }
  double kappa() const { return vmf_.kappa(); }
  double log_normalizer() const { return vmf_.log_normalizer(); }
  /// log cosh(κ μᵀx), stable for any κ.
  double log_kernel(const Vector& x) const { return log_cosh(vmf_.log_kernel(x)); }
  /// log C_P(κ) cosh(κ cos∠(μ, x)), accurate for any κ (VonMisesFisher::log_pdf_antipodal).
  double log_pdf(const Vector& x) const { return vmf_.log_pdf_antipodal(x); }
  /// The angle acos|μᵀx| below which a fraction `prob` of the mass lies.
  double angle_quantile(double prob) const {
    check_arg(prob > 0.0 && prob < 1.0, "garrt::stats::AntipodalVonMisesFisher::angle_quantile",
              "prob must be in (0, 1)");
    return detail::vmf_angle_quantile(P, vmf_.kappa(), true, prob);
  }
  /// A vMF(μ, κ) draw with its sign flipped with probability ½.
  template <class URBG>
  Vector sample(URBG& g) const {
    const Vector x = vmf_.sample(g);
    return (detail::bits64(g) >> 63) ? Vector(-x) : x;
  }
  /// The plain vMF(μ, κ) half of the mixture.
  const VonMisesFisher<P>& half() const { return vmf_; }

 private:
  static Vector canonical_sign(const Vector& m) {
    for (int i = 0; i < P; ++i) {
      if (m[i] > 0.0) return m;
      if (m[i] < 0.0) return -m;
    }
    return m;
  }
  VonMisesFisher<P> vmf_;
};

}  // namespace garrt::stats
