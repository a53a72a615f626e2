#pragma once
/// @file
/// Settings of the Dirichlet-process Gaussian × vMF fit (garrt-fit's options, as a plain struct).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/data.hpp"
#include "garrt/error.hpp"

namespace garrt::dpmm {

/// Which likelihood decides the assignments c_i (thesis Tables 2–4). The parameters of every
/// component are updated in every mode.
enum class Mode { kJoint, kPosition, kOrientation };

/// How the position and orientation likelihoods are combined in the assignment step.
enum class Combine {
  kProduct,  ///< p(c_i = j) ∝ n_j N(y_i | μ_j, S_j⁻¹) f(q_i | m_j, κ_j): the joint model (default)
  kThesis,   ///< thesis §3.2: each likelihood (× n_j) normalised over the candidates, mixed 0.5/0.5
};

/// What fills the density's `components`.
enum class Summary {
  kFinal,   ///< the final state of the best chain (the thesis's choice)
  kBinder,  ///< the partition of least Binder loss among the sampled ones (Dahl 2006), refitted
};

/// The moves of a chain (docs/fitting.md).
enum class Moves {
  kSplitMerge,  ///< split–merge moves, a restricted data-parallel sweep, component and hyperparameter draws
  kGibbs,       ///< single-site Gibbs (Neal 2000 alg. 8 with ReUse auxiliary components)
  kSplitMergePeel,  ///< kSplitMerge with a peel move after every split–merge move (Chain::peel)
};

inline std::string_view to_string(Moves m) {
  return m == Moves::kSplitMerge ? "split-merge" : (m == Moves::kGibbs ? "gibbs" : "split-merge-peel");
}

/// When a split–merge chain adds singleton births and deaths (Chain::singleton_moves; docs/fitting.md).
enum class Singletons {
  kAuto,  ///< off until a check of the stopping rule at FitOptions::kSingletonsAfter iterations or later fails, then on
  kOn,    ///< from the first iteration
  kOff,   ///< never
};

inline std::string_view to_string(Singletons s) {
  return s == Singletons::kAuto ? "auto" : (s == Singletons::kOn ? "on" : "off");
}
/// "auto", "on" or "off".
/// @throws InvalidArgument naming `option`.
Singletons singletons_from_string(std::string_view s, std::string_view option = "singletons");

inline std::string_view to_string(Mode m) {
  return m == Mode::kJoint ? "joint" : (m == Mode::kPosition ? "position" : "orientation");
}
inline std::string_view to_string(Combine c) { return c == Combine::kProduct ? "product" : "thesis"; }
inline std::string_view to_string(Summary s) { return s == Summary::kFinal ? "final" : "binder"; }

/// Parse the names above.
/// @throws InvalidArgument for an unknown name.
Mode mode_from_string(std::string_view s);
Combine combine_from_string(std::string_view s);
Summary summary_from_string(std::string_view s);
Moves moves_from_string(std::string_view s);

/// Parses an iteration count as given on a command line: "auto" (std::nullopt) or a positive integer.
/// @throws InvalidArgument naming `option` otherwise.
std::optional<int> parse_iterations(const std::string& text, const char* option = "--iterations");

/// Parses a minimum weight as given on a command line: "auto" (std::nullopt) or a number in [0, 1).
/// @throws InvalidArgument naming `option` otherwise.
std::optional<double> parse_min_weight(const std::string& text, const char* option = "--min-weight");

/// Every setting of a fit. Defaults are the ones chosen by validation (docs/validation.md).
struct FitOptions {
  Mode mode = Mode::kJoint;
  Combine combine = Combine::kProduct;
  /// std::nullopt: split–merge for the joint posterior (mode joint, combine product), gibbs for
  /// the thesis's variants, which split–merge does not sample (resolved by moves_or_default()).
  std::optional<Moves> moves;
  density::OrientationModel orientation_model = density::OrientationModel::kAntipodalVmf;
  /// Fixed iteration count per chain; std::nullopt = "auto": stop when split-R̂ < rhat_target.
  std::optional<int> iterations;
  /// auto: never stop before; 0 = the moves' default (min_iterations_or_default()).
  int min_iterations = 0;
  int max_iterations = 20000;   ///< auto: never run past
  /// auto: R̂ checked at multiples of this; 0 = the moves' default (check_every_or_default()).
  int check_every = 0;
  double rhat_target = 1.01;    ///< auto: R̂ of K, log-posterior and α must all be below
  double min_ess = 100.0;       ///< auto: and their bulk ESS at least this
  /// Burn-in per chain; std::nullopt = half of the iterations run.
  std::optional<int> burn_in;
  int chains = 4;
  int threads = 1;  ///< the result does not depend on it
  std::uint64_t seed = 1;
  /// The largest a of the κ prior validate() accepts (--kappa-prior).
  static constexpr double kMaxKappaPriorA = 1e6;
  double kappa_prior_a = 1.0;   ///< κ prior ∝ C₄(κ)^a e^{bκ}, a > b > 0, a <= kMaxKappaPriorA
  double kappa_prior_b = 0.99;
  /// Prior of every component's mean orientation (--mean-prior): uniform, or the thesis's vMF at
  /// the ML direction and concentration of all quaternions.
  MeanPrior mean_prior = MeanPrior::kUniform;
  int auxiliary = 3;            ///< m of Neal's algorithm 8
  /// Split–merge moves only: n singleton births and deaths per iteration after the single-point
  /// updates (Chain::singleton_moves, --singletons; docs/fitting.md). Under kAuto (the default)
  /// they start once a check of the stopping rule at kSingletonsAfter iterations or later fails,
  /// and the draws before are discarded (also under an explicit burn_in); that needs --iterations
  /// auto, so with a fixed count, or under gibbs, kAuto is off.
  Singletons singletons = Singletons::kAuto;
  static constexpr int kSingletonsAfter = 1000;
  /// Moves::kSplitMerge only: a peel move after every split–merge move, restricted to broad
  /// components (κ < Chain::kBroadKappa, at least Chain::kBroadMinPoints points): the way out of a
  /// component of near-uniform orientation holding several grasp families (docs/fitting.md,
  /// "Broad peels"; --no-broad-peels).
  bool broad_peels = true;
  /// kAuto switches only if this many iterations remain before the cap, and a check after the
  /// switch needs this many draws after it (whatever min_iterations).
  static constexpr int kSingletonsMinDraws = 100;
  /// Components each chain starts from (k-means++ seeds, GibbsSampler::initialize(g, k)); 1 = all
  /// points in one component (Rasmussen 2000).
  int initial_clusters = 1;
  /// Summary: components lighter than this are dropped; std::nullopt ("auto", the default): the
  /// lightest are dropped as long as together they hold at most 5 % of the points, each under
  /// half the size-biased mean size and, unless of fewer than 13 points, under half the lightest kept (kept_components, summary.hpp).
  std::optional<double> min_weight;
  /// Binder by default: its components are refitted by maximum likelihood to the consensus
  /// partition, so they carry no single-draw noise (docs/validation.md). Above max_binder_points
  /// the fit falls back to `final` and says so in its record.
  Summary summary = Summary::kBinder;
  int max_binder_points = 4000; ///< the Binder summary needs an n×n similarity matrix
  int max_stored_partitions = 400;  ///< per chain, for the Binder summary (thinned evenly)

  Moves moves_or_default() const;
  /// broad_peels under the move set they apply to (Moves::kSplitMerge).
  bool broad_peels_on() const { return broad_peels && moves_or_default() == Moves::kSplitMerge; }
  /// min_iterations if set, else 400 under gibbs, 100 under split–merge, at most max_iterations.
  int min_iterations_or_default() const;
  /// 100 under gibbs, 50 under split–merge.
  int check_every_or_default() const;

  /// @throws InvalidArgument "garrt::dpmm::FitOptions: <field>: ..." naming the field that is out of
  ///         range (kappa_prior for kappa_prior_a and kappa_prior_b), e.g. "garrt::dpmm::FitOptions:
  ///         burn_in: must be >= 0, got -1"; garrt-fit reports them under its option names.
  void validate() const;
};

}  // namespace garrt::dpmm
