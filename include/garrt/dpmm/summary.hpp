#pragma once
/// @file
/// From chains to one density: the final state of the best chain (thesis), or the sampled
/// partition of least Binder loss against the posterior similarity matrix (Dahl 2006, "Model-based
/// clustering for expression data via a Dirichlet process mixture model") with its components
/// refitted by maximum likelihood.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/state.hpp"

namespace garrt::dpmm {

/// --min-weight auto: the lightest components are dropped as long as together they hold at most
/// this share of the points ...
inline constexpr double kAutoDropMass = 0.05;
/// ... and each holds fewer than this share of the size-biased mean size Σ n_j² / Σ n_j (the size
/// of the component an average point is in): of 30 equal clusters none is dropped.
inline constexpr double kAutoDropRelative = 0.5;
/// ... and each holds under this share of the lightest component kept: a component is dropped only
/// when it is much lighter than every one kept (of three rim families of 4.98 %, 5.3 % and 5.5 % of a
/// map none is dropped, where the rules above alone dropped one of the three).
inline constexpr double kAutoDropGap = 0.5;
/// ... where the component has at least this many points, as many as a component has parameters
/// (mean 3, covariance 6, direction 3, κ 1): smaller ones, which estimate nothing, are dropped
/// within the 5 % whatever their neighbours' sizes (many alike micro-components).
inline constexpr int kAutoDropTinyPoints = 13;

/// Which components of sizes `counts` a density keeps (1) or drops (0). With a min_weight, those of
/// n_j ≥ min_weight · n (n = Σ counts); without (auto), every one but the lightest whose sizes sum to
/// at most kAutoDropMass · n, each under kAutoDropRelative of the size-biased mean size (ties: the
/// later one first) and, unless it has fewer than kAutoDropTinyPoints, under kAutoDropGap of the
/// lightest one kept. Empty ones are dropped; the largest is always kept.
std::vector<char> kept_components(const std::vector<int>& counts, std::optional<double> min_weight);

/// A density plus, for every data point, the index of its component in that density (−1 when
/// the component was dropped under min_weight, kept_components()).
struct Summarised {
  density::Mixture mixture;
  std::vector<int> labels;
  int dropped = 0;  ///< components dropped under min_weight
};

/// The density of one chain state: the components kept_components() keeps, weight n_j (renormalised),
/// mean μ_j + μ_y, covariance S_j⁻¹, orientation m_j (w ≥ 0 under the antipodal model), κ_j.
Summarised summarise_state(const ChainState& st, const FitData& data, density::OrientationModel model,
                           std::optional<double> min_weight, const std::string& units);

/// Maximum-likelihood components of a partition (labels 0..K−1): weight n_j/n, sample mean and
/// covariance (floored to stay positive definite), orientation mean the principal eigenvector of
/// Σ q qᵀ (antipodal) or the normalised resultant (vMF), κ from the mean resultant length of the
/// sign-aligned quaternions. Clusters kept_components() drops are dropped.
Summarised refit_partition(const std::vector<int>& labels, const FitData& data, density::OrientationModel model,
                           std::optional<double> min_weight, const std::string& units);

/// Index of the partition of least Binder loss Σ_{i<j} (δ_ij − π_ij)² among `partitions`, where
/// π is their own posterior similarity matrix (Dahl 2006). O(n²) memory (float).
std::size_t least_binder_loss(const std::vector<std::vector<std::int32_t>>& partitions, std::size_t n);

}  // namespace garrt::dpmm
