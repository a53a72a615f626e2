// One chain under the chosen moves (chain.hpp): construction, the iteration, the restricted sweep.
// The split–merge move is in split_merge.cpp.

#include "garrt/dpmm/chain.hpp"

#include <cmath>
#include <limits>

#include "garrt/stats/gamma.hpp"
#include "garrt/stats/special.hpp"
#include "shards.hpp"

namespace garrt::dpmm {

Chain::Chain(const FitData& data, const FitOptions& options, const KappaPrior& kappa_prior, std::uint64_t chain)
    : gibbs_(data, options, kappa_prior), data_(&data), kprior_(&kappa_prior), moves_(options.moves_or_default()),
      antipodal_(options.orientation_model == density::OrientationModel::kAntipodalVmf),
      singletons_(options.singletons == Singletons::kOn && moves_ != Moves::kGibbs) {
  if (moves_ == Moves::kGibbs) return;
  if (options.broad_peels) set_broad_peels(kBroadKappa, kBroadMinPoints);
  inv_scale_ = 3.0 / std::max(data.cov.trace(), 1e-300);
  log_reference_const_ = 0.5 * std::log(std::max(data.cov_inv.determinant(), 1e-300)) - 1.5 * std::log(2.0 * M_PI) -
                         std::log(2.0 * M_PI * M_PI);
  const std::size_t shards = std::max<std::size_t>(1, (data.size() + kShardSize - 1) / kShardSize);
  shard_rng_.reserve(shards);
  for (std::size_t s = 0; s < shards; ++s) shard_rng_.push_back(stats::make_engine(options.seed, shard_stream(chain, s)));
  side_.assign(data.size(), 0);
  members_.resize(shards);
}

std::size_t Chain::shard_end(std::size_t s) const { return std::min(data_->size(), (s + 1) * kShardSize); }

void Chain::initialize(stats::Engine& g, int clusters) {
  gibbs_.initialize(g, clusters);
  log_lik_current_ = false;
}

void Chain::iterate(stats::Engine& g) {
  if (moves_ == Moves::kGibbs) {
    gibbs_.iterate(g);
    return;
  }
  gibbs_.update_components(g);
  gibbs_.update_beta_and_precisions(g);
  log_lik_current_ = false;
  // The expected number of moves per iteration is min(kMaxMoves, kMoveScale / √n): a move touches
  // every point of one or two components, so with few components it costs about a sweep, and once
  // they are found almost every move is rejected; on small data a posterior unsure of K needs many.
  // The count does not depend on the state.
  // Below n = kMoveWork / kMaxMoves = 400 a move is so cheap that the count grows to kMoveWork / n
  // (at most kMaxSmallMoves): a group of ~100 poses whose posterior is unsure between two and three
  // components switches only through rare accepted moves (~0.3 % of them: docs/benchmarks.md, the
  // stroke control group), and a move on 100 points costs ~0.03 ms. The count still does not
  // depend on the state.
  const double n = static_cast<double>(std::max<std::size_t>(data_->size(), 1));
  const double moves = std::max(std::min(kMaxMoves, kMoveScale / std::sqrt(n)), std::min(kMaxSmallMoves, kMoveWork / n));
  const int whole = static_cast<int>(moves);
  const int count = whole + (stats::uniform01(g) < moves - whole ? 1 : 0);
  for (int m = 0; m < count; ++m) {
    split_merge(g);
    if (moves_ == Moves::kSplitMergePeel || broad_kappa_ > 0.0) peel(g);
  }
  gibbs_.update_hyper(g);
  if (antipodal_) flip_directions(g);
  point_updates(g);
  if (singletons_) singleton_moves(g);
  restricted_sweep(g);
}

void Chain::point_updates(stats::Engine& g) {
  const std::size_t n = data_->size();
  gibbs_.begin_point_updates(g);
  for (std::size_t r = 0; r < std::min(n, kPointUpdates); ++r)
    gibbs_.update_point(static_cast<std::size_t>(stats::uniform_index(g, n)), g);
  log_lik_current_ = false;
}

void Chain::flip_directions(stats::Engine& g) {
  ChainState& st = state();
  std::vector<char> flipped(st.slots.size(), 0);
  bool any = false;
  for (std::int32_t slot : st.active) {
    Cluster& c = st.cluster(slot);
    // (m, s) → (−m, −s) keeps the likelihood; the prior vMF(m₀, t) of m changes by e^{−2t m₀ᵀm}
    // (by nothing under the uniform prior, t = 0: the flip is then always accepted).
    const double log_ratio = -2.0 * data_->prior_t * data_->m0.dot(c.params.m);
    if (!(std::log(stats::uniform_open01(g)) < log_ratio)) continue;
    c.params.m = -c.params.m;
    c.params.refresh();
    c.stats.sum_q = -c.stats.sum_q;
    flipped[static_cast<std::size_t>(slot)] = 1;
    any = true;
  }
  if (!any) return;
  for_shards([&](std::size_t s) {
    for (std::size_t i = shard_begin(s); i < shard_end(s); ++i)
      if (flipped[static_cast<std::size_t>(st.assign[i])]) st.sign[i] = static_cast<std::int8_t>(-st.sign[i]);
  });
}

double Chain::log_likelihood() const { return log_lik_current_ ? log_lik_ : gibbs_.log_likelihood(); }

namespace {

/// One component as the sweep's inner loop reads it: its parameters' caches, packed.
struct Candidate {
  double mu[3], u[6], log_norm_pos, km[4], log_norm_ori, log_pi;

  Candidate(const ClusterParams& p, double log_weight)
      : mu{p.mu[0], p.mu[1], p.mu[2]}, u{p.u(0, 0), p.u(0, 1), p.u(0, 2), p.u(1, 1), p.u(1, 2), p.u(2, 2)},
        log_norm_pos(p.log_norm_pos), km{p.kappa_m[0], p.kappa_m[1], p.kappa_m[2], p.kappa_m[3]},
        log_norm_ori(p.log_norm_ori), log_pi(log_weight) {}

  /// ClusterParams::log_lik_position.
  double log_lik_position(const Eigen::Vector3d& y) const {
    const double d0 = y[0] - mu[0], d1 = y[1] - mu[1], d2 = y[2] - mu[2];
    const double z0 = u[0] * d0 + u[1] * d1 + u[2] * d2, z1 = u[3] * d1 + u[4] * d2, z2 = u[5] * d2;
    return log_norm_pos - 0.5 * (z0 * z0 + z1 * z1 + z2 * z2);
  }
  /// κ mᵀq.
  double dot(const Eigen::Vector4d& q) const { return km[0] * q[0] + km[1] * q[1] + km[2] * q[2] + km[3] * q[3]; }
};

}  // namespace

void Chain::restricted_sweep(stats::Engine& g) {
  ChainState& st = state();
  const std::size_t k = st.active.size();
  // π ~ Dir(n_1, …, n_K, α): only the ratios of the occupied components' weights matter here.
  std::vector<Candidate> cand;
  cand.reserve(k);
  for (std::size_t j = 0; j < k; ++j) {
    const Cluster& c = st.cluster(st.active[j]);
    cand.emplace_back(c.params, std::log(stats::Gamma(c.stats.n, 1.0).sample(g)));
  }
  Anchors an;
  an.key = stats::detail::bits64(g);
  an.of_slot.assign(st.slots.size(), -1);
  for (std::size_t j = 0; j < k; ++j) an.of_slot[static_cast<std::size_t>(st.active[j])] = static_cast<int>(j);
  find_anchors(an);
  std::vector<std::vector<ClusterStats>> local(shards(), std::vector<ClusterStats>(k));
  std::vector<double> ll(shards(), 0.0);
  for_shards([&](std::size_t s) { ll[s] = sweep_shard(s, cand, an, local[s]); });
  // Every component keeps its anchor, so none is empty afterwards.
  for (std::size_t j = 0; j < k; ++j) {
    ClusterStats total;
    for (std::size_t s = 0; s < shards(); ++s) add_stats(total, local[s][j]);
    st.cluster(st.active[j]).stats = total;
  }
  log_lik_ = 0.0;
  for (double v : ll) log_lik_ += v;
  log_lik_current_ = true;
}

void Chain::find_anchors(Anchors& an) {
  const ChainState& st = state();
  const std::size_t k = st.active.size();
  const Anchors::Rank none{~std::uint64_t{0}, ~std::uint32_t{0}};
  std::vector<std::vector<Anchors::Rank>> low(shards(), std::vector<Anchors::Rank>(k, none));
  for_shards([&](std::size_t s) {
    const std::size_t end = shard_end(s);
    for (std::size_t i = shard_begin(s); i < end; ++i) {
      auto& m = low[s][static_cast<std::size_t>(an.of_slot[static_cast<std::size_t>(st.assign[i])])];
      m = std::min(m, an.rank(i));
    }
  });
  an.anchor.assign(k, none);
  for (const auto& v : low)
    for (std::size_t j = 0; j < k; ++j) an.anchor[j] = std::min(an.anchor[j], v[j]);
}

template <class Candidates>
double Chain::sweep_shard(std::size_t s, const Candidates& cand, const Anchors& an, std::vector<ClusterStats>& acc) {
  ChainState& st = state();
  const FitData& d = *data_;
  const std::size_t k = cand.size();
  stats::Engine& rng = shard_rng_[s];
  std::vector<double> w(k), lik(k), dot(k);
  double sum = 0.0;
  const std::size_t end = shard_end(s);
  for (std::size_t i = shard_begin(s); i < end; ++i) {
    const Eigen::Vector3d& y = d.y[i];
    const Eigen::Vector4d& q = d.q[i];
    const Anchors::Rank r = an.rank(i);
    const std::size_t current = static_cast<std::size_t>(an.of_slot[static_cast<std::size_t>(st.assign[i])]);
    const bool anchored = an.anchor[current] == r;
    double mx = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < k; ++j) {
      dot[j] = cand[j].dot(q);
      lik[j] = cand[j].log_lik_position(y) + cand[j].log_norm_ori + (antipodal_ ? stats::log_cosh(dot[j]) : dot[j]);
      // An anchor stays; any other point may join the components whose anchor ranks below it.
      const bool allowed = anchored ? j == current : an.anchor[j] < r;
      w[j] = allowed ? cand[j].log_pi + lik[j] : -std::numeric_limits<double>::infinity();
      mx = std::max(mx, w[j]);
    }
    double total = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      // Below e^{−40} a weight is under the resolution of a uniform draw against a total ≥ 1.
      const double e = w[j] - mx;
      w[j] = e < -40.0 ? 0.0 : (e == 0.0 ? 1.0 : std::exp(e));
      total += w[j];
    }
    double u = stats::uniform01(rng) * total;
    std::size_t c = k - 1;
    for (std::size_t j = 0; j < k; ++j) {
      u -= w[j];
      if (u < 0.0) {
        c = j;
        break;
      }
    }
    st.assign[i] = st.active[c];
    std::int8_t sign = 1;
    if (antipodal_) {
      // As in GibbsSampler::sweep_assignments: P(s q = sign(t) q) = σ(2|t|), t = κ mᵀq (no draw
      // needed where σ(2|t|) rounds to 1).
      const double t = dot[c];
      const bool aligned = std::fabs(t) > 20.0 || stats::uniform01(rng) < stats::logistic(2.0 * std::fabs(t));
      sign = (t >= 0.0) == aligned ? 1 : -1;
    }
    st.sign[i] = sign;
    acc[c].add(y, sign > 0 ? q : Eigen::Vector4d(-q));
    sum += lik[c];
  }
  return sum;
}

}  // namespace garrt::dpmm
