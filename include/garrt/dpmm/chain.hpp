#pragma once
/// @file
/// One chain of the fit under the chosen moves (docs/fitting.md).
///
/// Under Moves::kGibbs an iteration is GibbsSampler::iterate, unchanged. Under Moves::kSplitMerge
/// it is, in this order:
///  1. every component's parameters given its points (GibbsSampler::update_components), then
///     β with the precisions integrated out and the precisions again
///     (GibbsSampler::update_beta_and_precisions);
///  2. split–merge Metropolis–Hastings moves (split_merge.cpp), max(min(kMaxMoves, kMoveScale / √n),
///     min(kMaxSmallMoves, kMoveWork / n)) of them on average; under Moves::kSplitMergePeel each
///     followed by a peel move (peel(): a component sheds a seed's nearest points whole), under
///     Moves::kSplitMerge with FitOptions::broad_peels by a broad peel (a peel of a component of
///     κ < kBroadKappa and at least kBroadMinPoints points, skipped when no component has κ < kBroadKappa);
///  3. the hyperparameters (GibbsSampler::update_hyper);
///  4. under the antipodal model, for every component the joint flip (m, s) → (−m, −s) of its mean
///     direction and its points' signs, accepted with probability min(1, e^{−2t m₀ᵀm}), t =
///     FitData::prior_t (always accepted under the uniform prior of the mean orientations; the
///     likelihood is unchanged, the prior of m is not): m and the signs follow each other, so
///     without it a component stays on the side of ±m it started on (flip_directions);
///  5. kPointUpdates single-point Gibbs updates (Neal 2000 alg. 8) of points drawn uniformly: the
///     way a spurious small component dies (or a new one is born) without a merge (point_updates);
///     with singleton moves on (FitOptions::singletons, set_singletons), then n singleton births
///     and deaths (singleton_moves: a point to a component of its own, θ proposed from the point,
///     or a lone point into another component);
///  6. the restricted sweep: weights π ~ Dir(n_1, …, n_K) of the occupied components, then every
///     point's assignment ∝ π_j N(y | μ_j, S_j⁻¹) f(q | m_j, κ_j) over them and its latent sign,
///     all points at once (after Chang & Fisher 2013's restricted Gibbs step). Given π the
///     assignments are independent only while K is fixed, so the sweep keeps every component
///     occupied: each keeps its anchor (its point of lowest rank in a random order drawn each
///     sweep), and a point may join only the components whose anchor ranks below it — the
///     conditional of the assignments within the set of states with the same anchors, which is
///     exact. It neither opens nor closes a component; the split–merge moves and the single-point
///     updates do.
/// Every step leaves the posterior of GibbsSampler invariant.
///
/// The points are cut into shards of kShardSize consecutive points. A shard owns its points and its
/// random stream (make_engine(seed, shard_stream(chain, shard))); the point-level work of steps 2
/// (for sets of more than kSequentialMax points; smaller ones are allocated serially), 4 and 6 runs
/// shard by shard on `threads` threads, and every sum over points is reduced in shard order, so the
/// chain is the same for any thread count — and would be for shards on other machines.

#include <cstdint>
#include <utility>
#include <vector>

#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/gibbs.hpp"
#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/dpmm/proposal.hpp"
#include "garrt/dpmm/state.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::dpmm {

/// What one split–merge attempt did (for tests and counters).
struct MoveOutcome {
  bool split = false;     ///< a split was proposed (else a merge)
  bool accepted = false;
  double log_ratio = 0.0;  ///< log of the Metropolis–Hastings ratio (−∞ when the proposal was unusable)
  double log_proposal_forward = 0.0;  ///< log q(new | old): allocation and parameter proposals
  double log_proposal_reverse = 0.0;  ///< log q(old | new)
  double log_allocation = 0.0;        ///< the allocation part of the split direction
};

class Chain {
 public:
  static constexpr std::size_t kShardSize = 4096;
  /// The expected number of split–merge moves per iteration is min(kMaxMoves, kMoveScale / √n)
  /// (the whole part, plus one more with the probability of the fraction): 10 up to n ≈ 400, 1.4 at
  /// 20,000, 0.2 at 10⁶.
  static constexpr double kMoveScale = 200.0;
  static constexpr double kMaxMoves = 10.0;
  /// ... or kMoveWork / n when that is more (small data), at most kMaxSmallMoves: 50 at n = 100,
  /// 10 at n = 400, the rule above from there on.
  static constexpr double kMoveWork = 4000.0;
  static constexpr double kMaxSmallMoves = 50.0;
  static constexpr std::size_t kPointUpdates = 256;  ///< single-point updates per iteration (at most n)
  /// singleton(): a birth is proposed with probability min(1, e^{kBirthMargin} α r(x_i) / Σ_k n_k f(x_i | θ_k)).
  static constexpr double kBirthMargin = 2.302585092994046;  // log 10
  static constexpr std::size_t kLaunchPoints = 300;  ///< launch subsample size at most
  /// Sets of at most this many points are allocated sequentially (Dahl 2003), larger ones by the
  /// launch (in parallel).
  static constexpr std::size_t kSequentialMax = 2000;
  /// Broad peels: components of κ below this (the antipodal density cosh(κ mᵀq) then varies less
  /// than tenfold over all rotations: a component that hardly places orientations) ...
  static constexpr double kBroadKappa = 3.0;
  /// ... and sets (C, or A ∪ B) of at least this many points (smaller ones mix by the split–merge
  /// moves; docs/fitting.md, "Broad peels").
  static constexpr int kBroadMinPoints = 20;

  /// `data`, `kappa_prior` must outlive the chain; `chain` is its index (it names the shard streams).
  /// Temporaries for `data` or `kappa_prior` would dangle: refused at compile time.
  Chain(const FitData& data, const FitOptions& options, const KappaPrior& kappa_prior, std::uint64_t chain);
  Chain(const FitData&& data, const FitOptions& options, const KappaPrior& kappa_prior, std::uint64_t chain) = delete;
  Chain(const FitData& data, const FitOptions& options, const KappaPrior&& kappa_prior, std::uint64_t chain) = delete;

  /// GibbsSampler::initialize(g, clusters).
  void initialize(stats::Engine& g, int clusters);
  /// Singleton moves on or off from the next iteration on (FitOptions::singletons kOn starts them
  /// on; the fit driver turns them on under kAuto). Ignored under Moves::kGibbs.
  void set_singletons(bool on) { singletons_ = on && moves_ != Moves::kGibbs; }
  bool singletons() const { return singletons_; }
  /// The broad peels' gate (κ below `kappa`, at least `min_points` points; kappa 0: no broad peels).
  /// Set from FitOptions::broad_peels by the constructor; exposed for tests.
  void set_broad_peels(double kappa, int min_points) {
    broad_kappa_ = moves_ == Moves::kSplitMerge ? kappa : 0.0;
    broad_min_points_ = min_points;
  }
  /// Threads for the shards of this chain (the result does not depend on it).
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }

  /// One iteration under the chain's moves.
  /// @throws NumericalError as GibbsSampler::iterate.
  void iterate(stats::Engine& g);

  // ---- the steps, public so that each can be tested on its own ----

  /// Step 6: π, then the restricted assignments and signs; sets the cached log-likelihood.
  void restricted_sweep(stats::Engine& g);
  /// Step 5: kPointUpdates single-point Gibbs updates (GibbsSampler::update_point) of points drawn
  /// uniformly: they can empty a component or open one, which the restricted sweep cannot.
  void point_updates(stats::Engine& g);
  /// Step 5b: singleton births and deaths (singletons.cpp) of points drawn uniformly.
  void singleton_moves(stats::Engine& g);
  /// One birth (i shares its component: it gets one of its own, θ ~ q(θ | {i})) or death (i is
  /// alone: it joins another component ∝ n_c f(x_i | θ_c)); true if accepted.
  bool singleton(std::size_t i, stats::Engine& g);
  /// Singleton moves: births proposed, accepted, deaths proposed, accepted.
  const long* singleton_counts() const { return singleton_counts_; }
  /// Step 4 (antipodal model only).
  void flip_directions(stats::Engine& g);
  /// One split–merge move: with probability ½ a split of a component drawn uniformly, else a merge
  /// of two components drawn uniformly; seed i uniform among the (first) component's points, seed j
  /// among the same component's (split) or the second's (merge) with probability ∝ pair_weight;
  /// then attempt(i, j, g).
  MoveOutcome split_merge(stats::Engine& g);
  /// A peel move: with probability ½ a split of a component C drawn uniformly into B, a seed j
  /// drawn uniformly in C with its m − 1 nearest points of C (|Δy|² / (tr Σ_y / 3) + w (1 − (q_jᵀq)²),
  /// w drawn from {1, 10, 100, 1000}; ties by index; m drawn ∝ 1/m over 1..n_C − 1), and A, the rest; else a merge of an ordered pair (A, B) of components
  /// drawn uniformly with j uniform in B, possible only when B is j and its n_B − 1 nearest points
  /// of A ∪ B. The allocation is deterministic, so a broad component can shed one tight family
  /// whole, which a split into two allocated halves cannot (docs/fitting.md).
  MoveOutcome peel(stats::Engine& g);
  /// A split of their component if i and j share one (i's part keeps the slot), else a merge of
  /// their two components (into i's slot), with split_merge()'s probabilities of choosing it and
  /// its reverse in the ratio.
  MoveOutcome attempt(std::size_t i, std::size_t j, stats::Engine& g);

  // ---- the state and its scores ----

  const ChainState& state() const { return gibbs_.state(); }
  ChainState& state() { return gibbs_.state(); }
  GibbsSampler& gibbs() { return gibbs_; }
  const GibbsSampler& gibbs() const { return gibbs_; }
  Moves moves() const { return moves_; }

  /// GibbsSampler::log_likelihood() of the current state (under split–merge the value the
  /// restricted sweep summed, shard by shard, when it is current).
  double log_likelihood() const;
  double log_posterior(double log_lik) const { return gibbs_.log_posterior(log_lik); }
  int k_above(std::optional<double> min_weight) const { return gibbs_.k_above(min_weight); }

  /// Split–merge moves proposed and accepted so far.
  long splits_proposed() const { return counts_[0]; }
  long splits_accepted() const { return counts_[1]; }
  long merges_proposed() const { return counts_[2]; }
  long merges_accepted() const { return counts_[3]; }
  /// Peel moves: splits proposed, accepted, merges proposed, accepted.
  const long* peel_counts() const { return peel_counts_; }

  /// The stream of shard s of chain c: disjoint from the chains' own streams 0, 1, …
  static std::uint64_t shard_stream(std::uint64_t chain, std::size_t shard) {
    return (std::uint64_t{1} << 63) | (chain << 32) | static_cast<std::uint64_t>(shard);
  }
  std::size_t shards() const { return shard_rng_.size(); }
  std::size_t shard_begin(std::size_t s) const { return s * kShardSize; }
  std::size_t shard_end(std::size_t s) const;

 private:
  struct Move;  // the working state of one attempt (split_merge.cpp)
  /// The restricted sweep's anchors: every point gets a rank from a hash of its index with a key
  /// drawn afresh each sweep (a random order that does not depend on the state); a component's
  /// anchor is its point of lowest rank.
  struct Anchors {
    using Rank = std::pair<std::uint64_t, std::uint32_t>;  ///< (hash, index): no ties
    std::uint64_t key = 0;
    std::vector<int> of_slot;  ///< slot → index among the occupied components
    std::vector<Rank> anchor;  ///< per occupied component
    Rank rank(std::size_t i) const {
      return {stats::detail::splitmix64(static_cast<std::uint64_t>(i) ^ key), static_cast<std::uint32_t>(i)};
    }
  };
  void find_anchors(Anchors& an);

  template <class F>
  void for_shards(F&& f);
  /// The restricted sweep over shard s; returns the shard's log-likelihood.
  template <class Candidates>
  double sweep_shard(std::size_t s, const Candidates& cand, const Anchors& an, std::vector<ClusterStats>& acc);
  /// split_merge()'s and peel()'s choice: a split (of a) or a merge (of the ordered pair a, b);
  /// false when there is nothing to merge.
  bool pick_components(stats::Engine& g, bool& split, std::int32_t& a, std::int32_t& b) const;
  /// Some component has κ < broad_kappa_.
  bool any_broad() const;
  /// The point of members_ that is the r-th (from 0, in shard order) of component `slot`.
  std::size_t nth_member(std::int32_t slot, std::uint64_t r) const;
  /// peel(): every point of members_ but j keyed by its distance to j under a metric drawn from g.
  void peel_keys(std::size_t j, stats::Engine& g, std::vector<std::pair<double, std::uint32_t>>& keys) const;
  /// peel(): side_ of every keyed point (B = 1); for a merge, false when B is not j's nearest.
  bool peel_sides(bool split, std::int32_t b, std::size_t m, std::vector<std::pair<double, std::uint32_t>>& keys);
  /// Points of components a and b (a may equal b), shard by shard, into members_.
  void gather(std::int32_t a, std::int32_t b);
  /// The launch's points: the seeds, then a subsample of members_ drawn by hashing with `key`.
  void launch_points(std::uint64_t key, Move& mv) const;
  /// attempt() once members_ holds the points of i's and j's components.
  MoveOutcome evaluate(std::size_t i, std::size_t j, stats::Engine& g);
  /// Sides of the points of members_ (side_), their statistics and the allocation's probability;
  /// `preset`: side_ already holds the sides (a peel), the probability and the pair-weight sums are
  /// left alone.
  void allocate(bool split, std::int32_t a, stats::Engine& g, Move& mv, bool preset = false);
  /// The rest of a move once mv holds its sides: parameter proposals, the ratio with the log of
  /// the reverse-to-forward selection probabilities `log_select`, acceptance. `keep_a`: side A keeps
  /// the parameters of C (a split; a merge gives C those of A) and only B's are proposed.
  MoveOutcome conclude(MoveOutcome out, std::int32_t a, std::int32_t b, double log_select, Move& mv, stats::Engine& g,
                       bool keep_a = false);
  /// The parameters of the move's outcome (mv.new_par, mv.old_par; drawn into mv.fresh), the log
  /// densities of proposing them and their reverse (out), and the log prior ratio; false when a
  /// draw was unusable.
  bool propose(MoveOutcome& out, bool keep_a, Move& mv, stats::Engine& g, double& log_prior);
  /// The allocation of a set of at most kSequentialMax points (serial; sets side_ and mv.alloc).
  void sequential_allocation(bool split, std::int32_t a, stats::Engine& g, Move& mv);
  void resultants(Move& mv);
  /// L(points | new parameters) and L(points | old ones), each side with its own.
  void likelihoods(Move& mv);
  void apply(bool split, std::int32_t a, std::int32_t b, Move& mv);
  double log_lik_position(const SetStats& s, const ClusterParams& p) const;
  /// How strongly j is preferred as the second seed of i: |y_j − y_i|² / (tr Σ_y / 3) + 1 − (q_iᵀq_j)²
  /// + 1e-6 (positive, sign-invariant, larger for points far apart).
  double pair_weight(std::size_t i, std::size_t k) const;
  /// log N(y_i | μ, S⁻¹) + log f(q_i | m, κ) (the sign summed out under the antipodal model).
  double point_log_lik(const ClusterParams& p, std::size_t i) const;
  /// singleton(): log Σ_k n_k^{−i} f(x_i | θ_k) over the components i could join (those but its
  /// own if it is alone), keeping each term (scaled by the largest) for join_target().
  double join_weights(std::size_t i, std::int32_t cur);
  /// A death's destination ∝ n_c f(x_i | θ_c), from the last join_weights().
  std::int32_t join_target(stats::Engine& g) const;
  /// Point i into component `target` with a fresh sign; the statistics of both updated.
  void move_point(std::size_t i, std::int32_t target, stats::Engine& g);
  /// log [N(y_i | 0, Σ_y) / (2π²)]: singleton()'s stand-in for a point's marginal likelihood.
  double log_reference(std::size_t i) const;

  GibbsSampler gibbs_;
  const FitData* data_;
  const KappaPrior* kprior_;
  Moves moves_;
  bool antipodal_;
  bool singletons_;  ///< singleton moves in iterate()
  int threads_ = 1;
  double inv_scale_ = 1.0;  ///< 3 / tr Σ_y
  std::vector<stats::Engine> shard_rng_;
  std::vector<std::int8_t> side_;  ///< per point, its side in the current attempt
  std::vector<std::vector<std::uint32_t>> members_;  ///< per shard, the current attempt's points
  double log_lik_ = 0.0;
  bool log_lik_current_ = false;
  long counts_[4] = {0, 0, 0, 0};
  long peel_counts_[4] = {0, 0, 0, 0};
  long singleton_counts_[4] = {0, 0, 0, 0};
  double log_reference_const_ = 0.0;  ///< −½ log|2πΣ_y| − log 2π²
  std::vector<std::int32_t> singleton_slots_;  ///< singleton(): the components i could join
  std::vector<double> singleton_weights_;      ///< singleton(): n_k^{−i} f(x_i | θ_k) of each, scaled
  bool in_peel_ = false;  ///< conclude() counts into peel_counts_
  double broad_kappa_ = 0.0;  ///< broad peels' κ gate (0: none)
  int broad_min_points_ = kBroadMinPoints;
};

}  // namespace garrt::dpmm
