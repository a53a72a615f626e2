#pragma once
/// @file
/// The proposal densities of the split–merge moves (docs/fitting.md, "Split–merge moves"): for a
/// set of points, a distribution of one component's parameters θ = (μ, S, m, κ) close to their
/// posterior, which can be both sampled and evaluated; and the launch, a deterministic two-component
/// fit from two seed points that decides how a split allocates the points.
///
/// Everything here depends on the points only through quantities that do not change when a
/// quaternion q is replaced by −q (Σ qqᵀ, the sign-aligned resultant), so the moves, like the
/// sweep, give the same chain for a sign-flipped input.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "garrt/dpmm/data.hpp"
#include "garrt/dpmm/priors.hpp"
#include "garrt/dpmm/state.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::dpmm {

/// Sign-invariant sufficient statistics of a set of points.
struct SetStats {
  int n = 0;
  Eigen::Vector3d sum_y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_yy = Eigen::Matrix3d::Zero();
  Eigen::Matrix4d sum_qq = Eigen::Matrix4d::Zero();  ///< Σ q qᵀ, lower triangle (the rest is not kept)
  Eigen::Vector4d sum_q = Eigen::Vector4d::Zero();   ///< Σ q (used by the plain vMF only)

  void add(const Eigen::Vector3d& y, const Eigen::Vector4d& q);
  void add(const SetStats& o);
  /// Σ (y − ȳ)(y − ȳ)ᵀ.
  Eigen::Matrix3d scatter() const;
};

/// The direction the orientation proposal is built around: under the antipodal model the principal
/// eigenvector of Σ qqᵀ, its sign fixed by the first component of largest magnitude being positive
/// (a function of the matrix alone); under the plain vMF, Σ q normalised.
Eigen::Vector4d principal_direction(const SetStats& s, bool antipodal);

/// The resultant the orientation proposal uses: Σ sign(eᵀq) q (antipodal; sign(0) = +1) or Σ q.
inline Eigen::Vector4d aligned(const Eigen::Vector4d& e, const Eigen::Vector4d& q) {
  return e.dot(q) >= 0.0 ? q : Eigen::Vector4d(-q);
}

/// q(θ | points): S ~ W(β + n, [βW + Σ(y − ȳ)(y − ȳ)ᵀ]⁻¹); μ | S from its exact conditional
/// N((nS + R)⁻¹(SΣy + Rλ), (nS + R)⁻¹); log κ ~ Student-t₄ centred on the mode of the marginal
/// posterior of log κ given the aligned resultant r (C₄(κ)^{a+n} e^{bκ} / C₄(|t m₀ + κ r|)), scale
/// from its curvature; m | κ ~ vMF(t m₀ + κ r) — under the antipodal model the even mixture of
/// vMF(t m₀ + κ r) and vMF(t m₀ − κ r), since m and −m fit the points alike. Here and below t is
/// the prior's concentration, FitData::prior_t (0 under the uniform prior of the mean orientations).
class ComponentProposal {
 public:
  ComponentProposal(const SetStats& s, const Eigen::Vector4d& resultant, const Hyper& h, const FitData& d,
                    const KappaPrior& kprior, bool antipodal);

  /// A draw; false if it is unusable (κ outside [1e-12, 1e12] or S not positive definite), in which
  /// case the move is rejected.
  bool sample(stats::Engine& g, ClusterParams& out) const;
  /// log q(θ), a density in (μ, S, m, κ) with respect to the same measure as the prior G₀.
  double log_density(const ClusterParams& p) const;

  double log_kappa_mode() const { return ell_; }
  double log_kappa_scale() const { return sigma_; }

 private:
  Eigen::Matrix3d mean_precision(const Eigen::Matrix3d& s) const { return n_ * s + r_; }
  Eigen::Vector3d mean_shift(const Eigen::Matrix3d& s) const { return s * sum_y_ + r_ * lambda_; }

  int n_;
  Eigen::Vector3d sum_y_, lambda_;
  Eigen::Matrix3d r_, wishart_scale_;
  double dof_;
  Eigen::Vector4d m0t_, resultant_;
  bool antipodal_;
  double ell_ = 0.0, sigma_ = 1.0;
};

/// Mode and scale of the log-κ proposal (exposed for tests): the maximiser ℓ̂ of
/// h(ℓ) = (a + n) log C₄(e^ℓ) + b e^ℓ − log C₄(|t m₀ + e^ℓ r|) + ℓ by safeguarded Newton steps, and
/// σ = (−h''(ℓ̂))^{−1/2} (1 if h is not concave there).
void kappa_laplace(int n, const Eigen::Vector4d& r, const Eigen::Vector4d& m0t, double a, double b, double& ell,
                   double& sigma);
/// h(ℓ) above.
double kappa_log_marginal(double ell, int n, const Eigen::Vector4d& r, const Eigen::Vector4d& m0t, double a, double b);

/// The launch of a split or of the reverse of a merge: a deterministic two-component fit (hard EM,
/// at most kLaunchSweeps passes) to a subsample of the points, started from the seeds. Both
/// directions of a move compute it from the same set of points, seeds and subsample, so it is the
/// same in both.
struct Launch {
  static constexpr int kLaunchSweeps = 6;
  static constexpr double kMin = 1e-6;  ///< allocation probabilities are kept in [kMin, 1 − kMin]
  ClusterParams side[2];
  double log_weight[2] = {0.0, 0.0};
  bool antipodal = true;

  /// log of the odds side 0 : side 1 for a point.
  double log_odds(const Eigen::Vector3d& y, const Eigen::Vector4d& q) const;
  /// log P(point → side 0), log P(point → side 1); returns P(point → side 0).
  double allocation(const Eigen::Vector3d& y, const Eigen::Vector4d& q, double& la, double& lb) const;
};

/// P(side 0) = σ(d) for log odds d clamped to ±log((1 − kMin)/kMin); la, lb its log and that of
/// the other side.
double allocation_probability(double d, double& la, double& lb);

/// Fits the launch to points `idx` of `d` (idx[0] and idx[1] are the seeds, kept on sides 0 and 1).
Launch fit_launch(const FitData& d, const std::vector<std::uint32_t>& idx, bool antipodal);

}  // namespace garrt::dpmm
