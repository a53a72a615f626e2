#pragma once
/// @file
/// One chain of the Dirichlet-process Gaussian × vMF Gibbs sampler (docs/design.md, "The model";
/// thesis ch. 3; Rasmussen 2000; Bangert 2010; Neal 2000 algorithm 8 with the auxiliary components
/// kept between point updates as in Favaro & Teh 2013, "ReUse").
///
/// One iteration: (1) for every point, its assignment c_i given everything else, with m auxiliary
/// components drawn from the prior, and then its latent quaternion sign s_i; (2) for every
/// component, S_j | μ_j, μ_j | S_j, m_j | κ_j (exact vMF, Wood), κ_j | m_j (slice sampling on log κ
/// over all its points); (3) λ, R, then β with W integrated out (ARS on log(β − D + 1)) and W | β,
/// and α (ARS on log α).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/dpmm/state.hpp"
#include "garrt/error.hpp"
#include "garrt/stats/adaptive_rejection.hpp"
#include "garrt/stats/gaussian.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/slice.hpp"
#include "garrt/stats/special.hpp"
#include "garrt/stats/von_mises_fisher.hpp"
#include "garrt/stats/wishart.hpp"

namespace garrt::dpmm {

/// One draw of a log-concave conditional on [kLogHyperLower, kLogHyperUpper] (the β and α steps),
/// by adaptive rejection sampling from the current point x0 (clamped 1 inside the support, hull
/// started at x0 ± ½). Should the ARS fail numerically — rounding makes h fail the hull test (h
/// not numerically concave), or h or h' is not finite — it throws garrt::NumericalError, which is
/// caught (exactly that type: a bad parameter, InvalidArgument, propagates) and replaced by one
/// slice-sampling update of x0 instead; a NumericalError of the slice sampler propagates.
/// @param fell_back if not null, set to whether the slice fallback was taken.
/// @throws NumericalError when the slice fallback fails too.
template <class Conditional, class URBG>
double ars_or_slice(const Conditional& cond, double x0, URBG& g, bool* fell_back = nullptr) {
  x0 = std::clamp(x0, kLogHyperLower + 1.0, kLogHyperUpper - 1.0);
  if (fell_back) *fell_back = false;
  try {
    stats::AdaptiveRejectionOptions ao;
    ao.lower = kLogHyperLower;
    ao.upper = kLogHyperUpper;
    stats::AdaptiveRejectionSampler ars([&](double x) { return cond(x); }, {x0 - 0.5, x0 + 0.5}, ao);
    return ars.sample(g);
  } catch (const NumericalError&) {
    if (fell_back) *fell_back = true;
    stats::SliceOptions so;
    so.lower = kLogHyperLower;
    so.upper = kLogHyperUpper;
    return stats::slice_sample([&](double x) { return cond(x).value; }, x0, g, so);
  }
}

/// The Gibbs sampler of one chain. It refers to `data` and `kappa_prior`, which must outlive it.
class GibbsSampler {
 public:
  static constexpr int kD = 3;

  GibbsSampler(const FitData& data, const FitOptions& options, const KappaPrior& kappa_prior);
  /// Temporaries would dangle: refused at compile time.
  GibbsSampler(const FitData&& data, const FitOptions& options, const KappaPrior& kappa_prior) = delete;
  GibbsSampler(const FitData& data, const FitOptions& options, const KappaPrior&& kappa_prior) = delete;

  /// The default start (docs/fitting.md, `--initial-clusters 1`): every point in one component, parameters at their ML values
  /// (μ = μ_y, S = Σ_y⁻¹, m = m₀, κ = t), λ = μ_y, R = Σ_y⁻¹, W = Σ_y, β = D, α = 1.
  void initialize();

  /// Starts from `clusters` components instead of one (FitOptions::initial_clusters): seeds chosen by
  /// k-means++ (Arthur & Vassilvitskii 2007) with the chain's engine on the distance
  /// 3 |y_i − y_s|² / tr Σ_y + 100 (1 − |q_i·q_s|), every point joining its nearest seed.
  /// Single-site Gibbs moves merge surplus components far more easily than they split a component
  /// that holds two tight groups (a new component must be born from one point with parameters
  /// drawn from the prior), so starting over-segmented finds tight, separate groups — a
  /// graspability map's grasp families — that the one-component start can miss for thousands of
  /// iterations. clusters ≤ 1 is initialize() and draws nothing from g.
  template <class URBG>
  void initialize(URBG& g, int clusters) {
    initialize();
    const FitData& d = *data_;
    const std::size_t n = d.size();
    if (clusters <= 1 || n < 2) return;
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(clusters), n);
    // Positions in units of the data's mean variance per axis (not whitened: a map's positions
    // can be nearly degenerate along some axis, and whitening would blow its jitter up).
    const double inv_var = 3.0 / std::max(d.cov.trace(), 1e-300);
    auto distance = [&](std::size_t i, std::size_t j) {
      const double dq = std::fabs(d.q[i].dot(d.q[j]));
      return (d.y[i] - d.y[j]).squaredNorm() * inv_var + 100.0 * std::max(0.0, 1.0 - dq);
    };
    std::vector<std::size_t> seeds{static_cast<std::size_t>(stats::uniform_index(g, n))};
    std::vector<double> best(n);
    for (std::size_t i = 0; i < n; ++i) best[i] = distance(i, seeds[0]);
    while (seeds.size() < k) {
      double total = 0.0;
      for (double b : best) total += b * b;
      if (!(total > 0.0)) break;  // every point coincides with a seed
      double u = stats::uniform01(g) * total;
      std::size_t pick = n - 1;
      for (std::size_t i = 0; i < n; ++i) {
        u -= best[i] * best[i];
        if (u < 0.0) {
          pick = i;
          break;
        }
      }
      seeds.push_back(pick);
      for (std::size_t i = 0; i < n; ++i) best[i] = std::min(best[i], distance(i, pick));
    }
    std::vector<std::size_t> nearest(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      double b = distance(i, seeds[0]);
      for (std::size_t c = 1; c < seeds.size(); ++c) {
        const double dc = distance(i, seeds[c]);
        if (dc < b) {
          b = dc;
          nearest[i] = c;
        }
      }
    }
    state_ = ChainState{};
    state_.assign.assign(n, 0);
    state_.sign.assign(n, 1);
    for (std::size_t c = 0; c < seeds.size(); ++c) {
      ClusterParams p;
      p.mu.setZero();
      std::size_t members = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (nearest[i] == c) {
          p.mu += d.y[i];
          ++members;
        }
      }
      if (members == 0) continue;
      p.mu /= static_cast<double>(members);
      p.precision = d.cov_inv;
      p.m = d.q[seeds[c]];
      p.kappa = std::max(d.t, 1e-3);
      p.refresh();
      const std::int32_t slot = state_.open(p);
      Cluster& cl = state_.cluster(slot);
      for (std::size_t i = 0; i < n; ++i) {
        if (nearest[i] != c) continue;
        state_.assign[i] = slot;
        if (antipodal_ && p.m.dot(d.q[i]) < 0.0) state_.sign[i] = -1;
        cl.stats.add(d.y[i], signed_q(i));
      }
    }
    start_hyperparameters();
  }

  /// One full iteration.
  /// @throws NumericalError when a draw fails in floating point (a precision or scale matrix no
  ///         longer positive definite, a slice update of κ, β or α that finds no finite point).
  template <class URBG>
  void iterate(URBG& g) {
    sweep_assignments(g);
    update_components(g);
    update_hyper(g);
  }

  /// Step (1): assignments and signs, one point at a time.
  template <class URBG>
  void sweep_assignments(URBG& g) {
    begin_point_updates(g);
    const std::size_t n = data_->size();
    for (std::size_t i = 0; i < n; ++i) update_point(i, g);
  }

  /// Fresh auxiliary components from the prior and the weight α/m, before a run of update_point.
  template <class URBG>
  void begin_point_updates(URBG& g) {
    for (auto& a : aux_) a = draw_from_prior(g);
    log_alpha_m_ = std::log(state_.hyper.alpha / opt_.auxiliary);
  }

  /// Point i's assignment and sign given everything else (Neal 2000 alg. 8; the auxiliary
  /// components are those of the last begin_point_updates, replaced when used or emptied).
  template <class URBG>
  void update_point(std::size_t i, URBG& g) {
    const FitData& d = *data_;
    const int m = opt_.auxiliary;
    const bool use_pos = opt_.mode != Mode::kOrientation;
    const bool use_ori = opt_.mode != Mode::kPosition;
    const bool thesis = opt_.combine == Combine::kThesis && opt_.mode == Mode::kJoint;
    {
      const Eigen::Vector3d& y = d.y[i];
      const Eigen::Vector4d& q = d.q[i];
      std::int32_t cur = state_.assign[i];
      state_.cluster(cur).stats.remove(y, signed_q(i));
      if (state_.cluster(cur).stats.n == 0) {
        // Favaro & Teh (2013): the emptied component's parameters replace a random auxiliary one.
        aux_[stats::uniform_index(g, static_cast<std::uint64_t>(m))] = state_.cluster(cur).params;
        state_.close(cur);
      }
      const std::size_t k = state_.active.size();
      const std::size_t total = k + static_cast<std::size_t>(m);
      logw_.resize(total);
      lp_.resize(total);
      lo_.resize(total);
      for (std::size_t c = 0; c < total; ++c) {
        const ClusterParams& p = c < k ? state_.cluster(state_.active[c]).params : aux_[c - k];
        logw_[c] = c < k ? log_int_[static_cast<std::size_t>(state_.cluster(state_.active[c]).stats.n)] : log_alpha_m_;
        lp_[c] = use_pos ? p.log_lik_position(y) : 0.0;
        lo_[c] = use_ori ? p.log_lik_orientation(q, antipodal_) : 0.0;
      }
      const std::size_t choice = thesis ? choose_thesis(g, total) : choose_product(g, total);
      std::int32_t slot;
      if (choice < k) {
        slot = state_.active[choice];
      } else {
        slot = state_.open(aux_[choice - k]);
        aux_[choice - k] = draw_from_prior(g);
      }
      state_.assign[i] = slot;
      Cluster& c = state_.cluster(slot);
      if (antipodal_) state_.sign[i] = c.params.sign_given(q, stats::uniform01(g));
      c.stats.add(y, signed_q(i));
    }
  }

  /// Step (2): every component's parameters given its points.
  template <class URBG>
  void update_components(URBG& g) {
    for (std::int32_t s : state_.active) {
      Cluster& c = state_.cluster(s);
      c.params.precision = sample_precision(c.stats, c.params.mu, g);
      c.params.mu = sample_mean(c.stats, c.params.precision, g);
      c.params.m = sample_direction(c.stats, c.params.kappa, g);
      c.params.kappa = sample_kappa(c.stats, c.params.m, c.params.kappa, g);
      if (!c.params.refresh_definite()) throw NumericalError("garrt::dpmm: a sampled precision is not positive definite");
    }
  }

  /// Step (3): hyperparameters.
  template <class URBG>
  void update_hyper(URBG& g) {
    const FitData& d = *data_;
    Hyper& h = state_.hyper;
    const int k = state_.k();
    Eigen::Vector3d sum_mu = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_s = Eigen::Matrix3d::Zero();
    double sum_log_det = 0.0;
    for (std::int32_t s : state_.active) {
      const ClusterParams& p = state_.cluster(s).params;
      sum_mu += p.mu;
      sum_s += p.precision;
      sum_log_det += p.log_det_precision;
    }
    // λ | μ, R ~ N((Σ_y⁻¹ + kR)⁻¹(Σ_y⁻¹ μ_y + R Σ μ_j), (Σ_y⁻¹ + kR)⁻¹), μ_y = 0 (centred data).
    h.lambda = sample_gaussian_canonical(d.cov_inv + k * h.r, h.r * sum_mu, g);
    // R | μ, λ ~ W(D + k, [D Σ_y + Σ (μ_j − λ)(μ_j − λ)ᵀ]⁻¹).
    Eigen::Matrix3d sr = kD * d.cov;
    for (std::int32_t s : state_.active) {
      const Eigen::Vector3d e = state_.cluster(s).params.mu - h.lambda;
      sr += e * e.transpose();
    }
    h.r = stats::Wishart<3>(kD + k, inverse_spd(sr)).sample(g);
    // β | S with W integrated out (ARS on u = log(β − D + 1)), then W | S, β ~
    // W(D + kβ, [D Σ_y⁻¹ + β Σ S_j]⁻¹): together an exact draw of (β, W) | S.
    BetaConditional bc;
    bc.k = k;
    bc.sum_log_det = sum_log_det;
    bc.sum_s = sum_s;
    bc.d_cov_inv = kD * d.cov_inv;
    h.beta = kD - 1.0 + std::exp(ars_or_slice(bc, std::log(h.beta - kD + 1.0), g));
    h.w = stats::Wishart<3>(kD + k * h.beta, inverse_spd(kD * d.cov_inv + h.beta * sum_s)).sample(g);
    // α by ARS on log α.
    AlphaConditional ac;
    ac.k = k;
    ac.n = static_cast<int>(d.size());
    h.alpha = std::exp(ars_or_slice(ac, std::log(h.alpha), g));
  }

  /// The blocked (β, S_1..S_K) | W, μ update of BetaGivenW: β by one slice-sampling update on
  /// log(β − D + 1) with every S_j integrated out, then every S_j | μ_j, β, W. The split–merge
  /// chains add it to their iteration (chain.hpp); the single-site iteration does not use it.
  template <class URBG>
  void update_beta_and_precisions(URBG& g) {
    Hyper& h = state_.hyper;
    BetaGivenW bw;
    bw.w = h.w;
    for (std::int32_t s : state_.active) {
      const Cluster& c = state_.cluster(s);
      bw.n.push_back(c.stats.n);
      bw.scatter.push_back(c.stats.scatter_about(c.params.mu));
    }
    stats::SliceOptions so;
    so.width = 2.0;
    so.lower = kLogHyperLower;
    so.upper = kLogHyperUpper;
    const double u0 = std::clamp(std::log(h.beta - kD + 1.0), so.lower + 1e-9, so.upper - 1e-9);
    h.beta = kD - 1.0 + std::exp(stats::slice_sample(bw, u0, g, so));
    for (std::int32_t s : state_.active) {
      Cluster& c = state_.cluster(s);
      c.params.precision = sample_precision(c.stats, c.params.mu, g);
      if (!c.params.refresh_definite()) throw NumericalError("garrt::dpmm: a sampled precision is not positive definite");
    }
  }

  // ---- single conditional draws, public so that each can be tested on its own ----

  /// μ_j | S_j, λ, R, points ~ N((n S + R)⁻¹ (S Σy + R λ), (n S + R)⁻¹).
  template <class URBG>
  Eigen::Vector3d sample_mean(const ClusterStats& st, const Eigen::Matrix3d& precision, URBG& g) const {
    const Hyper& h = state_.hyper;
    return sample_gaussian_canonical(st.n * precision + h.r, precision * st.sum_y + h.r * h.lambda, g);
  }
  /// S_j | μ_j, β, W, points ~ W(β + n, [βW + Σ (y − μ)(y − μ)ᵀ]⁻¹).
  template <class URBG>
  Eigen::Matrix3d sample_precision(const ClusterStats& st, const Eigen::Vector3d& mu, URBG& g) const {
    const Hyper& h = state_.hyper;
    Eigen::Matrix3d m = h.beta * h.w + st.scatter_about(mu);
    // Points of a component on a line or a plane (a graspability map's grasps often are) let S_j,
    // and through Σ S_j the hyper-parameter W, run away towards singular matrices until the draws
    // fail in floating point. A floor of 1e-8 of the data's variance under m's spectrum stops the
    // feedback: it bounds a component's precision at ~1e8 / var(y) and leaves every well-posed
    // case bit-identical (the floor is never reached there).
    const double floor = 1e-8 * data_->cov.trace() / 3.0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(m, Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues()[0] >= floor)) m += floor * Eigen::Matrix3d::Identity();
    return stats::Wishart<3>(h.beta + st.n, inverse_spd(m)).sample(g);
  }
  /// m_j | κ_j, points ~ vMF(v/|v|, |v|), v = m₀ t + κ_j Σ s_i q_i (conjugate; exact draw; t is
  /// FitData::prior_t, 0 under the uniform prior).
  template <class URBG>
  Eigen::Vector4d sample_direction(const ClusterStats& st, double kappa, URBG& g) const {
    const Eigen::Vector4d v = data_->m0 * data_->prior_t + kappa * st.sum_q;
    const double len = v.norm();
    if (!(len > 0.0)) return stats::VonMisesFisher<4>(Eigen::Vector4d(1, 0, 0, 0), 0.0).sample(g);
    return stats::VonMisesFisher<4>(v, std::min(len, 1e12)).sample(g);
  }
  /// κ_j | m_j, points ∝ C₄(κ)^{a+n} exp(κ (b + mᵀΣ s_i q_i)): one slice-sampling update on log κ.
  template <class URBG>
  double sample_kappa(const ClusterStats& st, const Eigen::Vector4d& m, double kappa, URBG& g) const {
    const double a = kprior_->a() + st.n;
    const double b = kprior_->b() + m.dot(st.sum_q);
    auto logf = [a, b](double w) {
      const double k = std::exp(w);
      if (!(k > 0.0) || !std::isfinite(k)) return -std::numeric_limits<double>::infinity();
      return a * stats::log_vmf_normalizer(4, k) + b * k + w;
    };
    stats::SliceOptions so;
    so.width = 1.0;
    so.upper = std::log(1e12);
    so.lower = std::log(1e-12);
    const double w0 = std::clamp(std::log(std::max(kappa, 1e-12)), so.lower + 1e-9, so.upper - 1e-9);
    return std::exp(stats::slice_sample(logf, w0, g, so));
  }
  /// A component drawn from the prior G₀: μ ~ N(λ, R⁻¹), S ~ W(β, (βW)⁻¹), m ~ vMF(m₀, t) (uniform:
  /// t = 0), κ ~ g(κ).
  template <class URBG>
  ClusterParams draw_from_prior(URBG& g) const {
    const Hyper& h = state_.hyper;
    ClusterParams p;
    for (int attempt = 0;; ++attempt) {
      p.mu = stats::MultivariateNormal<3>::from_precision(h.lambda, h.r).sample(g);
      p.precision = stats::Wishart<3>(h.beta, inverse_spd(h.beta * h.w)).sample(g);
      p.m = stats::VonMisesFisher<4>(data_->m0, data_->prior_t).sample(g);
      p.kappa = kprior_->sample(g);
      if (p.refresh() || attempt > 10) break;
    }
    return p;
  }

  // ---- the state and its scores ----

  const ChainState& state() const { return state_; }
  ChainState& state() { return state_; }
  const FitData& data() const { return *data_; }
  const FitOptions& options() const { return opt_; }

  /// Σ_i log[N(y_i | μ_{c_i}, S⁻¹) f(q_i | m_{c_i}, κ_{c_i})] (the sign marginalised under the
  /// antipodal model), in centred coordinates (the log-likelihood is translation invariant).
  double log_likelihood() const;

  /// log p(data, c, θ, hyper) up to a constant that does not depend on the state: the likelihood,
  /// the component priors (normalised, so states with different K compare), the hyperpriors and the
  /// Chinese-restaurant probability of the partition.
  double log_posterior() const { return log_posterior(log_likelihood()); }

  /// log_posterior() given the value of log_likelihood() for the current state.
  double log_posterior(double log_lik) const;

  /// log G₀(θ): the prior density of one component's parameters under the current hyperparameters
  /// (the terms log_posterior() adds per component).
  double log_prior_component(const ClusterParams& p) const;

  /// Number of components a density of this state keeps (kept_components, summary.hpp).
  int k_above(std::optional<double> min_weight) const;

 private:
  /// The hyperparameters' start: λ = 0, R = Σ_y⁻¹, W = Σ_y, β = D, α = 1.
  void start_hyperparameters();
  Eigen::Vector4d signed_q(std::size_t i) const {
    return state_.sign[i] > 0 ? data_->q[i] : Eigen::Vector4d(-data_->q[i]);
  }

  /// dpmm::inverse_spd (state.hpp).
  static Eigen::Matrix3d inverse_spd(const Eigen::Matrix3d& a);

  /// x ~ N(P⁻¹ b, P⁻¹) from the canonical form (precision P, shift b).
  template <class URBG>
  static Eigen::Vector3d sample_gaussian_canonical(const Eigen::Matrix3d& precision, const Eigen::Vector3d& shift,
                                                   URBG& g) {
    Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (precision + precision.transpose()));
    if (llt.info() != Eigen::Success) throw NumericalError("garrt::dpmm: a posterior precision is not positive definite");
    const Eigen::Vector3d mean = llt.solve(shift);
    Eigen::Vector3d z;
    stats::standard_normals(g, z, 3);
    // P = L Lᵀ: x = mean + L⁻ᵀ z has covariance P⁻¹.
    return mean + Eigen::Matrix3d(llt.matrixU()).triangularView<Eigen::Upper>().solve(z);
  }


  template <class URBG>
  std::size_t choose_product(URBG& g, std::size_t total) {
    double mx = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < total; ++c) {
      logw_[c] += lp_[c] + lo_[c];
      mx = std::max(mx, logw_[c]);
    }
    double sum = 0.0;
    for (std::size_t c = 0; c < total; ++c) {
      const double d = logw_[c] - mx;
      logw_[c] = d < -745.0 ? 0.0 : std::exp(d);
      sum += logw_[c];
    }
    return pick(g, total, sum);
  }

  /// Thesis §3.2: P_pos(j) ∝ w_j N_j and P_ori(j) ∝ w_j f_j each normalised, then ½ P_pos + ½ P_ori.
  template <class URBG>
  std::size_t choose_thesis(URBG& g, std::size_t total) {
    double mp = -std::numeric_limits<double>::infinity(), mo = mp;
    for (std::size_t c = 0; c < total; ++c) {
      lp_[c] += logw_[c];
      lo_[c] += logw_[c];
      mp = std::max(mp, lp_[c]);
      mo = std::max(mo, lo_[c]);
    }
    double sp = 0.0, so = 0.0;
    for (std::size_t c = 0; c < total; ++c) {
      lp_[c] = std::exp(lp_[c] - mp);
      lo_[c] = std::exp(lo_[c] - mo);
      sp += lp_[c];
      so += lo_[c];
    }
    for (std::size_t c = 0; c < total; ++c) logw_[c] = 0.5 * lp_[c] / sp + 0.5 * lo_[c] / so;
    return pick(g, total, 1.0);
  }

  template <class URBG>
  std::size_t pick(URBG& g, std::size_t total, double sum) {
    double u = stats::uniform01(g) * sum;
    for (std::size_t c = 0; c < total; ++c) {
      u -= logw_[c];
      if (u < 0.0) return c;
    }
    return total - 1;
  }

  const FitData* data_;
  FitOptions opt_;
  const KappaPrior* kprior_;
  bool antipodal_;
  ChainState state_;
  std::vector<ClusterParams> aux_;
  std::vector<double> log_int_;
  std::vector<double> logw_, lp_, lo_;
  double log_alpha_m_ = 0.0;  ///< log(α/m), set by begin_point_updates
};

}  // namespace garrt::dpmm
