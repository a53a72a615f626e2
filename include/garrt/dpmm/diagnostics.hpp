#pragma once
/// @file
/// Convergence diagnostics across chains: rank-normalised split-R̂ (bulk and folded, the larger
/// reported) and bulk effective sample size (Vehtari, Gelman, Simpson, Carpenter & Bürkner 2021,
/// "Rank-normalization, folding, and localization: an improved R̂", Bayesian Analysis 16(2)).

#include <vector>

#include "garrt/error.hpp"

namespace garrt::dpmm {

/// Rank-normalised split-R̂: max of the bulk and the folded (|x − median|) versions. Chains must
/// have equal length ≥ 4. A quantity that is constant across every draw of every chain has R̂ = 1.
/// @throws InvalidArgument for fewer than 4 draws or unequal chain lengths.
double split_rhat(const std::vector<std::vector<double>>& chains);

/// Bulk effective sample size of the rank-normalised split chains, with Geyer's initial monotone
/// sequence estimator of the integrated autocorrelation time. Constant draws give the draw count.
double bulk_ess(const std::vector<std::vector<double>>& chains);

}  // namespace garrt::dpmm
