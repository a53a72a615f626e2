#include "garrt/dpmm/data.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/bessel.hpp"

namespace garrt::dpmm {

double ml_kappa(double rbar) {
  if (!(rbar > 0.0)) return 0.0;
  const double k = stats::inverse_mean_resultant_length(4, std::min(rbar, 1.0));
  return std::min(k, kMaxKappa);
}

namespace {

// The antipodal score per point, (1/n) ∂/∂κ log L = mean(t tanh(κt)) − A₄(κ), and its derivative
// mean(t² sech²(κt)) − A₄'(κ), A₄' = 1 − A₄² − 3 A₄/κ.
std::pair<double, double> antipodal_score(const std::vector<double>& t, double k) {
  double s = 0.0, ds = 0.0;
  for (double ti : t) {
    const double th = std::tanh(k * ti);
    s += ti * th;
    ds += ti * ti * (1.0 - th * th);
  }
  const double n = static_cast<double>(t.size()), a = stats::mean_resultant_length(4, k);
  return {s / n - a, ds / n - (1.0 - a * a - 3.0 * a / k)};
}

// (1/n) (log L(κ) − log L(0)) of the antipodal density: log C₄(κ) − log C₄(0) + mean log cosh(κt).
double antipodal_log_lik(const std::vector<double>& t, double k) {
  double s = 0.0;
  for (double ti : t) s += k * ti + std::log1p(std::exp(-2.0 * k * ti)) - std::log(2.0);
  return stats::log_vmf_normalizer(4, k) - stats::log_vmf_normalizer(4, 0.0) + s / static_cast<double>(t.size());
}

// The root in (lo, hi] of a score positive above lo and not above at hi: Newton steps, bisection
// where one would leave the bracket.
double score_root(const std::vector<double>& t, double lo, double hi) {
  double k = 0.5 * (lo + hi);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const auto [s, ds] = antipodal_score(t, k);
    (s > 0.0 ? lo : hi) = k;
    double next = ds < 0.0 ? k - s / ds : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - k) <= 1e-15 * k) return next;
    k = next;
  }
  return k;
}

}  // namespace

double antipodal_ml_kappa(const std::vector<double>& t, double rbar) {
  if (t.empty() || !(rbar > 0.0)) return 0.0;
  // Local maxima: where the score turns from positive to not, on a doubling grid from 1e-3; just
  // above 0 the score has the sign of its slope there, mean(t²) − 1/4.
  double lo = 0.0, s_lo = 0.0, best = 0.0, best_ll = 0.0;
  for (double ti : t) s_lo += ti * ti;
  s_lo = s_lo / static_cast<double>(t.size()) - 0.25;
  for (double hi = 1e-3;; hi = std::min(2.0 * hi, kMaxKappa)) {
    const double s_hi = antipodal_score(t, hi).first;
    double k = -1.0;
    if (s_lo > 0.0 && !(s_hi > 0.0)) k = score_root(t, lo, hi);
    if (hi == kMaxKappa && s_hi > 0.0) k = kMaxKappa;
    if (k > 0.0 && antipodal_log_lik(t, k) > best_ll) {
      best = k;
      best_ll = antipodal_log_lik(t, k);
    }
    if (hi == kMaxKappa) break;
    lo = hi;
    s_lo = s_hi;
  }
  for (double ti : t)
    if (std::tanh(best * ti) != 1.0) return best;
  return ml_kappa(rbar);  // saturated: the plain equation, solved as the plain estimator does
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

MeanPrior mean_prior_from_string(const std::string& s, const char* option) {
  if (s == "uniform") return MeanPrior::kUniform;
  if (s == "data") return MeanPrior::kData;
  throw InvalidArgument(detail::concat(option, " must be uniform or data, got '", s, "'"));
}

FitData make_fit_data(const std::vector<geometry::Pose>& poses, density::OrientationModel model,
                      MeanPrior mean_prior) {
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
  d.prior_t = mean_prior == MeanPrior::kData ? d.t : 0.0;
  return d;
}

}  // namespace garrt::dpmm
