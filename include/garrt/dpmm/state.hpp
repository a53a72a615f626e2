#pragma once
/// @file
/// The sampler's state: per component the sufficient statistics (n, Σy, Σyyᵀ, Σ s q) and the
/// parameters (μ, S, m, κ) with the caches the assignment sweep needs; the hyperparameters; and
/// per point the assignment c_i and the latent quaternion sign s_i.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "garrt/stats/bessel.hpp"
#include "garrt/stats/special.hpp"

namespace garrt::dpmm {

/// Sufficient statistics of the points assigned to a component, updated incrementally.
struct ClusterStats {
  int n = 0;
  Eigen::Vector3d sum_y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_yy = Eigen::Matrix3d::Zero();
  Eigen::Vector4d sum_q = Eigen::Vector4d::Zero();  ///< Σ s_i q_i

  void add(const Eigen::Vector3d& y, const Eigen::Vector4d& sq) {
    ++n;
    sum_y += y;
    sum_yy.noalias() += y * y.transpose();
    sum_q += sq;
  }
  void remove(const Eigen::Vector3d& y, const Eigen::Vector4d& sq) {
    --n;
    sum_y -= y;
    sum_yy.noalias() -= y * y.transpose();
    sum_q -= sq;
  }
  /// Σ (y_i − μ)(y_i − μ)ᵀ.
  Eigen::Matrix3d scatter_about(const Eigen::Vector3d& mu) const {
    const Eigen::Matrix3d s = sum_yy - mu * sum_y.transpose() - sum_y * mu.transpose() + n * mu * mu.transpose();
    return 0.5 * (s + s.transpose());
  }
};

/// Parameters of one component, with what the hot loop needs precomputed: the upper Cholesky
/// factor U of the precision (S = UᵀU, so (y−μ)ᵀS(y−μ) = |U(y−μ)|²), the Gaussian log normaliser,
/// κm and log C₄(κ).
struct ClusterParams {
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  Eigen::Matrix3d precision = Eigen::Matrix3d::Identity();
  Eigen::Vector4d m = Eigen::Vector4d(1, 0, 0, 0);
  double kappa = 1.0;

  // caches
  Eigen::Matrix3d u = Eigen::Matrix3d::Identity();
  double log_norm_pos = 0.0;
  Eigen::Vector4d kappa_m = Eigen::Vector4d(1, 0, 0, 0);
  double log_norm_ori = 0.0;
  double log_det_precision = 0.0;

  /// Recomputes the caches after μ, S, m or κ changed. Returns false if S is not positive definite.
  bool refresh();
  /// refresh() for a Gibbs draw of S: an S that fails its Cholesky factorisation only through
  /// rounding (nearly singular) first gets the smallest ridge of inverse_spd() that makes it
  /// factorise (S is updated). Returns false if S is not finite or stays indefinite.
  bool refresh_definite();

 private:
  bool make_definite(Eigen::LLT<Eigen::Matrix3d>& llt);

 public:

  /// log N(y | μ, S⁻¹).
  double log_lik_position(const Eigen::Vector3d& y) const {
    const Eigen::Vector3d d = y - mu;
    const double z0 = u(0, 0) * d[0] + u(0, 1) * d[1] + u(0, 2) * d[2];
    const double z1 = u(1, 1) * d[1] + u(1, 2) * d[2];
    const double z2 = u(2, 2) * d[2];
    return log_norm_pos - 0.5 * (z0 * z0 + z1 * z1 + z2 * z2);
  }
  /// κ mᵀq.
  double orientation_dot(const Eigen::Vector4d& q) const { return kappa_m.dot(q); }
  /// The antipodal model's latent sign s of q given a uniform u: P(s q = a) = σ(2|t|) for the
  /// representative a = sign(t) q on the side of m, t = κ mᵀq. Drawn this way round, flipping the
  /// sign of an input quaternion changes nothing in a chain (not one bit).
  std::int8_t sign_given(const Eigen::Vector4d& q, double u) const {
    const double t = orientation_dot(q);
    return (t >= 0.0) == (u < stats::logistic(2.0 * std::fabs(t))) ? 1 : -1;
  }
  /// log f(q | m, κ): the antipodal C₄ cosh(κmᵀq) or the plain C₄ exp(κmᵀq).
  double log_lik_orientation(const Eigen::Vector4d& q, bool antipodal) const {
    const double t = orientation_dot(q);
    return log_norm_ori + (antipodal ? stats::log_cosh(t) : t);
  }
};

/// Inverse of a symmetric positive-definite 3 × 3 matrix. Points of a component that lie on a line
/// or a plane (a graspability map's grasps often do) drive its precision, and through Σ S_j the
/// hyper-parameter W, towards singularity until a sum such as βW + scatter is no longer positive
/// definite in floating point. Then a ridge of 1e-12, 1e-10, ... times the mean diagonal is added:
/// it bounds the precision at ~1e12 relative to the matrix's scale and changes nothing where the
/// matrix is numerically SPD.
/// @throws NumericalError when even the largest ridge leaves it indefinite.
Eigen::Matrix3d inverse_spd(const Eigen::Matrix3d& a);

/// The Cholesky factorisation of a symmetric s (tried first unless `unridged_first` is false), or of
/// s plus the smallest ridge of 1e-12, 1e-10, ... 1e-4 times its mean |diagonal| that factorises in
/// floating point (inverse_spd()'s ridge); the matrix factorised is written to `ridged` if given.
/// False if s is not finite or no ridge helps.
bool ridged_llt(const Eigen::Matrix3d& s, Eigen::LLT<Eigen::Matrix3d>& llt, Eigen::Matrix3d* ridged = nullptr,
                bool unridged_first = true);

/// log |a| of a symmetric positive-definite 3 × 3 matrix through ridged_llt(): accurate for a matrix
/// that is SPD in exact arithmetic but nearly singular, where Eigen's 3 × 3 determinant (cofactors)
/// loses digits or comes out zero or negative; −∞ if a is not finite or indefinite beyond the
/// largest ridge.
double log_det_spd(const Eigen::Matrix3d& a);

/// A component: statistics and parameters.
struct Cluster {
  ClusterStats stats;
  ClusterParams params;
};

/// Hyperparameters (docs/design.md, "The model"): λ, R (precision of the means), W and β (Wishart of the
/// precisions), α (DP concentration).
struct Hyper {
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  double beta = 3.0;
  double alpha = 1.0;
};

/// One chain's whole state. Components live in slots that are reused, so a point's assignment
/// (a slot index) never needs relabelling when another component empties.
struct ChainState {
  std::vector<Cluster> slots;        ///< occupied and free component slots
  std::vector<std::int32_t> active;  ///< indices of the occupied slots
  std::vector<std::int32_t> free;    ///< indices of the free slots
  std::vector<std::int32_t> assign;  ///< c_i, a slot index
  std::vector<std::int8_t> sign;     ///< s_i ∈ {+1, −1} (always +1 under the plain vMF)
  Hyper hyper;

  int k() const { return static_cast<int>(active.size()); }
  Cluster& cluster(std::int32_t slot) { return slots[static_cast<std::size_t>(slot)]; }
  const Cluster& cluster(std::int32_t slot) const { return slots[static_cast<std::size_t>(slot)]; }

  /// A new occupied slot holding `params` and no points.
  std::int32_t open(const ClusterParams& params);
  /// Frees an (empty) occupied slot.
  void close(std::int32_t s);
};

}  // namespace garrt::dpmm
