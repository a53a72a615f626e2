#include "garrt/density/mixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/von_mises_fisher.hpp"

namespace garrt::density {

OrientationModel orientation_model_from_string(std::string_view s) {
  if (s == "antipodal-vmf") return OrientationModel::kAntipodalVmf;
  if (s == "vmf") return OrientationModel::kVmf;
  throw InvalidArgument(detail::concat("orientation_model must be 'antipodal-vmf' or 'vmf', got '", s, "'"));
}

Component::Component(double weight, Gaussian position, Vmf orientation)
    : weight_(weight), position_(std::move(position)), orientation_(std::move(orientation)) {
  check_arg(std::isfinite(weight) && weight > 0.0, "garrt::density::Component", "weight must be finite and > 0, got ",
            weight);
}

Mixture::Mixture(std::vector<Component> components, OrientationModel model, std::string units, std::string frame)
    : components_(std::move(components)), model_(model), units_(std::move(units)), frame_(std::move(frame)) {
  check_arg(!components_.empty(), "garrt::density::Mixture", "at least one component is required");
  double total = 0.0;
  for (const auto& c : components_) total += c.weight_;
  if (!std::isfinite(total)) {
    // Weights near the largest double (1e308 each) overflow the sum, which would make every
    // weight 0: divide them by the largest first.
    double largest = 0.0;
    for (const auto& c : components_) largest = std::max(largest, c.weight_);
    total = 0.0;
    for (auto& c : components_) total += (c.weight_ /= largest);
  }
  cumulative_.reserve(components_.size());
  double cum = 0.0;
  for (auto& c : components_) {
    c.weight_ /= total;
    if (model_ == OrientationModel::kAntipodalVmf) {
      c.orientation_ = Component::Vmf(geometry::canonical(c.orientation_.mean()), c.orientation_.kappa());
    }
    cum += c.weight_;
    cumulative_.push_back(cum);
    log_weights_.push_back(std::log(c.weight_));
  }
  cumulative_.back() = 1.0;
}

double Mixture::log_pdf(const Eigen::Vector3d& p, const geometry::Quaternion& q) const {
  // std::max below drops a NaN term: a NaN pose came out as −∞ (no density there).
  if (!p.allFinite() || !q.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  double m = -std::numeric_limits<double>::infinity();
  thread_local std::vector<double> terms;
  terms.resize(components_.size());
  for (std::size_t j = 0; j < components_.size(); ++j) {
    terms[j] = component_log_pdf(j, p, q);
    m = std::max(m, terms[j]);
  }
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (double t : terms) s += std::exp(t - m);
  return m + std::log(s);
}

TruncatedSampler::TruncatedSampler(const Mixture& mixture, double sigma, double orientation_mass)
    : mixture_(&mixture),
      sigma_(sigma),
      max_mahalanobis2_(sigma * sigma),
      folded_(mixture.orientation_model() == OrientationModel::kAntipodalVmf),
      direct_position_(sigma < 1.5),
      direct_orientation_(orientation_mass < 0.25) {
  check_arg(std::isfinite(sigma) && sigma > 0.0, "garrt::density::TruncatedSampler", "sigma must be > 0");
  check_arg(orientation_mass > 0.0 && orientation_mass < 1.0, "garrt::density::TruncatedSampler",
            "orientation_mass must be in (0, 1)");
  for (const auto& c : mixture.components()) {
    const double angle = stats::detail::vmf_angle_quantile(4, c.kappa(), folded_, orientation_mass);
    max_angle_.push_back(angle);
    min_cos_.push_back(std::cos(angle));
  }
}

bool TruncatedSampler::accepts(std::size_t j, const geometry::Pose& pose) const {
  const auto& c = mixture_->component(j);
  if (c.position().mahalanobis_squared(pose.position) > max_mahalanobis2_) return false;
  return orientation_inside(j, pose.orientation);
}

bool TruncatedSampler::orientation_inside(std::size_t j, const geometry::Quaternion& q) const {
  const Eigen::Vector4d& mu = mixture_->component(j).orientation().mean();
  double t = mu.dot(q);
  if (folded_) t = std::fabs(t);
  if (t >= min_cos_[j]) return true;
  constexpr double kUnresolved = 1e-15;
  return (q - mu).norm() <= kUnresolved || (folded_ && (q + mu).norm() <= kUnresolved);
}

}  // namespace garrt::density
