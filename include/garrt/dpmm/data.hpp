#pragma once
/// @file
/// The data of a fit and its global statistics: positions centred on their mean, unit
/// quaternions, μ_y, Σ_y (regularised when singular), and the orientation hyperparameters m₀, t.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"

namespace garrt::dpmm {

/// Largest concentration used for initial or maximum-likelihood values (r̄ = 1 would give κ = ∞).
inline constexpr double kMaxKappa = 1e6;

/// Largest |coordinate| of a position the fit accepts: squares and sums of squares of up to 10⁹
/// such positions, and the determinant of their covariance, stay far from overflow.
inline constexpr double kMaxPositionCoordinate = 1e30;

/// Maximum-likelihood κ on S³ for mean resultant length r̄, capped at kMaxKappa.
double ml_kappa(double rbar);

/// Maximum-likelihood κ of the antipodal density C₄(κ) cosh(κ mᵀq) for tᵢ = |mᵀqᵢ|: the root of
/// A₄(κ) = (1/n) Σ tᵢ tanh(κ tᵢ) of largest likelihood in [0, kMaxKappa] (0 when the likelihood is
/// largest there, kMaxKappa when it still grows). Where every tanh(κ tᵢ) is 1 in double precision
/// (κ ≳ 30 for concentrated data) the equation is the plain one and ml_kappa(rbar) is returned, rbar
/// being the caller's mean of the tᵢ.
double antipodal_ml_kappa(const std::vector<double>& t, double rbar);

/// The prior G₀ of each component's mean orientation m_j (docs/design.md, "The model").
enum class MeanPrior {
  kUniform,  ///< uniform on the unit quaternions (the default since 2026-12-25)
  kData,     ///< vMF(m₀, t) at the ML direction and concentration of all quaternions (the thesis's §3.2)
};

inline const char* to_string(MeanPrior p) { return p == MeanPrior::kUniform ? "uniform" : "data"; }
/// "uniform" or "data".
/// @throws InvalidArgument naming `option`.
MeanPrior mean_prior_from_string(const std::string& s, const char* option = "mean_prior");

/// Data ready for sampling. Positions are stored centred (y − μ_y): the sufficient statistics
/// Σ y yᵀ then keep their digits even for data far from the origin.
struct FitData {
  std::vector<Eigen::Vector3d> y;  ///< centred positions
  std::vector<Eigen::Vector4d> q;  ///< unit quaternions [w, x, y, z]
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< μ_y (added back to every reported mean)
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  ///< Σ_y, regularised
  Eigen::Matrix3d cov_inv = Eigen::Matrix3d::Identity();
  double regularisation = 0.0;  ///< δ added to the diagonal of Σ_y (0 unless singular)
  /// A scale of the positions (data units²) that one far outlier cannot inflate: the largest over
  /// the coordinates of (1.4826 MAD)², or tr Σ_y / 3 (regularised) where every MAD is 0.
  double robust_scale = 1.0;
  Eigen::Vector4d m0 = Eigen::Vector4d(1, 0, 0, 0);  ///< ML mean direction of all quaternions
  double t = 0.0;  ///< ML concentration of all quaternions (the chains' starting κ)
  /// Concentration of the prior vMF(m₀, prior_t) of every m_j: t under MeanPrior::kData, 0 (uniform)
  /// under MeanPrior::kUniform.
  double prior_t = 0.0;
  std::size_t size() const { return y.size(); }
};

/// Builds FitData from poses.
///
/// Σ_y is the ML covariance of the positions. When it is singular or nearly so (one pose, identical
/// or collinear or coplanar positions: smallest eigenvalue ≤ 1e-9 s, s = tr Σ_y / 3), δ I is added
/// with δ = 1e-6 s — relative to the data's own scale, so the fit does not depend on the units; s = 1
/// data unit² only when every position is the same — so that every prior and posterior stays proper; the fit then places components of (near) zero
/// extent along the missing directions. m₀ is the principal eigenvector of Σ q qᵀ under the
/// antipodal model (so q and −q count alike) and the normalised resultant Σ q under the plain vMF;
/// t is the ML concentration for the mean resultant length of the sign-aligned quaternions; the
/// prior of the components' mean orientations is vMF(m₀, t) under MeanPrior::kData and uniform
/// (prior_t = 0) under kUniform. A uniform prior keeps a component of one pose from imitating the
/// data's own orientation distribution: under vMF(m₀, t) a single family of poses is explained as
/// well by one-pose components as by one component, and small data sets shatter (docs/fitting.md).
/// @throws InvalidArgument for no poses, a non-unit quaternion or a position coordinate beyond
///         ±kMaxPositionCoordinate (naming the pose's index).
FitData make_fit_data(const std::vector<geometry::Pose>& poses, density::OrientationModel model,
                      MeanPrior mean_prior = MeanPrior::kUniform);

}  // namespace garrt::dpmm
