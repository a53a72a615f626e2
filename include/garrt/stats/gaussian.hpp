#pragma once
/// @file
/// Multivariate normal distribution of fixed dimension, Cholesky based.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::stats {

/// N(μ, Σ) on R^D. Keeps L (Σ = L Lᵀ), L⁻¹ and the log normaliser, so log_kernel is one
/// triangular product.
template <int D>
class MultivariateNormal {
 public:
  using Vector = Eigen::Matrix<double, D, 1>;
  using Matrix = Eigen::Matrix<double, D, D>;

  /// @param mean μ (finite)
  /// @param covariance Σ, symmetric (to 1e-9 relative) and positive definite
  /// @throws InvalidArgument otherwise.
  MultivariateNormal(const Vector& mean, const Matrix& covariance) : mean_(mean), covariance_(covariance) {
    check_arg(mean.allFinite(), "garrt::stats::MultivariateNormal", "mean is not finite");
    check_arg(covariance.allFinite(), "garrt::stats::MultivariateNormal", "covariance is not finite");
    const double scale = covariance.cwiseAbs().maxCoeff();
    check_arg((covariance - covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale,
              "garrt::stats::MultivariateNormal", "covariance is not symmetric");
    covariance_ = 0.5 * covariance + 0.5 * covariance.transpose();  // (a + b)/2 would overflow near 1e308
    Eigen::LLT<Matrix> llt(covariance_);
    check_arg(llt.info() == Eigen::Success && (llt.matrixL().toDenseMatrix().diagonal().array() > 0.0).all(),
              "garrt::stats::MultivariateNormal", "covariance is not positive definite");
    chol_ = llt.matrixL();
    chol_inv_ = chol_.template triangularView<Eigen::Lower>().solve(Matrix::Identity());
    log_norm_ = -0.5 * D * kLog2Pi - chol_.diagonal().array().log().sum();
  }

  /// From mean and precision S = Σ⁻¹ (the Gibbs sampler's parameterisation).
  /// @throws InvalidArgument if S is not symmetric positive definite.
  static MultivariateNormal from_precision(const Vector& mean, const Matrix& precision) {
    Eigen::LLT<Matrix> llt(0.5 * (precision + precision.transpose()));
    check_arg(llt.info() == Eigen::Success, "garrt::stats::MultivariateNormal::from_precision",
              "precision is not positive definite");
    return MultivariateNormal(mean, llt.solve(Matrix::Identity()));
  }

  const Vector& mean() const { return mean_; }
  const Matrix& covariance() const { return covariance_; }
  /// Lower Cholesky factor L of Σ.
  const Matrix& cholesky() const { return chol_; }
  double log_normalizer() const { return log_norm_; }

  /// Squared Mahalanobis distance (x − μ)ᵀ Σ⁻¹ (x − μ).
  double mahalanobis_squared(const Vector& x) const {
    const Vector z = chol_inv_.template triangularView<Eigen::Lower>() * (x - mean_);
    return z.squaredNorm();
  }
  /// Unnormalised log density −½ (x − μ)ᵀ Σ⁻¹ (x − μ).
  double log_kernel(const Vector& x) const { return -0.5 * mahalanobis_squared(x); }
  double log_pdf(const Vector& x) const { return log_norm_ + log_kernel(x); }

  /// μ + L z with z standard normal.
  template <class URBG>
  Vector sample(URBG& g) const {
    Vector z;
    standard_normals(g, z, D);
    return mean_ + chol_.template triangularView<Eigen::Lower>() * z;
  }

 private:
  Vector mean_;
  Matrix covariance_, chol_, chol_inv_;
  double log_norm_ = 0.0;
};

}  // namespace garrt::stats
