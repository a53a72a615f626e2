#include "garrt/dpmm/priors.hpp"

#include <cmath>

#include "garrt/dpmm/state.hpp"
#include "garrt/stats/wishart.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <boost/math/special_functions/digamma.hpp>
#include <limits>
#include <utility>

namespace garrt::dpmm {

namespace {
/// ψ(x) in double precision (Boost promotes to long double by default, which is slower here).
double digamma(double x) {
  using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  return boost::math::digamma(x, Policy());
}
}  // namespace

namespace {

/// The largest logw on the coarse grid lo, lo + 0.05, … below 40: {value, place}.
template <class F>
std::pair<double, double> coarse_peak(const F& logw, double lo) {
  double peak = -std::numeric_limits<double>::infinity(), w_peak = lo;
  for (double w = lo; w < 40.0; w += 0.05) {
    const double v = logw(w);
    if (v > peak) peak = v, w_peak = w;
  }
  return {peak, w_peak};
}

/// The mode of a unimodal logw in [l, r], by 80 steps of golden section.
template <class F>
double golden_mode(const F& logw, double l, double r) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 80; ++i) {
    const double x1 = r - phi * (r - l), x2 = l + phi * (r - l);
    if (logw(x1) < logw(x2)) {
      l = x1;
    } else {
      r = x2;
    }
  }
  return 0.5 * (l + r);
}

/// A peak narrower than 8 steps of the grid of `grid_points` over [lo, hi] (width ≈ 1/√(1.5a) for large a) would be integrated
/// and inverted by a handful of points: the grid [lo, hi] becomes the peak's own 60-nat range
/// (and `peak` its top). The mode is found near the coarse grid's w_peak, its width from the curvature.
template <class F>
void narrow_to_a_sharp_peak(const F& logw, double w_peak, int grid_points, double& lo, double& hi, double& peak) {
  const double mode = golden_mode(logw, w_peak - 0.05, w_peak + 0.05), top = logw(mode), d = 1e-3;
  const double sigma = 1.0 / std::sqrt(-(logw(mode + d) - 2.0 * top + logw(mode - d)) / (d * d));
  if (!(std::isfinite(sigma) && sigma > 0.0 && sigma < 8.0 * (hi - lo) / (grid_points - 1))) return;
  double left = mode, right = mode;
  while (left > lo && logw(left) > top - 60.0) left -= 0.25 * sigma;
  while (logw(right) > top - 60.0) right += 0.25 * sigma;
  lo = std::max(lo, left);
  hi = right;
  peak = std::max(peak, top);
}

}  // namespace

KappaPrior::KappaPrior(double a, double b) : a_(a), b_(b) {
  check_arg(a > b && b > 0.0, "garrt::dpmm::KappaPrior", "need a > b > 0, got a = ", a, ", b = ", b);
  check_arg(sampleable(a, b), "garrt::dpmm::KappaPrior", "need a - b >= 1e-9 max(1, a), got a = ", a, ", b = ", b);
  // Support: the density in w is g(e^w) e^w; go right until the tail is e^{-60} below its peak.
  double lo = -14.0;
  double hi = 2.0;
  const auto logw = [&](double w) { return a_ * stats::log_vmf_normalizer(4, std::exp(w)) + b_ * std::exp(w) + w; };
  auto [peak, w_peak] = coarse_peak(logw, lo);
  // Past the peak first: a peak right of w = 2 whose left side is more than 60 below it (a = 1e4,
  // b = 9e3: κ ≈ 15) stopped the grid before the mode, with every point 0 (a NaN normaliser).
  while (logw(hi) > peak - 60.0 || hi < std::log(10.0 / (a_ - b_)) || hi <= w_peak) hi += 0.25;
  constexpr int kN = 8192;
  narrow_to_a_sharp_peak(logw, w_peak, kN, lo, hi, peak);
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

double KappaPrior::log_pdf(double kappa) const {
  if (!(kappa > 0.0)) return -std::numeric_limits<double>::infinity();
  return log_norm_ + a_ * stats::log_vmf_normalizer(4, kappa) + b_ * kappa;
}

stats::LogDensityPoint BetaConditional::operator()(double u) const {
  const double e = std::exp(u);
  const double beta = kD - 1.0 + e;
  const double nu = k * beta + kD;
  double lg = 0.0, dg = 0.0, lg2 = 0.0, dg2 = 0.0;
  for (int i = 0; i < kD; ++i) {
    lg += stats::log_gamma(0.5 * (beta - i));
    dg += digamma(0.5 * (beta - i));
    lg2 += stats::log_gamma(0.5 * (nu - i));
    dg2 += digamma(0.5 * (nu - i));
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

stats::LogDensityPoint AlphaConditional::operator()(double v) const {
  const double alpha = std::exp(v);
  const double value = (k - 0.5) * v - 0.5 / alpha + stats::log_gamma(alpha) - stats::log_gamma(n + alpha);
  const double slope = (k - 0.5) + 0.5 / alpha +
                       alpha * (digamma(alpha) - digamma(n + alpha));
  return {value, slope};
}

double log_beta_prior(double beta, int d) {
  const double x = 1.0 / (beta - d + 1.0);
  return 0.5 * std::log(0.5 * d) - stats::log_gamma(0.5) - 0.5 * std::log(x) - 0.5 * d * x + 2.0 * std::log(x);
}

double log_alpha_prior(double alpha) {
  const double x = 1.0 / alpha;
  return 0.5 * std::log(0.5) - stats::log_gamma(0.5) - 0.5 * std::log(x) - 0.5 * x + 2.0 * std::log(x);
}

double BetaGivenW::operator()(double u) const {
  const double beta = kD - 1.0 + std::exp(u);
  if (!std::isfinite(beta)) return -std::numeric_limits<double>::infinity();
  // log |W| by Cholesky, as stats::Wishart does: W drawn from a nearly singular scale (components on
  // a line or a plane, a couple of poses) is SPD, but its 3 × 3 determinant by cofactors can be off
  // by nats there, or come out ≤ 0.
  const double log_det_w = log_det_spd(w);
  if (!std::isfinite(log_det_w)) return -std::numeric_limits<double>::infinity();
  const double log_det_bw = kD * std::log(beta) + log_det_w;
  double s = log_beta_prior(beta) + u;
  const double lg_half = stats::log_multivariate_gamma(kD, 0.5 * beta);
  for (std::size_t j = 0; j < n.size(); ++j) {
    const double log_det = log_det_spd(beta * w + scatter[j]);
    if (!std::isfinite(log_det)) return -std::numeric_limits<double>::infinity();
    s += 0.5 * beta * log_det_bw - 0.5 * (beta + n[j]) * log_det +
         stats::log_multivariate_gamma(kD, 0.5 * (beta + n[j])) - lg_half;
  }
  return s;
}

}  // namespace garrt::dpmm
