#pragma once
/// @file
/// Gaussian mixtures with full covariances fitted by expectation–maximisation, with k-means++
/// initialisation, restarts and BIC model selection (Dempster, Laird & Rubin 1977; Arthur &
/// Vassilvitskii 2007; Schwarz 1978). The GR-RRT baseline's goal model (Reshef et al. 2014) is a
/// 6-D mixture of this kind; the code takes any dimension D.
///
/// Conventions (those of sklearn.mixture.GaussianMixture with covariance_type='full', against
/// which the tests check): responsibilities in log space with log-sum-exp; the regularisation is
/// added to the diagonal of every covariance at every M-step; the component counts n_k get
/// 10·ε added so an emptied component stays finite; convergence when the mean log-likelihood per
/// point changes by less than the tolerance; BIC = −2 log L + p ln n with
/// p = (K − 1) + K·D + K·D(D + 1)/2.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::density {

/// Options of fit_gmm_em() and fit_gmm_bic().
struct GmmEmOptions {
  int max_components = 10;                  ///< fit_gmm_bic(): K = 1..max_components (at most n)
  int restarts = 3;                         ///< initialisations per K; the best log-likelihood is kept
  int max_iterations = 500;                 ///< EM iterations (M-steps) per initialisation
  double tolerance = 1e-6;                  ///< stop when |Δ log L| / n < tolerance
  double covariance_regularisation = 1e-6;  ///< added to every covariance diagonal (data units²)
  std::uint64_t seed = 1;                   ///< restart r of K uses stats::make_engine(seed, 1000·K + r)
  int threads = 1;                          ///< fit_gmm_bic(): fits of different K in parallel (0: all cores);
                                            ///< the result does not depend on it
};

/// A fitted mixture Σ_k w_k N(μ_k, Σ_k) and how the fit went.
struct GaussianMixtureFit {
  std::vector<double> weights;               ///< sum to 1
  std::vector<Eigen::VectorXd> means;        ///< D each
  std::vector<Eigen::MatrixXd> covariances;  ///< D × D, symmetric positive definite
  double log_likelihood = 0;                 ///< total over the data, at the returned parameters
  double bic = 0;                            ///< −2 log L + p ln n
  std::vector<double> bic_by_k;              ///< fit_gmm_bic(): BIC of K = 1, 2, ...; else empty
  int iterations = 0;                        ///< EM iterations of the kept initialisation
  bool converged = false;                    ///< the kept initialisation met the tolerance

  /// Number of components K.
  int components() const { return static_cast<int>(weights.size()); }
  /// Dimension D (0 when empty).
  int dimension() const { return means.empty() ? 0 : static_cast<int>(means.front().size()); }

  /// A draw: a component by weight, then μ + L z (Σ = L Lᵀ, z standard normal).
  /// @param component if not null, receives the component index.
  template <class URBG>
  Eigen::VectorXd sample(URBG& g, std::size_t* component = nullptr) const;

  /// log Σ_k w_k N(x | μ_k, Σ_k), by log-sum-exp.
  /// @throws InvalidArgument if x has the wrong size or a covariance is not positive definite.
  double log_pdf(const Eigen::VectorXd& x) const;
};

/// Number of free parameters of a K-component, D-dimensional full-covariance mixture.
double gmm_parameter_count(int components, int dimension);

/// Fits a K-component full-covariance mixture by EM: `restarts` k-means++ initialisations, each
/// run to convergence or max_iterations; returns the one of greatest log-likelihood, with its BIC.
/// @param data n × D, one point per row.
/// @throws InvalidArgument if data are empty or not finite, components is not in [1, n], or an
///         option is out of range.
GaussianMixtureFit fit_gmm_em(const Eigen::MatrixXd& data, int components, const GmmEmOptions& options);

/// Fits K = 1..min(max_components, n) by fit_gmm_em() and returns the fit of least BIC, with
/// bic_by_k holding the BIC of every K.
/// @throws InvalidArgument as fit_gmm_em(), or if max_components < 1.
GaussianMixtureFit fit_gmm_bic(const Eigen::MatrixXd& data, const GmmEmOptions& options);

template <class URBG>
Eigen::VectorXd GaussianMixtureFit::sample(URBG& g, std::size_t* component) const {
  check_arg(!weights.empty(), "garrt::density::GaussianMixtureFit::sample", "the mixture has no components");
  double total = 0.0;
  for (double w : weights) total += w;
  double u = stats::uniform01(g) * total;
  std::size_t j = weights.size() - 1;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    u -= weights[i];
    if (u < 0.0) {
      j = i;
      break;
    }
  }
  if (component != nullptr) *component = j;
  const Eigen::LLT<Eigen::MatrixXd> llt(covariances[j]);
  check_arg(llt.info() == Eigen::Success, "garrt::density::GaussianMixtureFit::sample",
            "covariance ", j, " is not positive definite");
  const Eigen::Index d = means[j].size();
  Eigen::VectorXd z(d);
  stats::standard_normals(g, z, static_cast<int>(d));
  return means[j] + llt.matrixL() * z;
}

}  // namespace garrt::density
