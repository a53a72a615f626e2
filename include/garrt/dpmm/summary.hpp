#pragma once
/// @file
/// From chains to one density: the final state of the best chain (thesis), or the sampled
/// partition of least Binder loss against the posterior similarity matrix (Dahl 2006, "Model-based
/// clustering for expression data via a Dirichlet process mixture model") with its components
/// refitted by maximum likelihood.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/state.hpp"

namespace garrt::dpmm {

/// A density plus, for every data point, the index of its component in that density (−1 when
/// the component was dropped for weighing less than min_weight).
struct Summarised {
  density::Mixture mixture;
  std::vector<int> labels;
  int dropped = 0;  ///< components dropped by min_weight
};

/// The density of one chain state: components with n_j ≥ min_weight · n, weight n_j (renormalised),
/// mean μ_j + μ_y, covariance S_j⁻¹, orientation m_j (w ≥ 0 under the antipodal model), κ_j.
Summarised summarise_state(const ChainState& st, const FitData& data, density::OrientationModel model,
                           double min_weight, const std::string& units);

/// Maximum-likelihood components of a partition (labels 0..K−1): weight n_j/n, sample mean and
/// covariance (floored to stay positive definite), orientation mean the principal eigenvector of
/// Σ q qᵀ (antipodal) or the normalised resultant (vMF), κ from the mean resultant length of the
/// sign-aligned quaternions. Clusters under min_weight are dropped.
Summarised refit_partition(const std::vector<int>& labels, const FitData& data, density::OrientationModel model,
                           double min_weight, const std::string& units);

/// Index of the partition of least Binder loss Σ_{i<j} (δ_ij − π_ij)² among `partitions`, where
/// π is their own posterior similarity matrix (Dahl 2006). O(n²) memory (float).
std::size_t least_binder_loss(const std::vector<std::vector<std::int32_t>>& partitions, std::size_t n);

}  // namespace garrt::dpmm
