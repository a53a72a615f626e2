#pragma once
/// @file
/// The priors of docs/design.md ("The model") that are not standard distributions: the κ prior
/// ∝ C₄(κ)^a e^{bκ} (Bangert 2010, with C₄ for quaternions), and the log conditional densities of
/// β and α with their derivatives, for adaptive rejection sampling.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/adaptive_rejection.hpp"
#include "garrt/stats/bessel.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::dpmm {

/// Supports used when sampling β and α: u = log(β − D + 1) and v = log α in [−20, 20]
/// (β − 2 and α between 2e-9 and 5e8, far beyond any value a fit reaches).
inline constexpr double kLogHyperLower = -20.0;
inline constexpr double kLogHyperUpper = 20.0;

/// κ ~ g(κ) ∝ C₄(κ)^a e^{bκ} on κ > 0, proper for a > b > 0 (its tail is e^{−(a−b)κ}).
/// The normaliser and the inverse CDF are tabulated once on a grid of log κ (8192 points,
/// trapezoidal in w = log κ, linear interpolation of the inverse CDF): prior draws are exact to
/// the table's resolution, about 1e-4 in the quantile. The grid runs from log κ = −14 to past the
/// mode and its right tail; a peak narrower than 8 grid steps (large a with b near a: the mode is
/// near κ = 1.5a/(a − b), its width in log κ about 1/√(1.5a)) gets a grid over its own 60-nat
/// range instead. The mass below κ = e^{−14} is left out: negligible but for a prior whose mode is
/// near 0 with large a (3e-4 of it at a = 1e6, b = 1).
class KappaPrior {
 public:
  /// @throws InvalidArgument unless a > b > 0 and sampleable(a, b).
  KappaPrior(double a, double b);

  /// Whether the prior's mass lies where the samplers keep κ (≤ 1e12): a − b ≥ 1e-9 max(1, a), so the
  /// mode (≈ (1.5a + 1)/(a − b)) stays below 2.5e9 and the tail below 1e11.
  static bool sampleable(double a, double b) { return a - b >= 1e-9 * std::max(1.0, a); }

  double a() const { return a_; }
  double b() const { return b_; }
  /// log g(κ), normalised.
  double log_pdf(double kappa) const;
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
/// (a blocked update of (β, W): draw β | S, then W | β, S). With the priors of docs/design.md —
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

  stats::LogDensityPoint operator()(double u) const;
};

/// log conditional of u = log(β − D + 1) given W, the means μ_j and the points, with every precision
/// S_j integrated out (each S_j | β, W, μ_j is conjugate):
///   log p(β | W, μ, y) = log p(β) + log(β − D + 1)
///     + Σ_j [ (β/2) log|βW| − ((β+n_j)/2) log|βW + A_j| + log Γ_D((β+n_j)/2) − log Γ_D(β/2) ] + const,
/// A_j = Σ_{i∈j} (y_i − μ_j)(y_i − μ_j)ᵀ. Drawing β from it and then every S_j | β is a blocked update of
/// (β, S_1..S_K) that removes the β–S coupling: with components of alike shape, β | S alone wanders
/// over decades (10²–10⁷) for thousands of iterations, dragging the log-posterior with it.
struct BetaGivenW {
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  std::vector<int> n;                ///< points per component
  std::vector<Eigen::Matrix3d> scatter;  ///< A_j
  static constexpr int kD = 3;

  double operator()(double u) const;
};

/// log conditional of v = log α given k components among n points (Rasmussen 2000, eq. 15 of the
/// DP part): prior 1/α ~ Gamma(shape ½, rate ½) — Rasmussen's G(1, 1) — times the Chinese-restaurant
/// factor α^k Γ(α)/Γ(n + α), with the Jacobian of v: α^{k−½} e^{−1/(2α)} Γ(α)/Γ(n + α).
struct AlphaConditional {
  int k = 1;
  int n = 1;
  stats::LogDensityPoint operator()(double v) const;
};

/// log of the prior of β (density in β), for the log-posterior: with x = 1/(β − D + 1) ~
/// Gamma(½, rate D/2), p(β) = p_x(x) x².
double log_beta_prior(double beta, int d = 3);

/// log of the prior of α (density in α): 1/α ~ Gamma(½, rate ½), p(α) = p_x(1/α)/α².
double log_alpha_prior(double alpha);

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
