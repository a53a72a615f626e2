// The split–merge move of Chain (chain.hpp; docs/fitting.md, "Split–merge moves").
//
// A Metropolis–Hastings move on (partition, component parameters), in the manner of Jain & Neal
// (2004, 2007) and Dahl (2003): with probability ½ a component C drawn uniformly and two of its
// points i, j, else an ordered pair of components drawn uniformly and a point of each (i uniform,
// j with probability ∝ pair_weight(i, j), see split_merge()).
// If i and j share component C, propose to split C into A ∋ i and B ∋ j: every other point of C goes to A
// with the probability the launch gives it (proposal.hpp: a deterministic two-component fit to a
// subsample of C from the seeds i, j), then θ_A, θ_B are drawn from q(θ | points) and θ_C is
// dropped. If not, propose to merge their components A ∋ i and B ∋ j into one with θ ~ q(θ | A ∪ B).
// The reverse of each is the other, with the same pair, the same launch (it depends only on the
// set A ∪ B, the seeds and a subsample drawn independently of the state) and the same densities,
// so the ratio
//   split: α Γ(n_A) Γ(n_B) / Γ(n_C) · G₀(θ_A) G₀(θ_B) / G₀(θ_C) · L(A | θ_A) L(B | θ_B) / L(C | θ_C)
//          · q(θ_C | C) / [P(allocation) q(θ_A | A) q(θ_B | B)] · n_C W_C / ((K + 1) n_A W_B),
//   W_C = Σ_{k∈C, k≠i} w_ik, W_B = Σ_{k∈B} w_ik
// (a merge: its inverse) gives detailed balance. The latent signs of the moved points are summed
// out of L (the antipodal f(q) = C₄ cosh(κ mᵀq)) and drawn afresh from their conditional when the
// move is accepted; the proposals use sign-invariant statistics only, which makes that exact.

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "garrt/dpmm/chain.hpp"
#include "garrt/stats/special.hpp"
#include "shards.hpp"

namespace garrt::dpmm {

struct Chain::Move {
  std::size_t i = 0, j = 0;
  std::uint64_t key = 0;  ///< the move's hash key (launch subsample, sequential order)
  Launch launch;
  std::vector<std::uint32_t> idx;                  ///< launch points: i, j, then the subsample
  std::vector<SetStats> side_stats[2];             ///< per shard
  std::vector<double> log_alloc;                   ///< per shard
  std::vector<double> weight_sums[2];              ///< per shard: Σ pair_weight(i, k) over each side
  double weight_b = 0.0, weight_c = 0.0;           ///< over B, and over A ∪ B less i
  std::vector<Eigen::Vector4d> res[3];             ///< per shard: resultants of A, B, C
  std::vector<double> ori_new, ori_old;            ///< per shard: orientation log-likelihoods
  SetStats a, b, c;
  Eigen::Vector4d ra, rb, rc;
  double alloc = 0.0;
  double lik_new = 0.0, lik_old = 0.0;
  ClusterParams fresh[2], old_a, old_b;  ///< proposed parameters, and those of a's and b's components before
  const ClusterParams* new_par[2] = {nullptr, nullptr};
  const ClusterParams* old_par[2] = {nullptr, nullptr};
};

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

template <class T, class Add>
T reduce(const std::vector<T>& per_shard, T init, Add add) {
  for (const T& v : per_shard) add(init, v);
  return init;
}

}  // namespace

double Chain::pair_weight(std::size_t i, std::size_t k) const {
  const FitData& d = *data_;
  const double c = d.q[i].dot(d.q[k]);
  return (d.y[k] - d.y[i]).squaredNorm() * inv_scale_ + (1.0 - c * c) + 1e-6;
}

bool Chain::pick_components(stats::Engine& g, bool& split, std::int32_t& a, std::int32_t& b) const {
  const ChainState& st = state();
  const std::size_t k = st.active.size();
  split = stats::uniform01(g) < 0.5;
  if (!split && k < 2) return false;
  a = st.active[stats::uniform_index(g, k)];
  b = a;
  if (!split) {
    std::size_t r = stats::uniform_index(g, k - 1);
    if (st.active[r] == a) r = k - 1;
    b = st.active[r];
  }
  return true;
}

std::size_t Chain::nth_member(std::int32_t slot, std::uint64_t r) const {
  std::uint64_t seen = 0;
  for (const auto& shard : members_)
    for (std::uint32_t p : shard)
      if (state().assign[p] == slot && seen++ == r) return p;
  return 0;
}

MoveOutcome Chain::split_merge(stats::Engine& g) {
  const ChainState& st = state();
  // A split of a component drawn uniformly, or a merge of an ordered pair of distinct components
  // drawn uniformly, each with probability ½; seed i uniformly among the first one's points, seed j
  // among the points of the same component (split) or of the second (merge) with probability
  // ∝ pair_weight(i, j), so that a split is mostly seeded far apart.
  bool split = false;
  std::int32_t a = -1, b = -1;
  if (!pick_components(g, split, a, b)) return {};
  const int na = st.cluster(a).stats.n;
  if (split && na < 2) return {};
  const std::uint64_t ri = stats::uniform_index(g, static_cast<std::uint64_t>(na));
  gather(a, b);
  const std::size_t i = nth_member(a, ri);
  // j ∝ pair_weight(i, j) over the candidates, shard sums first (reduced in shard order).
  std::vector<double> sums(shards(), 0.0);
  auto candidate = [&](std::uint32_t p) { return p != i && st.assign[p] == b; };
  for_shards([&](std::size_t s) {
    double t = 0.0;
    for (std::uint32_t p : members_[s])
      if (candidate(p)) t += pair_weight(i, p);
    sums[s] = t;
  });
  double total = 0.0;
  for (double v : sums) total += v;
  double u = stats::uniform01(g) * total;
  std::size_t j = i;
  for (std::size_t s = 0; s < shards() && j == i; ++s) {
    if (u >= sums[s] && s + 1 < shards()) {
      u -= sums[s];
      continue;
    }
    for (std::uint32_t p : members_[s]) {
      if (!candidate(p)) continue;
      j = p;
      u -= pair_weight(i, p);
      if (u < 0.0) break;
    }
  }
  if (j == i) return {};
  return evaluate(i, j, g);
}

void Chain::gather(std::int32_t a, std::int32_t b) {
  const ChainState& st = state();
  for_shards([&](std::size_t s) {
    members_[s].clear();
    const std::size_t end = shard_end(s);
    for (std::size_t k = shard_begin(s); k < end; ++k) {
      const std::int32_t c = st.assign[k];
      if (c == a || c == b) members_[s].push_back(static_cast<std::uint32_t>(k));
    }
  });
}

void Chain::launch_points(std::uint64_t key, Move& mv) const {
  std::size_t n_set = 0;
  for (const auto& v : members_) n_set += v.size();
  // Keep a point when a hash of (index, key) falls below p·2⁶⁴, p = kLaunchPoints / n: a subsample
  // of the set that does not depend on how the set is split.
  const bool keep_all = n_set <= kLaunchPoints;
  const std::uint64_t threshold =
      keep_all ? ~std::uint64_t{0}
               : static_cast<std::uint64_t>(std::ldexp(static_cast<double>(kLaunchPoints) / n_set, 64));
  mv.idx = {static_cast<std::uint32_t>(mv.i), static_cast<std::uint32_t>(mv.j)};
  for (const auto& v : members_) {
    for (std::uint32_t k : v) {
      if (k != mv.i && k != mv.j && (keep_all || stats::detail::splitmix64(k ^ key) < threshold)) mv.idx.push_back(k);
    }
  }
}

void Chain::sequential_allocation(bool split, std::int32_t a, stats::Engine& g, Move& mv) {
  // Dahl (2003)'s sequential allocation: the points in a random order (a hash of the index with the
  // move's key, independent of the state), each to a side with probability ∝ its size so far × a
  // predictive score given the side's points so far. Its probability of a coherent split is high
  // whichever split it is, which a merge's reverse needs on small data.
  const FitData& d = *data_;
  const ChainState& st = state();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  SetStats pooled;
  for (const auto& v : members_) {
    for (std::uint32_t k : v) {
      pooled.add(d.y[k], d.q[k]);
      if (k != mv.i && k != mv.j) order.emplace_back(stats::detail::splitmix64(k ^ mv.key), k);
    }
  }
  std::sort(order.begin(), order.end());
  const double jitter = 1e-6 * std::max(d.cov.trace() / 3.0, 1e-300);
  const Eigen::Matrix3d shape0 = pooled.scatter() / (4.0 * pooled.n) + jitter * Eigen::Matrix3d::Identity();
  const Eigen::Vector4d e = principal_direction(pooled, antipodal_);
  double r = 0.0;
  for (const auto& v : members_)
    for (std::uint32_t k : v) r += antipodal_ ? std::fabs(e.dot(d.q[k])) : e.dot(d.q[k]);
  const double kappa = std::clamp(ml_kappa(std::min(r / pooled.n, 1.0 - 1e-12)), 1e-2, 1e4);
  SetStats side[2];
  side[0].add(d.y[mv.i], d.q[mv.i]);
  side[1].add(d.y[mv.j], d.q[mv.j]);
  const Eigen::Vector4d seed[2] = {d.q[mv.i], d.q[mv.j]};
  side_[mv.i] = 0;
  side_[mv.j] = 1;
  // Each side's predictive Gaussian (mean, Cholesky factor, log size − log det), refreshed only for
  // the side that took the last point.
  struct Predictive {
    Eigen::Vector3d mean;
    Eigen::Matrix3d l;
    double base = 0.0;
  } pred[2];
  auto refresh = [&](int s) {
    const SetStats& t = side[s];
    pred[s].mean = t.sum_y / t.n;
    const Eigen::LLT<Eigen::Matrix3d> llt((t.scatter() + 4.0 * shape0) / (t.n + 4.0));
    pred[s].l = llt.matrixL();
    pred[s].base = std::log(static_cast<double>(t.n)) - pred[s].l.diagonal().array().log().sum();
  };
  refresh(0);
  refresh(1);
  auto score = [&](int s, std::size_t k) {
    const Eigen::Vector3d z = pred[s].l.triangularView<Eigen::Lower>().solve(d.y[k] - pred[s].mean);
    const double c = seed[s].dot(d.q[k]);
    return pred[s].base - 0.5 * z.squaredNorm() + kappa * (antipodal_ ? std::fabs(c) : c);
  };
  mv.alloc = 0.0;
  for (const auto& [hash, k] : order) {
    double la, lb;
    const double pa = allocation_probability(score(0, k) - score(1, k), la, lb);
    const int s = split ? (stats::uniform01(g) < pa ? 0 : 1) : (st.assign[k] == a ? 0 : 1);
    mv.alloc += s == 0 ? la : lb;
    side_[k] = static_cast<std::int8_t>(s);
    side[s].add(d.y[k], d.q[k]);
    refresh(s);
  }
}

void Chain::allocate(bool split, std::int32_t a, stats::Engine& g, Move& mv, bool preset) {
  const FitData& d = *data_;
  const ChainState& st = state();
  std::size_t n_set = 0;
  for (const auto& v : members_) n_set += v.size();
  const bool sequential = preset || n_set <= kSequentialMax;
  if (sequential && !preset) sequential_allocation(split, a, g, mv);
  for (auto& v : mv.side_stats) v.assign(shards(), SetStats{});
  mv.log_alloc.assign(shards(), 0.0);
  for (auto& v : mv.weight_sums) v.assign(shards(), 0.0);
  for_shards([&](std::size_t s) {
    double lq = 0.0, w[2] = {0.0, 0.0};
    for (std::uint32_t k : members_[s]) {
      int side = k == mv.i ? 0 : 1;
      if (sequential) {  // side_ set by the sequential allocation or preset (a peel)
        side = side_[k];
      } else if (k != mv.i && k != mv.j) {
        double la, lb;
        const double pa = mv.launch.allocation(d.y[k], d.q[k], la, lb);
        side = split ? (stats::uniform01(shard_rng_[s]) < pa ? 0 : 1) : (st.assign[k] == a ? 0 : 1);
        lq += side == 0 ? la : lb;
      }
      side_[k] = static_cast<std::int8_t>(side);
      mv.side_stats[side][s].add(d.y[k], d.q[k]);
      if (k != mv.i && !preset) w[side] += pair_weight(mv.i, k);  // split_merge()'s selection
    }
    mv.log_alloc[s] = lq;
    mv.weight_sums[0][s] = w[0];
    mv.weight_sums[1][s] = w[1];
  });
  auto add = [](SetStats& to, const SetStats& from) { to.add(from); };
  mv.a = reduce(mv.side_stats[0], SetStats{}, add);
  mv.b = reduce(mv.side_stats[1], SetStats{}, add);
  mv.c = mv.a;
  mv.c.add(mv.b);
  if (!sequential) mv.alloc = reduce(mv.log_alloc, 0.0, [](double& to, double v) { to += v; });
  mv.weight_b = reduce(mv.weight_sums[1], 0.0, [](double& to, double v) { to += v; });
  mv.weight_c = mv.weight_b + reduce(mv.weight_sums[0], 0.0, [](double& to, double v) { to += v; });
}

void Chain::resultants(Move& mv) {
  if (!antipodal_) {
    mv.ra = mv.a.sum_q;
    mv.rb = mv.b.sum_q;
    mv.rc = mv.c.sum_q;
    return;
  }
  const Eigen::Vector4d e[3] = {principal_direction(mv.a, true), principal_direction(mv.b, true),
                                principal_direction(mv.c, true)};
  for (auto& v : mv.res) v.assign(shards(), Eigen::Vector4d::Zero());
  for_shards([&](std::size_t s) {
    for (std::uint32_t k : members_[s]) {
      const Eigen::Vector4d& q = data_->q[k];
      const int side = side_[k];
      mv.res[side][s] += aligned(e[side], q);
      mv.res[2][s] += aligned(e[2], q);
    }
  });
  auto add = [](Eigen::Vector4d& to, const Eigen::Vector4d& v) { to += v; };
  mv.ra = reduce(mv.res[0], Eigen::Vector4d(Eigen::Vector4d::Zero()), add);
  mv.rb = reduce(mv.res[1], Eigen::Vector4d(Eigen::Vector4d::Zero()), add);
  mv.rc = reduce(mv.res[2], Eigen::Vector4d(Eigen::Vector4d::Zero()), add);
}

double Chain::log_lik_position(const SetStats& s, const ClusterParams& p) const {
  if (s.n == 0) return 0.0;
  const Eigen::Matrix3d sc = s.sum_yy - p.mu * s.sum_y.transpose() - s.sum_y * p.mu.transpose() +
                             static_cast<double>(s.n) * p.mu * p.mu.transpose();
  return s.n * p.log_norm_pos - 0.5 * (p.precision.cwiseProduct(sc)).sum();
}

void Chain::likelihoods(Move& mv) {
  const SetStats* side[2] = {&mv.a, &mv.b};
  mv.lik_new = mv.lik_old = 0.0;
  for (int s = 0; s < 2; ++s) {
    mv.lik_new += log_lik_position(*side[s], *mv.new_par[s]);
    mv.lik_old += log_lik_position(*side[s], *mv.old_par[s]);
    if (!antipodal_) {
      mv.lik_new += side[s]->n * mv.new_par[s]->log_norm_ori + mv.new_par[s]->kappa_m.dot(side[s]->sum_q);
      mv.lik_old += side[s]->n * mv.old_par[s]->log_norm_ori + mv.old_par[s]->kappa_m.dot(side[s]->sum_q);
    }
  }
  if (!antipodal_) return;
  mv.ori_new.assign(shards(), 0.0);
  mv.ori_old.assign(shards(), 0.0);
  for_shards([&](std::size_t s) {
    double ln = 0.0, lo = 0.0;
    for (std::uint32_t k : members_[s]) {
      const Eigen::Vector4d& q = data_->q[k];
      ln += mv.new_par[side_[k]]->log_lik_orientation(q, true);
      lo += mv.old_par[side_[k]]->log_lik_orientation(q, true);
    }
    mv.ori_new[s] = ln;
    mv.ori_old[s] = lo;
  });
  for (std::size_t s = 0; s < shards(); ++s) {
    mv.lik_new += mv.ori_new[s];
    mv.lik_old += mv.ori_old[s];
  }
}

void Chain::apply(bool split, std::int32_t a, std::int32_t b, Move& mv) {
  ChainState& st = state();
  st.cluster(a).params = *mv.new_par[0];
  std::int32_t target[2] = {a, a};
  if (split) {
    target[1] = st.open(*mv.new_par[1]);
  } else {
    st.close(b);
  }
  const FitData& d = *data_;
  std::vector<ClusterStats> acc[2];
  for (auto& v : acc) v.assign(shards(), ClusterStats{});
  for_shards([&](std::size_t s) {
    for (std::uint32_t k : members_[s]) {
      const int side = split ? side_[k] : 0;
      const ClusterParams& p = st.cluster(target[side]).params;
      st.assign[k] = target[side];
      const std::int8_t sign = antipodal_ ? p.sign_given(d.q[k], stats::uniform01(shard_rng_[s])) : 1;
      st.sign[k] = sign;
      acc[side][s].add(d.y[k], sign > 0 ? d.q[k] : Eigen::Vector4d(-d.q[k]));
    }
  });
  for (int side = 0; side < (split ? 2 : 1); ++side) {
    ClusterStats total;
    for (const ClusterStats& v : acc[side]) add_stats(total, v);
    st.cluster(target[side]).stats = total;
  }
  log_lik_current_ = false;
}

MoveOutcome Chain::attempt(std::size_t i, std::size_t j, stats::Engine& g) {
  gather(state().assign[i], state().assign[j]);
  return evaluate(i, j, g);
}

MoveOutcome Chain::evaluate(std::size_t i, std::size_t j, stats::Engine& g) {
  ChainState& st = state();
  const std::int32_t a = st.assign[i], b = st.assign[j];
  MoveOutcome out;
  out.split = a == b;
  ++counts_[out.split ? 0 : 2];
  Move mv;
  mv.i = i;
  mv.j = j;
  mv.key = stats::detail::bits64(g);
  std::size_t n_set = 0;
  for (const auto& v : members_) n_set += v.size();
  if (n_set > kSequentialMax) {
    launch_points(mv.key, mv);
    mv.launch = fit_launch(*data_, mv.idx, antipodal_);
  }
  allocate(out.split, a, g, mv);
  // The probabilities of choosing this move and its reverse (split_merge): in a state of K
  // components, a split of C seeded (i, j) with ½ · 1/K · 1/n_C · w_ij / Σ_{k∈C, k≠i} w_ik, the
  // merge of (A, B) with ½ · 1/(K(K − 1)) · 1/n_A · w_ij / Σ_{k∈B} w_ik (w = pair_weight).
  const double k = static_cast<double>(st.active.size());
  const double pair = std::log(static_cast<double>(mv.c.n)) + std::log(mv.weight_c) -
                      std::log(static_cast<double>(mv.a.n)) - std::log(mv.weight_b);
  return conclude(out, a, b, out.split ? pair - std::log(k + 1.0) : std::log(k) - pair, mv, g);
}

bool Chain::propose(MoveOutcome& out, bool keep_a, Move& mv, stats::Engine& g, double& log_prior) {
  const Hyper& h = state().hyper;
  const ComponentProposal qb(mv.b, mv.rb, h, *data_, *kprior_, antipodal_);
  // A and C's proposals only when their parameters are drawn or scored (not in a peel move).
  std::optional<ComponentProposal> qa, qc;
  if (!keep_a) {
    qa.emplace(mv.a, mv.ra, h, *data_, *kprior_, antipodal_);
    qc.emplace(mv.c, mv.rc, h, *data_, *kprior_, antipodal_);
  }
  ClusterParams* fresh = mv.fresh;
  const ClusterParams &old_a = mv.old_a, &old_b = mv.old_b;
  const double log_split_crp = std::log(h.alpha) + stats::log_gamma(mv.a.n) + stats::log_gamma(mv.b.n) -
                               stats::log_gamma(mv.c.n);
  auto prior = [&](const ClusterParams& p) { return gibbs_.log_prior_component(p); };
  out.log_allocation = mv.alloc;
  bool usable = true;
  if (keep_a && out.split) {  // A keeps the parameters of C; only B's are proposed
    usable = qb.sample(g, fresh[1]);
    mv.new_par[0] = &old_a;
    mv.new_par[1] = &fresh[1];
    mv.old_par[0] = mv.old_par[1] = &old_a;
    out.log_proposal_forward = usable ? mv.alloc + qb.log_density(fresh[1]) : kNegInf;
    out.log_proposal_reverse = 0.0;
    log_prior = usable ? log_split_crp + prior(fresh[1]) : 0.0;
  } else if (keep_a) {  // C takes the parameters of A
    mv.new_par[0] = mv.new_par[1] = &old_a;
    mv.old_par[0] = &old_a;
    mv.old_par[1] = &old_b;
    out.log_proposal_forward = 0.0;
    out.log_proposal_reverse = mv.alloc + qb.log_density(old_b);
    log_prior = -log_split_crp - prior(old_b);
  } else if (out.split) {
    usable = qa->sample(g, fresh[0]) && qb.sample(g, fresh[1]);
    mv.new_par[0] = &fresh[0];
    mv.new_par[1] = &fresh[1];
    mv.old_par[0] = mv.old_par[1] = &old_a;
    out.log_proposal_forward = usable ? mv.alloc + qa->log_density(fresh[0]) + qb.log_density(fresh[1]) : kNegInf;
    out.log_proposal_reverse = qc->log_density(old_a);
    log_prior = usable ? log_split_crp + prior(fresh[0]) + prior(fresh[1]) - prior(old_a) : 0.0;
  } else {
    usable = qc->sample(g, fresh[0]);
    mv.new_par[0] = mv.new_par[1] = &fresh[0];
    mv.old_par[0] = &old_a;
    mv.old_par[1] = &old_b;
    out.log_proposal_forward = usable ? qc->log_density(fresh[0]) : kNegInf;
    out.log_proposal_reverse = mv.alloc + qa->log_density(old_a) + qb.log_density(old_b);
    log_prior = usable ? -log_split_crp + prior(fresh[0]) - prior(old_a) - prior(old_b) : 0.0;
  }
  return usable;
}

MoveOutcome Chain::conclude(MoveOutcome out, std::int32_t a, std::int32_t b, double log_select, Move& mv,
                            stats::Engine& g, bool keep_a) {
  resultants(mv);
  mv.old_a = state().cluster(a).params;
  mv.old_b = state().cluster(b).params;
  double log_prior = 0.0;
  const bool usable = propose(out, keep_a, mv, g, log_prior);
  const double u = stats::uniform_open01(g);
  if (!usable) {
    out.log_ratio = kNegInf;
    return out;
  }
  likelihoods(mv);
  out.log_ratio = log_prior + mv.lik_new - mv.lik_old + out.log_proposal_reverse - out.log_proposal_forward + log_select;
  out.accepted = std::log(u) < out.log_ratio;  // false for NaN
  if (out.accepted) {
    ++(in_peel_ ? peel_counts_ : counts_)[out.split ? 1 : 3];
    apply(out.split, a, b, mv);
  }
  return out;
}

// ---- peel moves ----

namespace {

// The size m of a peeled set has P(m) = 1/(m · H), m = 1..n − 1 (n ≥ 2 points in the component),
// H = Σ_{t<n} 1/t.
double peel_harmonic(std::size_t n) {
  double h = 0.0;
  for (std::size_t t = 1; t < n; ++t) h += 1.0 / static_cast<double>(t);
  return h;
}

std::size_t draw_peel_size(std::size_t n, double h, stats::Engine& g) {
  double u = stats::uniform01(g) * h;
  for (std::size_t t = 1; t + 1 < n; ++t) {
    u -= 1.0 / static_cast<double>(t);
    if (u < 0.0) return t;
  }
  return n - 1;
}

}  // namespace

bool Chain::any_broad() const {
  const ChainState& st = state();
  for (std::int32_t slot : st.active)
    if (st.cluster(slot).params.kappa < broad_kappa_) return true;
  return false;
}

MoveOutcome Chain::peel(stats::Engine& g) {
  const ChainState& st = state();
  const std::size_t k = st.active.size();
  bool split = false;
  std::int32_t a = -1, b = -1;
  // Broad peels (broad_kappa_ > 0): only a component C (a split) or A (a merge) of κ < broad_kappa_
  // whose set C = A ∪ B holds broad_min_points_ points or more. A keeps θ_C and a merged C takes θ_A,
  // so a move passes the gate exactly when its reverse does, and no peel changes whether any
  // component is broad: skipping when none is leaves the posterior invariant too.
  if (broad_kappa_ > 0.0 && !any_broad()) return {};
  if (!pick_components(g, split, a, b)) return {};
  if (broad_kappa_ > 0.0 && !(st.cluster(a).params.kappa < broad_kappa_ &&
                              st.cluster(a).stats.n + (split ? 0 : st.cluster(b).stats.n) >= broad_min_points_))
    return {};
  const std::size_t n_b = static_cast<std::size_t>(st.cluster(b).stats.n);  // j's component: C or B
  if (split && n_b < 2) return {};
  const std::uint64_t rj = stats::uniform_index(g, static_cast<std::uint64_t>(n_b));
  gather(a, b);
  const std::size_t j = nth_member(b, rj);
  std::vector<std::pair<double, std::uint32_t>> keys;
  peel_keys(j, g, keys);
  const std::size_t n_c = keys.size() + 1;
  MoveOutcome out;
  out.split = split;
  ++peel_counts_[split ? 0 : 2];
  const double harmonic = peel_harmonic(n_c);
  const std::size_t m = split ? draw_peel_size(n_c, harmonic, g) : n_b;  // |B|
  if (!peel_sides(split, b, m, keys)) {
    out.log_ratio = kNegInf;
    return out;
  }
  side_[j] = 1;
  Move mv;
  mv.j = j;
  mv.i = j;
  for (const auto& key : keys) {
    if (side_[key.second] == 0) {
      mv.i = key.second;
      break;
    }
  }
  allocate(split, a, g, mv, true);
  mv.alloc = 0.0;
  // In a state of K components, a peel split of C with ½ · 1/K · 1/n_C · P(m), its reverse merge
  // of the ordered pair (A, B) with ½ · 1/((K + 1) K) · 1/n_B (B the peeled set, m = n_B).
  const double kk = static_cast<double>(k);
  const double lp = -std::log(static_cast<double>(m)) - std::log(harmonic);  // log P(m)
  const double ratio_nc_nb = std::log(static_cast<double>(n_c)) - std::log(static_cast<double>(m));
  const double log_select = split ? ratio_nc_nb - std::log(kk + 1.0) - lp : std::log(kk) - ratio_nc_nb + lp;
  in_peel_ = true;
  const MoveOutcome result = conclude(out, a, b, log_select, mv, g, true);
  in_peel_ = false;
  return result;
}

void Chain::peel_keys(std::size_t j, stats::Engine& g, std::vector<std::pair<double, std::uint32_t>>& keys) const {
  // The neighbourhood's metric, drawn independently of the state: |Δy|² / (tr Σ_y / 3) + w (1 − (q_jᵀq)²)
  // with w one of 1, 10, 100, 1000 (tight orientation families spread in position need a large w).
  const double w = std::pow(10.0, static_cast<double>(stats::uniform_index(g, 4)));
  const FitData& d = *data_;
  keys.clear();
  for (const auto& shard : members_)
    for (std::uint32_t p : shard) {
      if (p == j) continue;
      const double c = d.q[j].dot(d.q[p]);
      keys.emplace_back((d.y[p] - d.y[j]).squaredNorm() * inv_scale_ + w * (1.0 - c * c), p);
    }
}

bool Chain::peel_sides(bool split, std::int32_t b, std::size_t m, std::vector<std::pair<double, std::uint32_t>>& keys) {
  using Key = std::pair<double, std::uint32_t>;
  if (split) {  // B: the m − 1 smallest keys (with j)
    std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(m - 1), keys.end());
    for (std::size_t t = 0; t < keys.size(); ++t) side_[keys[t].second] = t + 1 < m ? 1 : 0;
    return true;
  }
  // A merge is possible only when B is j and its |B| − 1 nearest points of A ∪ B.
  const ChainState& st = state();
  Key far_b{-1.0, 0}, near_a{std::numeric_limits<double>::infinity(), 0};
  for (const Key& key : keys) {
    const bool in_b = st.assign[key.second] == b;
    if (in_b) {
      far_b = std::max(far_b, key);
    } else {
      near_a = std::min(near_a, key);
    }
    side_[key.second] = in_b ? 1 : 0;
  }
  return m == 1 || far_b < near_a;
}

}  // namespace garrt::dpmm
