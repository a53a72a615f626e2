#include "garrt/density/mixture.hpp"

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
    : mixture_(&mixture), max_mahalanobis2_(sigma * sigma) {
  check_arg(std::isfinite(sigma) && sigma > 0.0, "garrt::density::TruncatedSampler", "sigma must be > 0");
  check_arg(orientation_mass > 0.0 && orientation_mass < 1.0, "garrt::density::TruncatedSampler",
            "orientation_mass must be in (0, 1)");
  const bool folded = mixture.orientation_model() == OrientationModel::kAntipodalVmf;
  for (const auto& c : mixture.components()) {
    const double angle =
        stats::detail::vmf_angle_quantile(4, c.kappa(), folded, orientation_mass);
    max_angle_.push_back(angle);
    min_cos_.push_back(std::cos(angle));
  }
}

bool TruncatedSampler::accepts(std::size_t j, const geometry::Pose& pose) const {
  const auto& c = mixture_->component(j);
  if (c.position().mahalanobis_squared(pose.position) > max_mahalanobis2_) return false;
  double t = c.orientation().mean().dot(pose.orientation);
  if (mixture_->orientation_model() == OrientationModel::kAntipodalVmf) t = std::fabs(t);
  return t >= min_cos_[j];
}

}  // namespace garrt::density
