#pragma once
/// @file
/// The data of a fit and its global statistics: positions centred on their mean, unit
/// quaternions, μ_y, Σ_y (regularised when singular), and the orientation hyperparameters m₀, t.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/stats/bessel.hpp"

namespace garrt::dpmm {

/// Largest concentration used for initial or maximum-likelihood values (r̄ = 1 would give κ = ∞).
inline constexpr double kMaxKappa = 1e6;

/// Maximum-likelihood κ on S³ for mean resultant length r̄, capped at kMaxKappa.
inline double ml_kappa(double rbar) {
  if (!(rbar > 0.0)) return 0.0;
  const double k = stats::inverse_mean_resultant_length(4, std::min(rbar, 1.0));
  return std::min(k, kMaxKappa);
}

/// Data ready for sampling. Positions are stored centred (y − μ_y): the sufficient statistics
/// Σ y yᵀ then keep their digits even for data far from the origin.
struct FitData {
  std::vector<Eigen::Vector3d> y;  ///< centred positions
  std::vector<Eigen::Vector4d> q;  ///< unit quaternions [w, x, y, z]
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< μ_y (added back to every reported mean)
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();  ///< Σ_y, regularised
  Eigen::Matrix3d cov_inv = Eigen::Matrix3d::Identity();
  double regularisation = 0.0;  ///< δ added to the diagonal of Σ_y (0 unless singular)
  Eigen::Vector4d m0 = Eigen::Vector4d(1, 0, 0, 0);  ///< ML mean direction of all quaternions
  double t = 0.0;  ///< ML concentration of all quaternions
  std::size_t size() const { return y.size(); }
};

/// Builds FitData from poses.
///
/// Σ_y is the ML covariance of the positions. When it is singular or nearly so (one pose, identical
/// or collinear or coplanar positions), δ I is added with δ = 1e-6 · max(tr Σ_y / 3, 1) in data units²,
/// so that every prior and posterior stays proper; the fit then places components of (near) zero
/// extent along the missing directions. m₀ is the principal eigenvector of Σ q qᵀ under the
/// antipodal model (so q and −q count alike) and the normalised resultant Σ q under the plain vMF;
/// t is the ML concentration for the mean resultant length of the sign-aligned quaternions.
/// @throws InvalidArgument for no poses or a non-unit quaternion.
inline FitData make_fit_data(const std::vector<geometry::Pose>& poses, density::OrientationModel model) {
  check_arg(!poses.empty(), "garrt::dpmm::make_fit_data", "no poses to fit");
  FitData d;
  const double n = static_cast<double>(poses.size());
  for (const auto& p : poses) {
    check_arg(p.position.allFinite() && p.orientation.allFinite(), "garrt::dpmm::make_fit_data", "pose not finite");
    check_arg(std::fabs(p.orientation.norm() - 1.0) < 1e-6, "garrt::dpmm::make_fit_data", "quaternion not unit length");
    d.mean += p.position;
  }
  d.mean /= n;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  Eigen::Matrix4d qq = Eigen::Matrix4d::Zero();
  Eigen::Vector4d qsum = Eigen::Vector4d::Zero();
  d.y.reserve(poses.size());
  d.q.reserve(poses.size());
  for (const auto& p : poses) {
    const Eigen::Vector3d c = p.position - d.mean;
    d.y.push_back(c);
    s += c * c.transpose();
    const Eigen::Vector4d q = p.orientation.normalized();
    d.q.push_back(q);
    qq += q * q.transpose();
    qsum += q;
  }
  d.cov = s / n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(d.cov);
  const double scale = std::max(d.cov.trace() / 3.0, 1.0);
  if (!(es.eigenvalues().minCoeff() > 1e-9 * scale)) {
    d.regularisation = 1e-6 * scale;
    d.cov += d.regularisation * Eigen::Matrix3d::Identity();
  }
  d.cov_inv = d.cov.inverse();
  if (model == density::OrientationModel::kAntipodalVmf) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eq(qq);
    d.m0 = geometry::canonical(Eigen::Vector4d(eq.eigenvectors().col(3)));
    Eigen::Vector4d aligned = Eigen::Vector4d::Zero();
    for (const auto& q : d.q) aligned += d.m0.dot(q) >= 0.0 ? q : Eigen::Vector4d(-q);
    d.t = ml_kappa(aligned.norm() / n);
  } else {
    const double r = qsum.norm();
    d.m0 = r > 0.0 ? Eigen::Vector4d(qsum / r) : Eigen::Vector4d(1, 0, 0, 0);
    d.t = ml_kappa(r / n);
  }
  return d;
}

}  // namespace garrt::dpmm
