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

  /// log f_j(q) of component j's orientation part under the mixture's orientation model, accurate
  /// for any κ (stats::VonMisesFisher::log_pdf; until 2026-12-25 log C₄(κ) + κ mᵀq, which lost
  /// every digit at κ = 1e18).
  double orientation_log_pdf(std::size_t j, const geometry::Quaternion& q) const {
    const auto& v = components_[j].orientation_;
    return model_ == OrientationModel::kVmf ? v.log_pdf(q) : v.log_pdf_antipodal(q);
  }

  /// log π_j + log N_j(p) + log f_j(q): the joint log density of component j, weight included.
  double component_log_pdf(std::size_t j, const Eigen::Vector3d& p, const geometry::Quaternion& q) const {
    return log_weights_[j] + components_[j].position_.log_pdf(p) + orientation_log_pdf(j, q);
  }

  /// log f(p, q) = log Σ_j π_j N_j(p) f_j(q), computed in log space. q must be unit length.
  /// NaN when p or q has a non-finite entry (not −∞: that would say the pose was weighed).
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
/// Plain redrawing needs 1/(P(χ²₃ ≤ σ²) · mass) proposals per pose: millions for σ = 0.01, never
/// ending for σ = 1e-300. So for σ < 1.5 the position is drawn from the truncated Gaussian directly
/// (a uniform point of the σ-ball accepted with probability e^{−r²/2}, at least 32 %), and for
/// mass < 0.25 the orientation's angle from the mean is drawn on [0, θmax] from a θ² envelope of its
/// density (acceptance ≥ ~50 % there); both are exact, and the expected work per pose is bounded for
/// any σ > 0 and mass in (0, 1). With σ ≥ 1.5 and mass ≥ 0.25 (the defaults) the joint redraw is kept,
/// so those draws are the same numbers as before.
///
/// The thesis's own orientation test, |θ| and |q0| below 1/(3κ), rejects nearly every sample once
/// κ ≥ 50, so it is not used; docs/sampling.md gives the numbers.
class TruncatedSampler {
 public:
  /// The sampler keeps a pointer to `mixture`, which must outlive it (a temporary is refused at
  /// compile time).
  /// @throws InvalidArgument unless sigma > 0 and orientation_mass in (0, 1).
  explicit TruncatedSampler(const Mixture& mixture, double sigma = 3.0, double orientation_mass = 0.997);
  explicit TruncatedSampler(const Mixture&& mixture, double sigma = 3.0, double orientation_mass = 0.997) = delete;

  /// The orientation threshold of component j: the 4-vector angle (radians) from its mean.
  double max_angle(std::size_t j) const { return max_angle_.at(j); }
  /// Squared Mahalanobis radius of the position region.
  double max_mahalanobis_squared() const { return max_mahalanobis2_; }

  /// Whether a pose lies in component j's truncation region.
  bool accepts(std::size_t j, const geometry::Pose& pose) const;
  /// Whether q lies within component j's orientation angle. Angles below ~1e-15 rad are not
  /// resolved by a unit quaternion's doubles (κ ≥ ~1e31 concentrates the mass there), so a q within
  /// rounding of the mean (‖q ∓ μ‖ ≤ 1e-15) always counts as inside.
  bool orientation_inside(std::size_t j, const geometry::Quaternion& q) const;

  /// One truncated draw; `draws`, if given, is increased by the number of proposals used (with the
  /// direct draws: the larger of the position's and the orientation's proposal counts).
  template <class URBG>
  MixtureSample sample(URBG& g, std::size_t* draws = nullptr) const {
    const std::size_t j = mixture_->sample_component(g);
    const auto& c = mixture_->component(j);
    if (!direct_position_ && !direct_orientation_) {
      for (;;) {
        MixtureSample s{{c.position().sample(g), c.orientation().sample(g)}, j};
        if (draws) ++*draws;
        if (accepts(j, s.pose)) return s;
      }
    }
    std::size_t np = 0, nq = 0;
    MixtureSample s{{sample_position(g, c, np), sample_orientation(g, j, nq)}, j};
    if (draws) *draws += std::max(np, nq);
    return s;
  }

 private:
  template <class URBG>
  Eigen::Vector3d sample_position(URBG& g, const Component& c, std::size_t& n) const {
    for (;;) {
      ++n;
      if (!direct_position_) {
        const Eigen::Vector3d x = c.position().sample(g);
        if (c.position().mahalanobis_squared(x) <= max_mahalanobis2_) return x;
        continue;
      }
      Eigen::Vector3d z;
      double n2;
      do {
        stats::standard_normals(g, z, 3);
        n2 = z.squaredNorm();
      } while (n2 == 0.0);
      const double r = sigma_ * std::cbrt(stats::uniform_open01(g));
      if (std::log(stats::uniform_open01(g)) <= -0.5 * r * r) {
        return c.position().mean() + c.position().cholesky().triangularView<Eigen::Lower>() * ((r / std::sqrt(n2)) * z);
      }
    }
  }

  template <class URBG>
  geometry::Quaternion sample_orientation(URBG& g, std::size_t j, std::size_t& n) const {
    const auto& vmf = mixture_->component(j).orientation();
    for (;;) {
      ++n;
      if (!direct_orientation_) {
        const geometry::Quaternion q = vmf.sample(g);
        if (orientation_inside(j, q)) return q;
        continue;
      }
      double one_minus_w;
      if (direct_angle_accepts(g, j, one_minus_w)) return vmf.point_at(g, one_minus_w);
    }
  }

  /// One proposal of the angle θ ∈ [0, θmax] from the mean, θ = θmax u^{1/3} (density ∝ θ²),
  /// accepted with probability f(θ)/(M θ²) where f is the angle's density, [e^{−κ(1−cos θ)} (+
  /// e^{−κ(1+cos θ)} folded)] sin²θ, and M = 1 (+ e^{−2κ}) its bound. On acceptance, 1 − μᵀq: under
  /// the antipodal model the cap near −μ is taken with its share e^{−2κ cos θ}/(1 + e^{−2κ cos θ}).
  template <class URBG>
  bool direct_angle_accepts(URBG& g, std::size_t j, double& one_minus_w) const {
    const double kappa = mixture_->component(j).kappa();
    const double t = max_angle_[j] * std::cbrt(stats::uniform_open01(g));
    const double h = std::sin(0.5 * t);
    const double s2 = 2.0 * h * h;  // 1 − cos θ, without cancellation
    double log_f = -kappa * s2;
    double log_m = 0.0;
    if (folded_) {
      log_f = stats::log_add_exp(log_f, -kappa * (2.0 - s2));
      log_m = std::log1p(std::exp(-2.0 * kappa));
    }
    const double ratio = t > 0.0 ? std::sin(t) / t : 1.0;
    if (std::log(stats::uniform_open01(g)) > log_f - log_m + 2.0 * std::log(ratio)) return false;
    one_minus_w = s2;
    if (folded_ && stats::uniform01(g) * (1.0 + std::exp(-2.0 * kappa * (1.0 - s2))) >= 1.0) one_minus_w = 2.0 - s2;
    return true;
  }

  const Mixture* mixture_;
  double sigma_, max_mahalanobis2_;
  bool folded_, direct_position_, direct_orientation_;
  std::vector<double> max_angle_, min_cos_;
};

}  // namespace garrt::density
