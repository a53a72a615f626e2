#pragma once
/// @file
/// The fit facade: C chains of the Gibbs sampler on threads, stopping after N iterations or when
/// rank-normalised split-R̂ < 1.01 for K, the log-posterior and α; then the summary density and a
/// JSON record of everything needed to repeat and judge the fit.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/options.hpp"
#include "garrt/dpmm/summary.hpp"
#include "garrt/geometry/pose.hpp"

namespace garrt::dpmm {

/// One row of the trace: a chain's state after an iteration.
struct TraceRow {
  int iteration = 0;
  int chain = 0;
  int k = 0;
  int k_above = 0;  ///< components a density of this state keeps under min_weight (kept_components)
  double alpha = 0.0;
  double beta = 0.0;  ///< the precisions' Wishart degrees of freedom (Hyper::beta)
  double log_likelihood = 0.0;
  double log_posterior = 0.0;
  double seconds = 0.0;  ///< since the chain started
};

/// Called from the calling thread after every block of iterations.
struct Progress {
  int iteration;      ///< iterations done per chain
  int max_iteration;  ///< the cap (the fixed count, or max_iterations under auto)
  int k;              ///< K of chain 0
  double log_posterior;  ///< of chain 0
  double seconds;
  std::vector<int> k_per_chain;  ///< K of every chain
  double rhat;  ///< the largest split-R̂ of K, log-posterior and α at this check (NaN: not checked yet)
};
using ProgressCallback = std::function<void(const Progress&)>;

/// What a fit returns.
struct FitResult {
  Summarised summary;           ///< the density and each point's component in it
  nlohmann::json record;        ///< settings, seed, iterations, timings, R̂/ESS, posterior of K
  std::vector<TraceRow> trace;  ///< every iteration of every chain
  bool converged = true;        ///< R̂ of K, log-posterior and α below target at the end of the run
  int iterations = 0;           ///< per chain
  int burn_in = 0;
  double seconds = 0.0;
  /// After which iteration the chains ran singleton moves (0: from the start, FitOptions::singletons
  /// kOn; std::nullopt: never); the draws before it are burn-in.
  std::optional<int> singletons_from;
};

/// Fits the DP Gaussian × vMF mixture to poses (units carried into the density).
///
/// C = opt.chains chains of GibbsSampler, chain c seeded with make_engine(seed, c), run in blocks on
/// min(threads, chains) threads (the result does not depend on the thread count). With a fixed
/// iteration count the chains run that long; under "auto" they stop at the first multiple of
/// check_every ≥ min_iterations at which the rank-normalised split-R̂ of K, the log-posterior and α
/// over the second half of the draws are all below rhat_target, or at max_iterations. Under
/// Singletons::kAuto the first failed check at FitOptions::kSingletonsAfter iterations or later
/// turns singleton moves on in every chain, and from then on the checks and the burn-in use only
/// the draws after it (FitResult::singletons_from). The best chain
/// (highest mean log-posterior after burn-in) gives the `final` summary; the Binder summary takes
/// the stored partition of least Binder loss over all chains after burn-in and refits it.
/// @throws InvalidArgument for invalid options or data; NumericalError when a chain fails in
///         floating point.
FitResult fit(const std::vector<geometry::Pose>& poses, const FitOptions& opt, const std::string& units = "cm",
              const ProgressCallback& progress = {});

}  // namespace garrt::dpmm
