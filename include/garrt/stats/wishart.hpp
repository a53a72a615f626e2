#pragma once
/// @file
/// Wishart distribution W(k, V): k degrees of freedom, scale V, mean kV.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

#include "garrt/error.hpp"
#include "garrt/stats/gamma.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::stats {

/// log Γ_D(a), the multivariate gamma function.
inline double log_multivariate_gamma(int d, double a) {
  double s = 0.25 * d * (d - 1) * kLogPi;
  for (int j = 0; j < d; ++j) s += log_gamma(a - 0.5 * j);
  return s;
}

/// W(k, V) on D×D symmetric positive-definite matrices, density
/// |X|^{(k−D−1)/2} e^{−tr(V⁻¹X)/2} / (2^{kD/2} |V|^{k/2} Γ_D(k/2)); mean kV,
/// Var(X_ij) = k (V_ij² + V_ii V_jj).
template <int D>
class Wishart {
 public:
  using Matrix = Eigen::Matrix<double, D, D>;

  /// @throws InvalidArgument unless dof > D − 1 and V is symmetric positive definite.
  Wishart(double dof, const Matrix& scale) : dof_(dof), scale_(0.5 * (scale + scale.transpose())) {
    check_arg(std::isfinite(dof) && dof > D - 1, "garrt::stats::Wishart", "dof must exceed D - 1 = ", D - 1, ", got ",
              dof);
    check_arg(scale.allFinite(), "garrt::stats::Wishart", "scale is not finite");
    Eigen::LLT<Matrix> llt(scale_);
    check_arg(llt.info() == Eigen::Success, "garrt::stats::Wishart", "scale is not positive definite");
    chol_ = llt.matrixL();
    scale_inv_ = llt.solve(Matrix::Identity());
    const double log_det_v = 2.0 * chol_.diagonal().array().log().sum();
    log_norm_ = -0.5 * dof_ * D * kLog2 - 0.5 * dof_ * log_det_v - log_multivariate_gamma(D, 0.5 * dof_);
  }

  double dof() const { return dof_; }
  const Matrix& scale() const { return scale_; }
  Matrix mean() const { return dof_ * scale_; }

  /// log density at a symmetric positive-definite X (−∞ if X is not positive definite).
  double log_pdf(const Matrix& x) const {
    Eigen::LLT<Matrix> llt(x);
    if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
    const double log_det_x = 2.0 * Matrix(llt.matrixL()).diagonal().array().log().sum();
    return log_norm_ + 0.5 * (dof_ - D - 1) * log_det_x - 0.5 * (scale_inv_ * x).trace();
  }

  /// Bartlett decomposition: X = L A Aᵀ Lᵀ, A lower triangular with A_ii² ~ χ²(k − i)
  /// (i = 0..D−1) and A_ij ~ N(0, 1) below the diagonal.
  template <class URBG>
  Matrix sample(URBG& g) const {
    Matrix a = Matrix::Zero();
    for (int i = 0; i < D; ++i) {
      a(i, i) = std::sqrt(Gamma(0.5 * (dof_ - i), 2.0).sample(g));
      for (int j = 0; j < i; ++j) a(i, j) = standard_normal(g);
    }
    const Matrix la = chol_ * a.template triangularView<Eigen::Lower>();
    return la * la.transpose();
  }

 private:
  double dof_;
  Matrix scale_, chol_, scale_inv_;
  double log_norm_ = 0.0;
};

}  // namespace garrt::stats
