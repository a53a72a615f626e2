#pragma once
/// @file
/// Gamma, inverse-gamma and chi-square distributions as value types.

#include <cmath>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::stats {

/// Gamma(shape k, scale θ): density x^{k−1} e^{−x/θ} / (Γ(k) θ^k) on x > 0; mean kθ, variance kθ².
class Gamma {
 public:
  /// @throws InvalidArgument unless shape and scale are finite and > 0.
  Gamma(double shape, double scale) : shape_(shape), scale_(scale) {
    check_arg(std::isfinite(shape) && shape > 0.0, "garrt::stats::Gamma", "shape must be finite and > 0, got ", shape);
    check_arg(std::isfinite(scale) && scale > 0.0, "garrt::stats::Gamma", "scale must be finite and > 0, got ", scale);
    log_norm_ = -log_gamma(shape_) - shape_ * std::log(scale_);
  }
  double shape() const { return shape_; }
  double scale() const { return scale_; }
  double mean() const { return shape_ * scale_; }
  double variance() const { return shape_ * scale_ * scale_; }

  /// Unnormalised log density (k−1) log x − x/θ.
  double log_kernel(double x) const {
    if (!(x > 0.0)) return -std::numeric_limits<double>::infinity();
    return (shape_ - 1.0) * std::log(x) - x / scale_;
  }
  double log_pdf(double x) const { return log_norm_ + log_kernel(x); }

  /// Marsaglia & Tsang (2000); for k < 1, Gamma(k+1)·U^{1/k} (their §6).
  template <class URBG>
  double sample(URBG& g) const {
    if (shape_ >= 1.0) return scale_ * standard_sample(g, shape_);
    const double boost = std::exp(std::log(uniform_open01(g)) / shape_);
    return scale_ * standard_sample(g, shape_ + 1.0) * boost;
  }

 private:
  template <class URBG>
  static double standard_sample(URBG& g, double k) {
    const double d = k - 1.0 / 3.0;
    const double c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      double x, v;
      do {
        x = standard_normal(g);
        v = 1.0 + c * x;
      } while (v <= 0.0);
      v = v * v * v;
      const double u = uniform_open01(g);
      const double x2 = x * x;
      if (u < 1.0 - 0.0331 * x2 * x2) return d * v;
      if (std::log(u) < 0.5 * x2 + d * (1.0 - v + std::log(v))) return d * v;
    }
  }

  double shape_, scale_, log_norm_;
};

/// Chi-square with ν degrees of freedom: Gamma(ν/2, 2).
inline Gamma chi_squared(double dof) {
  check_arg(std::isfinite(dof) && dof > 0.0, "garrt::stats::chi_squared", "dof must be finite and > 0, got ", dof);
  return Gamma(0.5 * dof, 2.0);
}

/// Inverse-gamma(shape a, scale b): X = 1/Y with Y ~ Gamma(a, 1/b); density b^a x^{−a−1} e^{−b/x} / Γ(a).
class InverseGamma {
 public:
  /// @throws InvalidArgument unless shape and scale are finite and > 0.
  InverseGamma(double shape, double scale) : gamma_(shape, 1.0 / scale), shape_(shape), scale_(scale) {
    check_arg(std::isfinite(scale) && scale > 0.0, "garrt::stats::InverseGamma", "scale must be finite and > 0, got ",
              scale);
    log_norm_ = shape_ * std::log(scale_) - log_gamma(shape_);
  }
  double shape() const { return shape_; }
  double scale() const { return scale_; }
  /// Mean b/(a−1) for a > 1 (+∞ otherwise).
  double mean() const { return shape_ > 1.0 ? scale_ / (shape_ - 1.0) : std::numeric_limits<double>::infinity(); }
  double log_kernel(double x) const {
    if (!(x > 0.0)) return -std::numeric_limits<double>::infinity();
    return -(shape_ + 1.0) * std::log(x) - scale_ / x;
  }
  double log_pdf(double x) const { return log_norm_ + log_kernel(x); }
  template <class URBG>
  double sample(URBG& g) const {
    return 1.0 / gamma_.sample(g);
  }

 private:
  Gamma gamma_;
  double shape_, scale_, log_norm_ = 0.0;
};

}  // namespace garrt::stats
