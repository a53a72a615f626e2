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

/// @throws InvalidArgument for an unknown name.
inline Mode mode_from_string(std::string_view s) {
  if (s == "joint") return Mode::kJoint;
  if (s == "position") return Mode::kPosition;
  if (s == "orientation") return Mode::kOrientation;
  throw InvalidArgument(garrt::detail::concat("mode must be joint, position or orientation, got '", s, "'"));
}
inline Combine combine_from_string(std::string_view s) {
  if (s == "product") return Combine::kProduct;
  if (s == "thesis") return Combine::kThesis;
  throw InvalidArgument(garrt::detail::concat("combine must be product or thesis, got '", s, "'"));
}
inline Summary summary_from_string(std::string_view s) {
  if (s == "final") return Summary::kFinal;
  if (s == "binder") return Summary::kBinder;
  throw InvalidArgument(garrt::detail::concat("summary must be final or binder, got '", s, "'"));
}

/// Parses an iteration count as given on a command line: "auto" (std::nullopt) or a positive integer.
/// @throws InvalidArgument naming `option` otherwise.
inline std::optional<int> parse_iterations(const std::string& text, const char* option = "--iterations") {
  if (text == "auto") return std::nullopt;
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  check_arg(used == text.size() && n > 0, option, "expected a positive number or auto, got '", text, "'");
  return n;
}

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
  void validate() const {
    const char* w = "garrt::dpmm::FitOptions";
    if (iterations) check_arg(*iterations >= 1, w, "iterations must be >= 1");
    check_arg(min_iterations >= 1 && max_iterations >= min_iterations, w, "need 1 <= min_iterations <= max_iterations");
    check_arg(check_every >= 1, w, "check_every must be >= 1");
    check_arg(rhat_target > 1.0, w, "rhat_target must be > 1");
    if (burn_in) check_arg(*burn_in >= 0, w, "burn-in must be >= 0");
    if (burn_in && iterations) check_arg(*burn_in < *iterations, w, "burn-in must be smaller than iterations");
    check_arg(chains >= 1 && chains <= 64, w, "chains must be in [1, 64]");
    check_arg(threads >= 1, w, "threads must be >= 1");
    check_arg(kappa_prior_a > kappa_prior_b && kappa_prior_b > 0.0, w,
              "kappa prior needs a > b > 0 (it is improper otherwise), got a = ", kappa_prior_a, ", b = ", kappa_prior_b);
    check_arg(auxiliary >= 1 && auxiliary <= 50, w, "auxiliary components must be in [1, 50]");
    check_arg(initial_clusters >= 1, w, "initial clusters must be >= 1");
    check_arg(min_weight >= 0.0 && min_weight < 1.0, w, "min-weight must be in [0, 1)");
    check_arg(max_stored_partitions >= 1, w, "max_stored_partitions must be >= 1");
  }
};

}  // namespace garrt::dpmm
