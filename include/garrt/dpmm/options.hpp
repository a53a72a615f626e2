#pragma once
/// @file
/// Settings of the Dirichlet-process Gaussian × vMF fit (garrt-fit's options, as a plain struct).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "garrt/density/mixture.hpp"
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

/// Parses an iteration count as given on a command line: "auto" (std::nullopt) or a positive integer.
/// @throws InvalidArgument naming `option` otherwise.
std::optional<int> parse_iterations(const std::string& text, const char* option = "--iterations");

/// Every setting of a fit. Defaults are the ones chosen by validation (docs/validation.md).
struct FitOptions {
  Mode mode = Mode::kJoint;
  Combine combine = Combine::kProduct;
  density::OrientationModel orientation_model = density::OrientationModel::kAntipodalVmf;
  /// Fixed iteration count per chain; std::nullopt = "auto": stop when split-R̂ < rhat_target.
  std::optional<int> iterations;
  int min_iterations = 400;     ///< auto: never stop before
  int max_iterations = 20000;   ///< auto: never run past
  int check_every = 100;        ///< auto: R̂ checked at multiples of this
  double rhat_target = 1.01;    ///< auto: R̂ of K, log-posterior and α must all be below
  /// Burn-in per chain; std::nullopt = half of the iterations run.
  std::optional<int> burn_in;
  int chains = 4;
  int threads = 1;  ///< the result does not depend on it
  std::uint64_t seed = 1;
  double kappa_prior_a = 1.0;   ///< κ prior ∝ C₄(κ)^a e^{bκ}, a > b > 0
  double kappa_prior_b = 0.99;
  int auxiliary = 3;            ///< m of Neal's algorithm 8
  /// Components each chain starts from (k-means++ seeds, GibbsSampler::initialize(g, k)); 1 = all
  /// points in one component (Rasmussen 2000).
  int initial_clusters = 1;
  double min_weight = 0.05;     ///< summary: components lighter than this are dropped
  /// Binder by default: its components are refitted by maximum likelihood to the consensus
  /// partition, so they carry no single-draw noise (docs/validation.md). Above max_binder_points
  /// the fit falls back to `final` and says so in its record.
  Summary summary = Summary::kBinder;
  int max_binder_points = 4000; ///< the Binder summary needs an n×n similarity matrix
  int max_stored_partitions = 400;  ///< per chain, for the Binder summary (thinned evenly)

  /// @throws InvalidArgument naming the option that is out of range.
  void validate() const;
};

}  // namespace garrt::dpmm
