#pragma once
/// @file
/// The priors of DESIGN.md "The model" that are not standard distributions: the κ prior
/// ∝ C₄(κ)^a e^{bκ} (Bangert 2010, with C₄ for quaternions), and the log conditional densities of
/// β and α with their derivatives, for adaptive rejection sampling.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <boost/math/special_functions/digamma.hpp>
#include <cmath>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/adaptive_rejection.hpp"
#include "garrt/stats/bessel.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::dpmm {

namespace detail {
/// ψ(x) in double precision (Boost promotes to long double by default, which is slower here).
inline double digamma(double x) {
  using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  return boost::math::digamma(x, Policy());
}
}  // namespace detail

/// Supports used when sampling β and α: u = log(β − D + 1) and v = log α in [−20, 20]
/// (β − 2 and α between 2e-9 and 5e8, far beyond any value a fit reaches).
inline constexpr double kLogHyperLower = -20.0;
inline constexpr double kLogHyperUpper = 20.0;

/// κ ~ g(κ) ∝ C₄(κ)^a e^{bκ} on κ > 0, proper for a > b > 0 (its tail is e^{−(a−b)κ}).
/// The normaliser and the inverse CDF are tabulated once on a grid of log κ (8192 points,
/// trapezoidal in w = log κ, linear interpolation of the inverse CDF): prior draws are exact to
/// the table's resolution, about 1e-4 in the quantile.
class KappaPrior {
 public:
  /// @throws InvalidArgument unless a > b > 0.
  KappaPrior(double a, double b) : a_(a), b_(b) {
    check_arg(a > b && b > 0.0, "garrt::dpmm::KappaPrior", "need a > b > 0, got a = ", a, ", b = ", b);
    // Support: the density in w is g(e^w) e^w; go right until the tail is e^{-60} below its peak.
    const double lo = -14.0;
    double hi = 2.0;
    const auto logw = [&](double w) { return a_ * stats::log_vmf_normalizer(4, std::exp(w)) + b_ * std::exp(w) + w; };
    double peak = -std::numeric_limits<double>::infinity();
    for (double w = lo; w < 40.0; w += 0.05) peak = std::max(peak, logw(w));
    while (logw(hi) > peak - 60.0 || hi < std::log(10.0 / (a_ - b_))) hi += 0.25;
    constexpr int kN = 8192;
    w_.resize(kN);
    cdf_.resize(kN);
    std::vector<double> f(kN);
    for (int i = 0; i < kN; ++i) {
      w_[i] = lo + (hi - lo) * i / (kN - 1);
      f[i] = std::exp(logw(w_[i]) - peak);
    }
    cdf_[0] = 0.0;
    for (int i = 1; i < kN; ++i) cdf_[i] = cdf_[i - 1] + 0.5 * (f[i] + f[i - 1]) * (w_[i] - w_[i - 1]);
    log_norm_ = -(peak + std::log(cdf_.back()));
    for (double& c : cdf_) c /= cdf_.back();
  }

  double a() const { return a_; }
  double b() const { return b_; }
  /// log g(κ), normalised.
  double log_pdf(double kappa) const {
    if (!(kappa > 0.0)) return -std::numeric_limits<double>::infinity();
    return log_norm_ + a_ * stats::log_vmf_normalizer(4, kappa) + b_ * kappa;
  }
  /// A draw by inverse CDF.
  template <class URBG>
  double sample(URBG& g) const {
    const double u = stats::uniform01(g);
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    const std::size_t i = std::clamp<std::size_t>(it - cdf_.begin(), 1, cdf_.size() - 1);
    const double t = (u - cdf_[i - 1]) / std::max(cdf_[i] - cdf_[i - 1], 1e-300);
    return std::exp(w_[i - 1] + t * (w_[i] - w_[i - 1]));
  }

 private:
  double a_, b_;
  double log_norm_ = 0.0;
  std::vector<double> w_, cdf_;
};

/// log conditional of u = log(β − D + 1) given the precisions S_1..S_k with W integrated out
/// (a blocked update of (β, W): draw β | S, then W | β, S). With the priors of DESIGN.md —
/// S_j ~ W(β, (βW)⁻¹), W ~ W(D, Σ_y/D), 1/(β − D + 1) ~ Gamma(½, rate D/2) (Rasmussen's G(1, 1/D)) —
///   log p(S | β) = (β/2) Σ log|S_j| + (kβD/2) log β − k log Γ_D(β/2) + log Γ_D((kβ+D)/2)
///                  − ((kβ+D)/2) log|D Σ_y⁻¹ + β Σ S_j| + const,
/// from the Wishart normalising integral over W. Integrating W out removes the strong posterior
/// coupling of β and W that makes the plain β | W, S step mix slowly.
struct BetaConditional {
  int k = 1;                                            ///< number of components
  double sum_log_det = 0;                               ///< Σ_j log |S_j|
  Eigen::Matrix3d sum_s = Eigen::Matrix3d::Zero();      ///< Σ_j S_j
  Eigen::Matrix3d d_cov_inv = Eigen::Matrix3d::Identity();  ///< D Σ_y⁻¹
  static constexpr int kD = 3;

  stats::LogDensityPoint operator()(double u) const {
    const double e = std::exp(u);
    const double beta = kD - 1.0 + e;
    const double nu = k * beta + kD;
    double lg = 0.0, dg = 0.0, lg2 = 0.0, dg2 = 0.0;
    for (int i = 0; i < kD; ++i) {
      lg += stats::log_gamma(0.5 * (beta - i));
      dg += detail::digamma(0.5 * (beta - i));
      lg2 += stats::log_gamma(0.5 * (nu - i));
      dg2 += detail::digamma(0.5 * (nu - i));
    }
    const Eigen::Matrix3d a = d_cov_inv + beta * sum_s;
    Eigen::LLT<Eigen::Matrix3d> llt(a);
    const double log_det_a = 2.0 * Eigen::Matrix3d(llt.matrixL()).diagonal().array().log().sum();
    const double tr = llt.solve(sum_s).trace();  // tr(A⁻¹ Σ S_j) = d log|A| / dβ
    const double lik = 0.5 * beta * sum_log_det + 0.5 * k * beta * kD * std::log(beta) - k * lg + lg2 -
                       0.5 * nu * log_det_a;
    const double dlik = 0.5 * sum_log_det + 0.5 * k * kD * (std::log(beta) + 1.0) - 0.5 * k * dg + 0.5 * k * dg2 -
                        0.5 * k * log_det_a - 0.5 * nu * tr;
    // Prior in u: x = e^{−u} ~ Gamma(½, rate D/2) → density ∝ e^{−u/2 − (D/2) e^{−u}} (Jacobian included).
    const double prior = -0.5 * u - 0.5 * kD / e;
    const double dprior = -0.5 + 0.5 * kD / e;
    return {lik + prior, dlik * e + dprior};
  }
};

/// log conditional of v = log α given k components among n points (Rasmussen 2000, eq. 15 of the
/// DP part): prior 1/α ~ Gamma(shape ½, rate ½) — Rasmussen's G(1, 1) — times the Chinese-restaurant
/// factor α^k Γ(α)/Γ(n + α), with the Jacobian of v: α^{k−½} e^{−1/(2α)} Γ(α)/Γ(n + α).
struct AlphaConditional {
  int k = 1;
  int n = 1;
  stats::LogDensityPoint operator()(double v) const {
    const double alpha = std::exp(v);
    const double value = (k - 0.5) * v - 0.5 / alpha + stats::log_gamma(alpha) - stats::log_gamma(n + alpha);
    const double slope = (k - 0.5) + 0.5 / alpha +
                         alpha * (detail::digamma(alpha) - detail::digamma(n + alpha));
    return {value, slope};
  }
};

/// log of the prior of β (density in β), for the log-posterior: with x = 1/(β − D + 1) ~
/// Gamma(½, rate D/2), p(β) = p_x(x) x².
inline double log_beta_prior(double beta, int d = 3) {
  const double x = 1.0 / (beta - d + 1.0);
  return 0.5 * std::log(0.5 * d) - stats::log_gamma(0.5) - 0.5 * std::log(x) - 0.5 * d * x + 2.0 * std::log(x);
}

/// log of the prior of α (density in α): 1/α ~ Gamma(½, rate ½), p(α) = p_x(1/α)/α².
inline double log_alpha_prior(double alpha) {
  const double x = 1.0 / alpha;
  return 0.5 * std::log(0.5) - stats::log_gamma(0.5) - 0.5 * std::log(x) - 0.5 * x + 2.0 * std::log(x);
}

/// log of the Chinese-restaurant probability of a partition with sizes n_j:
/// α^k Γ(α) Π Γ(n_j) / Γ(n + α).
template <class Sizes>
double log_crp(double alpha, const Sizes& sizes, int n) {
  double s = stats::log_gamma(alpha) - stats::log_gamma(n + alpha);
  int k = 0;
  for (auto nj : sizes) {
    if (nj <= 0) continue;
    ++k;
    s += stats::log_gamma(static_cast<double>(nj));
  }
  return s + k * std::log(alpha);
}

}  // namespace garrt::dpmm
