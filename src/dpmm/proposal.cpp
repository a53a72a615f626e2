// The split–merge proposal densities and the launch (proposal.hpp).

#include "garrt/dpmm/proposal.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "garrt/stats/bessel.hpp"
#include "garrt/stats/gamma.hpp"
#include "garrt/stats/gaussian.hpp"
#include "garrt/stats/special.hpp"
#include "garrt/stats/von_mises_fisher.hpp"
#include "garrt/stats/wishart.hpp"

namespace garrt::dpmm {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kKappaLow = 1e-12, kKappaHigh = 1e12;  // the range sample_kappa keeps κ in
constexpr double kTailDof = 4.0;                         // Student-t degrees of freedom of log κ

double log_c4(double k) { return stats::log_vmf_normalizer(4, k); }

/// Banerjee et al. (2005)'s approximation of the ML κ on S³ for mean resultant length r̄ (the
/// launch and the start of the Newton search need no more; both are deterministic).
double approx_kappa(double rbar) {
  const double r = std::clamp(rbar, 0.0, 1.0 - 1e-12);
  return r * (4.0 - r * r) / ((1.0 - r) * (1.0 + r));
}

/// log of the Student-t density with kTailDof degrees of freedom, location 0, scale 1.
double log_student(double z) {
  const double v = kTailDof;
  return stats::log_gamma(0.5 * (v + 1.0)) - stats::log_gamma(0.5 * v) - 0.5 * std::log(v * M_PI) -
         0.5 * (v + 1.0) * std::log1p(z * z / v);
}

/// h'(ℓ) of kappa_log_marginal.
double kappa_log_marginal_slope(double ell, int n, const Eigen::Vector4d& r, const Eigen::Vector4d& m0t, double a,
                                double b) {
  const double k = std::exp(ell);
  const Eigen::Vector4d v = m0t + k * r;
  const double len = v.norm();
  const double pull = len > 0.0 ? stats::mean_resultant_length(4, len) * v.dot(r) / len : 0.0;
  return k * (-(a + n) * stats::mean_resultant_length(4, k) + b + pull) + 1.0;
}

/// Mean direction and concentration of one side of the launch, shrunk towards the pooled values
/// with `prior` pseudo-points so that a side of one or two points stays moderate.
void fit_orientation(const FitData& d, const std::vector<std::uint32_t>& idx, const std::vector<int>& side, int s,
                     const SetStats& st, double pooled_rbar, double prior, bool antipodal, ClusterParams& p) {
  p.m = principal_direction(st, antipodal);
  double r = 0.0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    if (side[k] != s) continue;
    const double c = p.m.dot(d.q[idx[k]]);
    r += antipodal ? std::fabs(c) : c;
  }
  const double rbar = std::clamp((std::max(r, 0.0) + prior * pooled_rbar) / (st.n + prior), 0.0, 1.0 - 1e-12);
  p.kappa = std::clamp(approx_kappa(rbar), 1e-2, 1e4);
}

}  // namespace

// ---- SetStats ----

void SetStats::add(const Eigen::Vector3d& y, const Eigen::Vector4d& q) {
  ++n;
  sum_y += y;
  sum_yy.noalias() += y * y.transpose();
  for (int c = 0; c < 4; ++c)  // the lower triangle only (principal_direction reads no more)
    for (int r = c; r < 4; ++r) sum_qq(r, c) += q[r] * q[c];
  sum_q += q;
}

void SetStats::add(const SetStats& o) {
  n += o.n;
  sum_y += o.sum_y;
  sum_yy += o.sum_yy;
  sum_qq += o.sum_qq;
  sum_q += o.sum_q;
}

Eigen::Matrix3d SetStats::scatter() const {
  if (n == 0) return Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d s = sum_yy - sum_y * sum_y.transpose() / static_cast<double>(n);
  return 0.5 * (s + s.transpose());
}

Eigen::Vector4d principal_direction(const SetStats& s, bool antipodal) {
  Eigen::Vector4d e(1, 0, 0, 0);
  if (!antipodal) {
    const double len = s.sum_q.norm();
    return len > 0.0 ? Eigen::Vector4d(s.sum_q / len) : e;
  }
  if (s.n == 0) return e;
  Eigen::Matrix4d t = s.sum_qq.triangularView<Eigen::Lower>();
  t.triangularView<Eigen::StrictlyUpper>() = t.transpose().triangularView<Eigen::StrictlyUpper>();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(t);
  e = es.eigenvectors().col(3);
  Eigen::Index big = 0;
  e.cwiseAbs().maxCoeff(&big);
  return e[big] < 0.0 ? Eigen::Vector4d(-e) : e;
}

// ---- the κ proposal ----

double kappa_log_marginal(double ell, int n, const Eigen::Vector4d& r, const Eigen::Vector4d& m0t, double a,
                          double b) {
  const double k = std::exp(ell);
  return (a + n) * log_c4(k) + b * k - log_c4((m0t + k * r).norm()) + ell;
}

void kappa_laplace(int n, const Eigen::Vector4d& r, const Eigen::Vector4d& m0t, double a, double b, double& ell,
                   double& sigma) {
  const double lo = std::log(1e-6), hi = std::log(1e9), delta = 1e-5;
  // Start at the mode of h's large-κ form, (1.5(a + n) − 0.5) log κ − κ (a + n − b − |r|) (log C₄(κ) ≈
  // 1.5 log κ − κ), which is where h peaks unless the points are diffuse; else at the ML κ.
  const double rbar = std::clamp(r.norm() / std::max(n, 1), 0.0, 1.0 - 1e-12);
  const double rate = a + n - b - r.norm();
  const double start = rate > 0.0 ? (1.5 * (a + n) - 0.5) / rate : approx_kappa(rbar);
  ell = std::clamp(std::log(std::max(start, 1e-6)), lo, hi);
  auto curvature = [&](double x) {
    return (kappa_log_marginal_slope(x + delta, n, r, m0t, a, b) - kappa_log_marginal_slope(x - delta, n, r, m0t, a, b)) /
           (2.0 * delta);
  };
  for (int it = 0; it < 60; ++it) {
    const double g = kappa_log_marginal_slope(ell, n, r, m0t, a, b);
    const double c = curvature(ell);
    double step = c < 0.0 ? -g / c : (g > 0.0 ? 1.0 : -1.0);
    step = std::clamp(step, -2.0, 2.0);
    const double next = std::clamp(ell + step, lo, hi);
    const bool done = std::fabs(next - ell) < 1e-7;  // far below the proposal's scale
    ell = next;
    if (done) break;
  }
  const double c = curvature(ell);
  sigma = c < 0.0 ? std::clamp(1.0 / std::sqrt(-c), 1e-6, 3.0) : 1.0;
}

// ---- ComponentProposal ----

ComponentProposal::ComponentProposal(const SetStats& s, const Eigen::Vector4d& resultant, const Hyper& h,
                                     const FitData& d, const KappaPrior& kprior, bool antipodal)
    : n_(s.n), sum_y_(s.sum_y), lambda_(h.lambda), r_(h.r), dof_(h.beta + s.n), m0t_(d.m0 * d.prior_t),
      resultant_(resultant), antipodal_(antipodal) {
  Eigen::Matrix3d m = h.beta * h.w + s.scatter();
  // The same floor as GibbsSampler::sample_precision, for points on a line or a plane.
  const double floor = 1e-8 * d.cov.trace() / 3.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues()[0] >= floor)) m += floor * Eigen::Matrix3d::Identity();
  wishart_scale_ = inverse_spd(m);
  kappa_laplace(n_, resultant_, m0t_, kprior.a(), kprior.b(), ell_, sigma_);
}

bool ComponentProposal::sample(stats::Engine& g, ClusterParams& out) const {
  out.precision = stats::Wishart<3>(dof_, wishart_scale_).sample(g);
  const Eigen::Matrix3d p = mean_precision(out.precision);
  Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (p + p.transpose()));
  if (llt.info() != Eigen::Success) return false;
  Eigen::Vector3d z;
  stats::standard_normals(g, z, 3);
  out.mu = llt.solve(mean_shift(out.precision)) +
           Eigen::Matrix3d(llt.matrixU()).triangularView<Eigen::Upper>().solve(z);
  const double chi2 = stats::Gamma(0.5 * kTailDof, 2.0).sample(g);
  const double t = stats::standard_normal(g) / std::sqrt(chi2 / kTailDof);
  out.kappa = std::exp(ell_ + sigma_ * t);
  if (!(out.kappa >= kKappaLow && out.kappa <= kKappaHigh)) return false;
  const double sign = (antipodal_ && stats::uniform01(g) < 0.5) ? -1.0 : 1.0;
  const Eigen::Vector4d v = m0t_ + sign * out.kappa * resultant_;
  const double len = v.norm();
  if (!(len <= kKappaHigh)) return false;
  out.m = len > 0.0 ? stats::VonMisesFisher<4>(v, len).sample(g)
                    : stats::VonMisesFisher<4>(Eigen::Vector4d(1, 0, 0, 0), 0.0).sample(g);
  return out.refresh();
}

double ComponentProposal::log_density(const ClusterParams& p) const {
  if (!(p.kappa >= kKappaLow && p.kappa <= kKappaHigh)) return kNegInf;
  const Eigen::Vector4d vp = m0t_ + p.kappa * resultant_, vm = m0t_ - p.kappa * resultant_;
  if (!(vp.norm() <= kKappaHigh) || !(vm.norm() <= kKappaHigh)) return kNegInf;
  double lq = stats::Wishart<3>(dof_, wishart_scale_).log_pdf(p.precision);
  const Eigen::Matrix3d prec = mean_precision(p.precision);
  Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (prec + prec.transpose()));
  if (llt.info() != Eigen::Success) return kNegInf;
  const Eigen::Vector3d e = Eigen::Matrix3d(llt.matrixU()) * (p.mu - llt.solve(mean_shift(p.precision)));
  const Eigen::Matrix3d u = llt.matrixU();
  lq += -1.5 * stats::kLog2Pi + u.diagonal().array().log().sum() - 0.5 * e.squaredNorm();
  const double ell = std::log(p.kappa);
  lq += log_student((ell - ell_) / sigma_) - std::log(sigma_) - ell;
  const double lp = log_c4(vp.norm()) + vp.dot(p.m);
  lq += antipodal_ ? stats::log_add_exp(lp, log_c4(vm.norm()) + vm.dot(p.m)) - stats::kLog2 : lp;
  return lq;
}

// ---- the launch ----

double Launch::log_odds(const Eigen::Vector3d& y, const Eigen::Vector4d& q) const {
  return (log_weight[0] + side[0].log_lik_position(y) + side[0].log_lik_orientation(q, antipodal)) -
         (log_weight[1] + side[1].log_lik_position(y) + side[1].log_lik_orientation(q, antipodal));
}

double allocation_probability(double d, double& la, double& lb) {
  // P(side 0) = σ(d), the log odds d clamped to ±log((1 − kMin)/kMin): one exp and one log1p.
  const double bound = std::log((1.0 - Launch::kMin) / Launch::kMin);
  d = std::clamp(d, -bound, bound);
  const double e = std::exp(-std::fabs(d));  // e^{−|d|}
  const double l = -std::log1p(e);            // log σ(|d|)
  if (d >= 0.0) {
    la = l;
    lb = l - d;
    return 1.0 / (1.0 + e);
  }
  lb = l;
  la = l + d;
  return e / (1.0 + e);
}

double Launch::allocation(const Eigen::Vector3d& y, const Eigen::Vector4d& q, double& la, double& lb) const {
  return allocation_probability(log_odds(y, q), la, lb);
}

Launch fit_launch(const FitData& d, const std::vector<std::uint32_t>& idx, bool antipodal) {
  constexpr double kPrior = 4.0;  // pseudo-points shrinking each side towards the pooled shape
  Launch l;
  l.antipodal = antipodal;
  SetStats pooled;
  for (std::uint32_t k : idx) pooled.add(d.y[k], d.q[k]);
  const double jitter = 1e-6 * std::max(d.cov.trace() / 3.0, 1e-300);
  const Eigen::Matrix3d shape0 = pooled.scatter() / (4.0 * pooled.n) + jitter * Eigen::Matrix3d::Identity();
  const Eigen::Vector4d e = principal_direction(pooled, antipodal);
  double r = 0.0;
  for (std::uint32_t k : idx) r += antipodal ? std::fabs(e.dot(d.q[k])) : e.dot(d.q[k]);
  const double pooled_rbar = std::clamp(r / pooled.n, 0.0, 1.0 - 1e-12);
  for (int s = 0; s < 2; ++s) {
    l.side[s].mu = d.y[idx[s]];
    l.side[s].precision = inverse_spd(shape0);
    l.side[s].m = d.q[idx[s]];
    l.side[s].kappa = std::clamp(approx_kappa(pooled_rbar), 1e-2, 1e4);
    l.side[s].refresh();
  }
  std::vector<int> side(idx.size(), -1);
  for (int sweep = 0; sweep < Launch::kLaunchSweeps; ++sweep) {
    bool changed = false;
    SetStats st[2];
    for (std::size_t k = 0; k < idx.size(); ++k) {
      int s = static_cast<int>(k);
      if (k >= 2) s = l.log_odds(d.y[idx[k]], d.q[idx[k]]) >= 0.0 ? 0 : 1;
      changed = changed || s != side[k];
      side[k] = s;
      st[s].add(d.y[idx[k]], d.q[idx[k]]);
    }
    for (int s = 0; s < 2; ++s) {
      ClusterParams& p = l.side[s];
      p.mu = st[s].sum_y / st[s].n;
      p.precision = inverse_spd((st[s].scatter() + kPrior * shape0) / (st[s].n + kPrior));
      fit_orientation(d, idx, side, s, st[s], pooled_rbar, kPrior, antipodal, p);
      p.refresh();
      l.log_weight[s] = std::log(static_cast<double>(st[s].n));
    }
    if (!changed) break;
  }
  return l;
}

}  // namespace garrt::dpmm
