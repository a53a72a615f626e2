#pragma once
/// @file
/// The fitted grasp-affordance density: a finite mixture of 3-D Gaussian (wrist position) ×
/// von Mises–Fisher or antipodal vMF (wrist orientation, unit quaternion [w, x, y, z]) components.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/geometry/quaternion.hpp"
#include "garrt/stats/gaussian.hpp"
#include "garrt/stats/random.hpp"
#include "garrt/stats/special.hpp"
#include "garrt/stats/von_mises_fisher.hpp"

namespace garrt::density {

/// How a component scores an orientation q.
enum class OrientationModel {
  kAntipodalVmf,  ///< C_4(κ) cosh(κ mᵀq): q and −q are the same rotation (the default)
  kVmf,           ///< C_4(κ) exp(κ mᵀq): the thesis's plain vMF, sign-sensitive
};

/// "antipodal-vmf" or "vmf", as in the density JSON.
inline std::string_view to_string(OrientationModel m) {
  return m == OrientationModel::kVmf ? "vmf" : "antipodal-vmf";
}

/// Parses "antipodal-vmf" or "vmf".
/// @throws InvalidArgument for anything else.
OrientationModel orientation_model_from_string(std::string_view s);

/// One mixture component: weight, N(μ, Σ) over position, vMF(m, κ) over orientation.
class Component {
 public:
  using Gaussian = stats::MultivariateNormal<3>;
  using Vmf = stats::VonMisesFisher<4>;

  /// @param weight > 0 (renormalised by Mixture)
  /// @throws InvalidArgument for a non-positive or non-finite weight (the distributions check the rest).
  Component(double weight, Gaussian position, Vmf orientation);
  /// Convenience: from mean, covariance, quaternion mean (normalised) and κ.
  Component(double weight, const Eigen::Vector3d& mean, const Eigen::Matrix3d& covariance,
            const geometry::Quaternion& orientation_mean, double kappa)
      : Component(weight, Gaussian(mean, covariance), Vmf(orientation_mean, kappa)) {}

  double weight() const { return weight_; }
  const Gaussian& position() const { return position_; }
  const Vmf& orientation() const { return orientation_; }
  double kappa() const { return orientation_.kappa(); }

 private:
  friend class Mixture;
  double weight_;
  Gaussian position_;
  Vmf orientation_;
};

/// A pose drawn from a mixture, with the index of the component that produced it.
struct MixtureSample {
  geometry::Pose pose;
  std::size_t component = 0;
};

/// A finite Gaussian × vMF mixture over wrist poses. Weights are renormalised to sum to one.
/// Invariant (antipodal model): component means are reported with w ≥ 0, and log_pdf(p, q) =
/// log_pdf(p, −q).
class Mixture {
 public:
  /// @throws InvalidArgument for an empty component list.
  explicit Mixture(std::vector<Component> components, OrientationModel model = OrientationModel::kAntipodalVmf,
                   std::string units = "cm", std::string frame = "object");

  std::size_t size() const { return components_.size(); }
  const Component& component(std::size_t j) const { return components_.at(j); }
  const std::vector<Component>& components() const { return components_; }
  OrientationModel orientation_model() const { return model_; }
  const std::string& units() const { return units_; }
  const std::string& frame() const { return frame_; }

  /// log f_j(q) of component j's orientation part under the mixture's orientation model.
  double orientation_log_pdf(std::size_t j, const geometry::Quaternion& q) const {
    const auto& v = components_[j].orientation_;
    const double t = v.log_kernel(q);
    return v.log_normalizer() + (model_ == OrientationModel::kVmf ? t : stats::log_cosh(t));
  }

  /// log π_j + log N_j(p) + log f_j(q): the joint log density of component j, weight included.
  double component_log_pdf(std::size_t j, const Eigen::Vector3d& p, const geometry::Quaternion& q) const {
    return log_weights_[j] + components_[j].position_.log_pdf(p) + orientation_log_pdf(j, q);
  }

  /// log f(p, q) = log Σ_j π_j N_j(p) f_j(q), computed in log space. q must be unit length.
  double log_pdf(const Eigen::Vector3d& p, const geometry::Quaternion& q) const;

  /// Component index with probability π_j.
  template <class URBG>
  std::size_t sample_component(URBG& g) const {
    const double u = stats::uniform01(g);
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
    return std::min<std::size_t>(it - cumulative_.begin(), components_.size() - 1);
  }

  /// One pose: a component by weight, then its Gaussian and its vMF independently. Under the
  /// antipodal model the quaternion is the draw of vMF(m, κ), the representative of ±q nearest m.
  template <class URBG>
  MixtureSample sample(URBG& g) const {
    const std::size_t j = sample_component(g);
    const auto& c = components_[j];
    return {{c.position_.sample(g), c.orientation_.sample(g)}, j};
  }

 private:
  std::vector<Component> components_;
  OrientationModel model_;
  std::string units_, frame_;
  std::vector<double> cumulative_, log_weights_;
};

/// Truncated sampling (thesis §4.2): a component by weight, then position and orientation redrawn
/// from that component until the position lies inside its `sigma`-σ ellipsoid (squared
/// Mahalanobis distance ≤ σ²; for σ = 3 this holds 97.07 % of a 3-D Gaussian) and the
/// orientation lies within the angle that holds `orientation_mass` (default 99.7 %) of its vMF
/// (4-vector angle acos(mᵀq); acos|mᵀq| under the antipodal model). Redrawing within the chosen
/// component keeps the component weights exact.
///
/// The thesis's own orientation test, |θ| and |q0| below 1/(3κ), rejects nearly every sample once
/// κ ≥ 50, so it is not used; docs/sampling.md gives the numbers.
class TruncatedSampler {
 public:
  /// @throws InvalidArgument unless sigma > 0 and orientation_mass in (0, 1).
  explicit TruncatedSampler(const Mixture& mixture, double sigma = 3.0, double orientation_mass = 0.997);

  /// The orientation threshold of component j: the 4-vector angle (radians) from its mean.
  double max_angle(std::size_t j) const { return max_angle_.at(j); }
  /// Squared Mahalanobis radius of the position region.
  double max_mahalanobis_squared() const { return max_mahalanobis2_; }

  /// Whether a pose lies in component j's truncation region.
  bool accepts(std::size_t j, const geometry::Pose& pose) const;

  /// One truncated draw; `draws`, if given, is increased by the number of proposals used.
  template <class URBG>
  MixtureSample sample(URBG& g, std::size_t* draws = nullptr) const {
    const std::size_t j = mixture_->sample_component(g);
    const auto& c = mixture_->component(j);
    for (;;) {
      MixtureSample s{{c.position().sample(g), c.orientation().sample(g)}, j};
      if (draws) ++*draws;
      if (accepts(j, s.pose)) return s;
    }
  }

 private:
  const Mixture* mixture_;
  double max_mahalanobis2_;
  std::vector<double> max_angle_, min_cos_;
};

}  // namespace garrt::density
