#include "garrt/dpmm/options.hpp"

#include "garrt/dpmm/priors.hpp"

#include <algorithm>
#include <exception>

#include "garrt/error.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::dpmm {

Mode mode_from_string(std::string_view s) {
  if (s == "joint") return Mode::kJoint;
  if (s == "position") return Mode::kPosition;
  if (s == "orientation") return Mode::kOrientation;
  throw InvalidArgument(garrt::detail::concat("--mode: must be joint, position or orientation, got '", s, "'"));
}

Combine combine_from_string(std::string_view s) {
  if (s == "product") return Combine::kProduct;
  if (s == "thesis") return Combine::kThesis;
  throw InvalidArgument(garrt::detail::concat("--combine: must be product or thesis, got '", s, "'"));
}

Summary summary_from_string(std::string_view s) {
  if (s == "final") return Summary::kFinal;
  if (s == "binder") return Summary::kBinder;
  throw InvalidArgument(garrt::detail::concat("--summary: must be final or binder, got '", s, "'"));
}

Moves moves_from_string(std::string_view s) {
  if (s == "split-merge") return Moves::kSplitMerge;
  if (s == "gibbs") return Moves::kGibbs;
  if (s == "split-merge-peel") return Moves::kSplitMergePeel;
  throw InvalidArgument(garrt::detail::concat("--moves: must be split-merge, split-merge-peel or gibbs, got '", s, "'"));
}

Singletons singletons_from_string(std::string_view s, std::string_view option) {
  if (s == "auto") return Singletons::kAuto;
  if (s == "on") return Singletons::kOn;
  if (s == "off") return Singletons::kOff;
  throw InvalidArgument(garrt::detail::concat(option, " must be auto, on or off, got '", s, "'"));
}

Moves FitOptions::moves_or_default() const {
  if (moves) return *moves;
  return mode == Mode::kJoint && combine == Combine::kProduct ? Moves::kSplitMerge : Moves::kGibbs;
}

int FitOptions::min_iterations_or_default() const {
  if (min_iterations > 0) return min_iterations;
  // The default floor never exceeds the cap the user chose (--max-iterations 50 runs at most 50).
  return std::min(moves_or_default() == Moves::kGibbs ? 400 : 100, std::max(max_iterations, 1));
}

int FitOptions::check_every_or_default() const {
  if (check_every > 0) return check_every;
  return moves_or_default() == Moves::kGibbs ? 100 : 50;
}

std::optional<int> parse_iterations(const std::string& text, const char* option) {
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

std::optional<double> parse_min_weight(const std::string& text, const char* option) {
  if (text == "auto") return std::nullopt;
  // The CSV reader's strict number (std::stod threw for a subnormal such as 1e-310; no hexadecimal).
  double w = -1.0;
  bool whole = true;
  try {
    w = io::parse_double(text, option, 0, "");
  } catch (const ParseError&) {
    whole = false;
  }
  check_arg(whole && w >= 0.0 && w < 1.0, option, "expected auto or a number in [0, 1), got '", text, "'");
  return w;
}

namespace {

// The κ prior's part of FitOptions::validate().
void check_kappa_prior(const FitOptions& o, const char* w) {
  const double kappa_prior_a = o.kappa_prior_a, kappa_prior_b = o.kappa_prior_b;
  // The values as the user wrote them (shortest round trip: 4.7, not 4.7000000000000002).
  const std::string a = io::format_double(kappa_prior_a), b = io::format_double(kappa_prior_b);
  check_arg(kappa_prior_a > kappa_prior_b && kappa_prior_b > 0.0, w, "kappa_prior: needs a > b > 0 (the prior is ",
            "improper otherwise), got a = ", a, ", b = ", b);
  // C₄(κ)^a with a far above the data's n swamps the likelihood, and at a ~ 1e300 the κ conditional
  // (a + n) log C₄(κ) + … loses every digit: the slice sampler's shrinkage cannot terminate.
  check_arg(kappa_prior_a <= FitOptions::kMaxKappaPriorA, w, "kappa_prior: a must be at most ", io::format_double(FitOptions::kMaxKappaPriorA),
            " (got a = ", a, "); the thesis's is 5, the default 1");
  // The prior's mass lies near κ = (1.5a + 1)/(a − b) with a tail e^{−(a−b)κ}: a − b below
  // 1e-9 max(1, a) puts it beyond the κ ≤ 1e12 the samplers keep (1e-320,1e-321 put it at 1e320).
  check_arg(KappaPrior::sampleable(kappa_prior_a, kappa_prior_b), w,
            "kappa_prior: needs a - b >= 1e-9 max(1, a) (the prior's kappa would lie beyond 1e12, where the sampler ",
            "cannot go), got a = ", a, ", b = ", b);
}

}  // namespace

void FitOptions::validate() const {
  // "garrt::dpmm::FitOptions: <field>: ..." with the fields' names (garrt-fit names its options).
  const char* w = "garrt::dpmm::FitOptions";
  if (iterations) check_arg(*iterations >= 1, w, "iterations: must be >= 1, got ", *iterations);
  check_arg(max_iterations >= 1, w, "max_iterations: must be >= 1, got ", max_iterations);
  check_arg(min_iterations >= 0, w, "min_iterations: must be >= 0 (0: the move set's default), got ", min_iterations);
  check_arg(min_iterations <= max_iterations, w, "min_iterations: must not exceed max_iterations: got min_iterations ",
            min_iterations, " and max_iterations ", max_iterations, " (defaults: min_iterations ",
            moves_or_default() == Moves::kGibbs ? 400 : 100, " under moves ", to_string(moves_or_default()),
            ", lowered to max_iterations when that is smaller; max_iterations 20000)");
  check_arg(check_every >= 0, w, "check_every: must be >= 0 (0: the move set's default), got ", check_every);
  check_arg(min_ess >= 0.0, w, "min_ess: must be >= 0, got ", min_ess);
  if (moves && *moves != Moves::kGibbs) {
    check_arg(mode == Mode::kJoint && combine == Combine::kProduct, w, "moves: ", to_string(*moves),
              " samples the joint posterior; mode position|orientation and combine thesis need moves gibbs");
  }
  check_arg(singletons != Singletons::kOn || moves_or_default() != Moves::kGibbs, w,
            "singletons: on needs the split-merge sampler (moves split-merge or split-merge-peel), not moves gibbs");
  check_arg(rhat_target > 1.0, w, "rhat_target: must be > 1, got ", rhat_target);
  if (burn_in) check_arg(*burn_in >= 0, w, "burn_in: must be >= 0, got ", *burn_in);
  if (burn_in && iterations)
    check_arg(*burn_in < *iterations, w, "burn_in: must be smaller than iterations: got burn_in ", *burn_in,
              " and iterations ", *iterations);
  check_arg(chains >= 1 && chains <= 64, w, "chains: must be in [1, 64], got ", chains);
  check_arg(threads >= 1, w, "threads: must be >= 1, got ", threads);
  check_kappa_prior(*this, w);
  check_arg(auxiliary >= 1 && auxiliary <= 50, w, "auxiliary: must be in [1, 50], got ", auxiliary);
  check_arg(initial_clusters >= 1, w, "initial_clusters: must be >= 1, got ", initial_clusters);
  if (min_weight) check_arg(*min_weight >= 0.0 && *min_weight < 1.0, w, "min_weight: must be auto or in [0, 1), got ", *min_weight);
  check_arg(max_stored_partitions >= 1, w, "max_stored_partitions: must be >= 1, got ", max_stored_partitions);
}

}  // namespace garrt::dpmm
