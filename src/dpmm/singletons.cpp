// Singleton births and deaths of Chain (chain.hpp; docs/fitting.md, "Singleton births and deaths").
//
// A Metropolis–Hastings move on (c_i, θ) for one point i drawn uniformly, after Neal's (2000)
// algorithm 7 but with the new component's parameters proposed from the point itself:
//  - birth, when i shares its component c with others: i moves to a new component whose θ_s is
//    drawn from q(θ | {i}) (proposal.hpp, the split–merge moves' component proposal);
//  - death, when i is alone in its component s: i joins another component c drawn with
//    probability ∝ n_c f(x_i | θ_c), and θ_s is dropped.
// Each is the other's reverse. With the partition prior's α Γ(1) Γ(n_c − 1) / Γ(n_c) for the
// birth and the destination's probability in the reverse, n_c cancels and the ratio is
//   birth: α G₀(θ_s) f(x_i | θ_s) / [q(θ_s | {i}) Σ_k n_k^{−i} f(x_i | θ_k)]
// (a death: its inverse, the sum over the components other than s), whichever c the death picks.
// f sums out the latent sign (the antipodal C₄ cosh(κmᵀq)); the sign is drawn afresh from its
// conditional when the move is accepted. The single-point Gibbs updates of algorithm 8 open a
// component only when a draw from the prior happens to fit the point; this proposal fits it, so a
// point whose posterior is split between a large component and one of its own moves between them
// at the rate that posterior says.

#include <cmath>
#include <limits>
#include <vector>

#include "garrt/dpmm/chain.hpp"
#include "garrt/dpmm/proposal.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::dpmm {

namespace {

// principal_direction() of one point's Σ qqᵀ: ±q, the sign making its first component of
// largest magnitude positive (so that q and −q propose alike).
Eigen::Vector4d own_direction(const Eigen::Vector4d& q) {
  Eigen::Index top = 0;
  for (Eigen::Index k = 1; k < 4; ++k)
    if (std::fabs(q[k]) > std::fabs(q[top])) top = k;
  return q[top] >= 0.0 ? q : Eigen::Vector4d(-q);
}

}  // namespace

double Chain::point_log_lik(const ClusterParams& p, std::size_t i) const {
  return p.log_lik_position(data_->y[i]) + p.log_lik_orientation(data_->q[i], antipodal_);
}

double Chain::log_reference(std::size_t i) const {
  const Eigen::Vector3d& y = data_->y[i];
  return log_reference_const_ - 0.5 * y.dot(data_->cov_inv * y);
}

void Chain::singleton_moves(stats::Engine& g) {
  const std::size_t n = data_->size();
  for (std::size_t r = 0; r < n; ++r) singleton(static_cast<std::size_t>(stats::uniform_index(g, n)), g);
}

double Chain::join_weights(std::size_t i, std::int32_t cur) {
  const ChainState& st = state();
  singleton_slots_.clear();
  singleton_weights_.clear();
  double top = -std::numeric_limits<double>::infinity();
  for (std::int32_t k : st.active) {
    const int nk = st.cluster(k).stats.n - (k == cur ? 1 : 0);
    if (nk == 0) continue;
    singleton_slots_.push_back(k);
    singleton_weights_.push_back(std::log(static_cast<double>(nk)) + point_log_lik(st.cluster(k).params, i));
    top = std::max(top, singleton_weights_.back());
  }
  double sum = 0.0;
  for (double& v : singleton_weights_) sum += (v = std::exp(v - top));
  return top + std::log(sum);
}

bool Chain::singleton(std::size_t i, stats::Engine& g) {
  ChainState& st = state();
  const std::int32_t cur = st.assign[i];
  const int n_cur = st.cluster(cur).stats.n;
  const bool death = n_cur == 1;
  if (death && st.active.size() < 2) return false;
  // A birth is proposed only with probability b = min(1, e^{kBirthMargin} α r(x_i) / Σ_k n_k^{−i} f(x_i | θ_k)),
  // r(x_i) = N(y_i | 0, Σ_y) / (2π²) a rough stand-in for the point's marginal likelihood under G₀:
  // points well inside a component skip the proposal. b is the same in a birth's state and in its
  // reverse's (the sum runs over the same components with the same sizes), so it enters the
  // ratio as 1/b for a birth and b for a death. Σ_k ≥ (n_c − 1) f(x_i | θ_c) bounds b from
  // above, which decides most births from i's own component alone.
  const double log_alpha = std::log(st.hyper.alpha);
  const double log_u = death ? 0.0 : std::log(stats::uniform_open01(g));
  const double log_lead = kBirthMargin + log_alpha + log_reference(i);
  if (!death && !(log_u < log_lead - std::log(n_cur - 1.0) - point_log_lik(st.cluster(cur).params, i))) return false;
  const double log_sum = join_weights(i, cur);
  const double log_b = std::min(0.0, log_lead - log_sum);
  if (!death && !(log_u < log_b)) return false;
  // q(θ | {i}): the point's own statistics and resultant.
  const FitData& d = *data_;
  SetStats one;
  one.add(d.y[i], d.q[i]);
  const ComponentProposal q1(one, antipodal_ ? own_direction(d.q[i]) : d.q[i], st.hyper, d, *kprior_, antipodal_);
  ClusterParams fresh;
  const ClusterParams& theta = death ? st.cluster(cur).params : fresh;
  if (!death && !q1.sample(g, fresh)) return false;
  const double log_new = log_alpha + gibbs_.log_prior_component(theta) + point_log_lik(theta, i) - q1.log_density(theta);
  const double log_ratio = death ? log_sum - log_new + log_b : log_new - log_sum - log_b;
  ++singleton_counts_[death ? 2 : 0];
  if (!(std::log(stats::uniform_open01(g)) < log_ratio)) return false;
  ++singleton_counts_[death ? 3 : 1];
  move_point(i, death ? join_target(g) : st.open(fresh), g);
  if (death) st.close(cur);
  return true;
}

std::int32_t Chain::join_target(stats::Engine& g) const {
  // ∝ n_c f(x_i | θ_c): singleton_weights_ holds them scaled by the largest.
  double sum = 0.0;
  for (double v : singleton_weights_) sum += v;
  double u = stats::uniform01(g) * sum;
  for (std::size_t t = 0; t + 1 < singleton_slots_.size(); ++t) {
    u -= singleton_weights_[t];
    if (u < 0.0) return singleton_slots_[t];
  }
  return singleton_slots_.back();
}

void Chain::move_point(std::size_t i, std::int32_t target, stats::Engine& g) {
  ChainState& st = state();
  const FitData& d = *data_;
  auto signed_q = [&](std::int8_t s) { return s > 0 ? d.q[i] : Eigen::Vector4d(-d.q[i]); };
  st.cluster(st.assign[i]).stats.remove(d.y[i], signed_q(st.sign[i]));
  Cluster& c = st.cluster(target);
  const std::int8_t sign = antipodal_ ? c.params.sign_given(d.q[i], stats::uniform01(g)) : 1;
  st.assign[i] = target;
  st.sign[i] = sign;
  c.stats.add(d.y[i], signed_q(sign));
  log_lik_current_ = false;
}

}  // namespace garrt::dpmm
