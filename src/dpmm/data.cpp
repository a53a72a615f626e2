#include "garrt/dpmm/data.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/bessel.hpp"

namespace garrt::dpmm {

double ml_kappa(double rbar) {
  if (!(rbar > 0.0)) return 0.0;
  const double k = stats::inverse_mean_resultant_length(4, std::min(rbar, 1.0));
  return std::min(k, kMaxKappa);
}

namespace {

// δ I added to Σ_y when it is (nearly) singular, relative to the data's own scale tr Σ_y / 3 (1 data
// unit² when every position is the same), so that scaled positions give a scaled fit.
void regularise(FitData& d) {
  const double trace_scale = d.cov.trace() / 3.0;
  const double scale = trace_scale > 0.0 ? trace_scale : 1.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(d.cov);
  if (!(es.eigenvalues().minCoeff() > 1e-9 * scale)) {
    d.regularisation = 1e-6 * scale;
    d.cov += d.regularisation * Eigen::Matrix3d::Identity();
  }
}

double median(std::vector<double> v) {
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  if (v.size() % 2 == 1) return v[h];
  return 0.5 * (v[h] + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h)));
}

// The largest (1.4826 MAD)² over the coordinates of the centred positions; tr Σ_y / 3 where all are 0.
double robust_scale(const FitData& d) {
  double best = 0.0;
  std::vector<double> c(d.size());
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < d.size(); ++i) c[i] = d.y[i][a];
    const double mid = median(c);
    for (double& x : c) x = std::fabs(x - mid);
    const double mad = 1.4826 * median(c);
    best = std::max(best, mad * mad);
  }
  return best > 0.0 ? best : d.cov.trace() / 3.0;
}

}  // namespace

FitData make_fit_data(const std::vector<geometry::Pose>& poses, density::OrientationModel model) {
  check_arg(!poses.empty(), "garrt::dpmm::make_fit_data", "no poses to fit");
  FitData d;
  const double n = static_cast<double>(poses.size());
  for (const auto& p : poses) {
    check_arg(p.position.allFinite() && p.orientation.allFinite(), "garrt::dpmm::make_fit_data", "pose not finite");
    check_arg(std::fabs(p.orientation.norm() - 1.0) < 1e-6, "garrt::dpmm::make_fit_data", "quaternion not unit length");
    check_arg(p.position.cwiseAbs().maxCoeff() <= kMaxPositionCoordinate, "garrt::dpmm::make_fit_data", "pose ",
              &p - poses.data(), ": a position coordinate is beyond +-", kMaxPositionCoordinate,
              " (the covariance of the positions would overflow)");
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
  regularise(d);
  d.cov_inv = d.cov.inverse();
  d.robust_scale = robust_scale(d);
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
