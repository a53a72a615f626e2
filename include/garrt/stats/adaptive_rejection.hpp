#pragma once
/// @file
/// Adaptive rejection sampling (Gilks & Wild 1992, tangent version) for log-concave densities.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::stats {

/// Value and derivative of a log density at a point.
struct LogDensityPoint {
  double value;  ///< h(x) = log f(x) + const
  double slope;  ///< h'(x)
};

/// Options of AdaptiveRejectionSampler.
struct AdaptiveRejectionOptions {
  double lower = -std::numeric_limits<double>::infinity();  ///< support (lower, upper)
  double upper = std::numeric_limits<double>::infinity();
  int max_points = 64;       ///< abscissae kept in the hull
  int max_draws = 100000;    ///< proposals per sample before giving up (NumericalError)
};

/// Draws from f ∝ e^{h(x)} with h concave on (lower, upper), given h and h' (Gilks & Wild 1992):
/// a piecewise-exponential upper hull from tangents, a squeeze from chords, and every rejected
/// point added to the hull, so later draws rarely evaluate h.
/// @tparam LogDensity callable `LogDensityPoint(double x)`.
template <class LogDensity>
class AdaptiveRejectionSampler {
 public:
  /// @param h the log density and its derivative
  /// @param initial starting abscissae inside the support (at least one); when the support is
  ///        unbounded on a side, points are added by stepping outwards until h' has the right sign
  /// @throws InvalidArgument for no initial point, an empty support or an initial point outside it;
  ///         NumericalError if no valid hull can be built (h or h' not finite at a point, or no
  ///         point with h' of the right sign on an unbounded side: the density looks improper).
  AdaptiveRejectionSampler(LogDensity h, const std::vector<double>& initial, AdaptiveRejectionOptions options = {})
      : h_(std::move(h)), opt_(options) {
    check_arg(!initial.empty(), kWhere, "at least one initial point is required");
    check_arg(opt_.lower < opt_.upper, kWhere, "empty support");
    for (double x : initial) {
      check_arg(x > opt_.lower && x < opt_.upper, kWhere, "initial point ", x, " is outside the support");
      insert(x, eval(x));
    }
    // An unbounded side needs a tangent that falls away from the mode.
    double step = 1.0;
    for (int i = 0; std::isinf(opt_.lower) && xs_.front().slope <= 0.0; ++i) {
      check_numeric(i < 200, "cannot find a point with h' > 0 on the left: is the density proper?");
      step = std::max(step, std::fabs(x_.front()) * 0.5 + 1.0);
      const double x = x_.front() - step;
      insert(x, eval(x));
      step *= 2.0;
    }
    step = 1.0;
    for (int i = 0; std::isinf(opt_.upper) && xs_.back().slope >= 0.0; ++i) {
      check_numeric(i < 200, "cannot find a point with h' < 0 on the right: is the density proper?");
      step = std::max(step, std::fabs(x_.back()) * 0.5 + 1.0);
      const double x = x_.back() + step;
      insert(x, eval(x));
      step *= 2.0;
    }
    rebuild();
  }

  /// One draw.
  /// @throws NumericalError when h is found not to be concave, h or h' is not finite at a
  ///         proposal, or max_draws proposals fail.
  template <class URBG>
  double sample(URBG& g) {
    for (int attempt = 0; attempt < opt_.max_draws; ++attempt) {
      const auto [x, j] = draw_hull(g);
      const double upper = hull_at(x, j);
      const double log_u = std::log(uniform_open01(g));
      if (log_u <= squeeze_at(x) - upper) return x;
      const LogDensityPoint p = eval(x);
      check_numeric(p.value <= upper + 1e-8 * (1.0 + std::fabs(upper)), "log density is not concave near x = ", x);
      const bool accept = log_u <= p.value - upper;
      if (static_cast<int>(x_.size()) < opt_.max_points) {
        insert(x, p);
        rebuild();
      }
      if (accept) return x;
    }
    throw NumericalError("garrt::stats::AdaptiveRejectionSampler: no acceptance after max_draws proposals");
  }

  /// Number of evaluations of h so far.
  long evaluations() const { return evaluations_; }

 private:
  static constexpr const char* kWhere = "garrt::stats::AdaptiveRejectionSampler";

  /// Throws NumericalError with "<kWhere>: <what...>" when `condition` is false.
  template <class... Args>
  static void check_numeric(bool condition, Args&&... what) {
    if (!condition) throw NumericalError(garrt::detail::concat(kWhere, ": ", std::forward<Args>(what)...));
  }

  LogDensityPoint eval(double x) {
    ++evaluations_;
    const LogDensityPoint p = h_(x);
    check_numeric(std::isfinite(p.value) && std::isfinite(p.slope), "log density or slope not finite at x = ", x);
    return p;
  }

  void insert(double x, const LogDensityPoint& p) {
    const auto it = std::lower_bound(x_.begin(), x_.end(), x);
    const auto i = it - x_.begin();
    if (it != x_.end() && *it == x) return;
    x_.insert(it, x);
    xs_.insert(xs_.begin() + i, p);
  }

  /// log ∫_a^b exp(c + s (x − x0)) dx for a < b (either may be infinite when the integral exists).
  static double log_segment_mass(double c, double s, double x0, double a, double b) {
    if (std::fabs(s) * (b - a) < 1e-12 && std::isfinite(b - a)) return c + s * (0.5 * (a + b) - x0) + std::log(b - a);
    if (s > 0.0) {
      const double hb = c + s * (b - x0);
      return hb + std::log(-std::expm1(-s * (b - a))) - std::log(s);
    }
    const double ha = c + s * (a - x0);
    return ha + std::log(-std::expm1(s * (b - a))) - std::log(-s);
  }

  void rebuild() {
    const std::size_t k = x_.size();
    z_.assign(k + 1, 0.0);
    z_[0] = opt_.lower;
    z_[k] = opt_.upper;
    for (std::size_t j = 0; j + 1 < k; ++j) {
      const double x1 = x_[j], x2 = x_[j + 1];
      const double h1 = xs_[j].value, h2 = xs_[j + 1].value, s1 = xs_[j].slope, s2 = xs_[j + 1].slope;
      const double ds = s1 - s2;
      double z = 0.5 * (x1 + x2);
      if (ds > 1e-12 * (std::fabs(s1) + std::fabs(s2))) z = (h2 - h1 - x2 * s2 + x1 * s1) / ds;
      z_[j + 1] = std::clamp(z, x1, x2);
    }
    log_mass_.resize(k);
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < k; ++j) {
      log_mass_[j] = log_segment_mass(xs_[j].value, xs_[j].slope, x_[j], z_[j], z_[j + 1]);
      m = std::max(m, log_mass_[j]);
    }
    cum_.resize(k);
    double total = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      total += std::isfinite(log_mass_[j]) ? std::exp(log_mass_[j] - m) : 0.0;
      cum_[j] = total;
    }
  }

  template <class URBG>
  std::pair<double, std::size_t> draw_hull(URBG& g) {
    const double u = uniform01(g) * cum_.back();
    const std::size_t j = std::min<std::size_t>(std::upper_bound(cum_.begin(), cum_.end(), u) - cum_.begin(),
                                                cum_.size() - 1);
    const double a = z_[j], b = z_[j + 1], s = xs_[j].slope;
    const double v = uniform_open01(g);
    double x;
    if (std::isfinite(b - a) && std::fabs(s) * (b - a) < 1e-12) {
      x = a + v * (b - a);
    } else if (s > 0.0) {  // density ∝ e^{s x}: sample from the upper end
      x = std::isinf(a) ? b + std::log(v) / s : b + std::log1p((1.0 - v) * std::expm1(-s * (b - a))) / s;
    } else {
      x = std::isinf(b) ? a + std::log(v) / s : a + std::log1p(v * std::expm1(s * (b - a))) / s;
    }
    return {std::clamp(x, a, b), j};
  }

  double hull_at(double x, std::size_t j) const { return xs_[j].value + xs_[j].slope * (x - x_[j]); }

  double squeeze_at(double x) const {
    if (x <= x_.front() || x >= x_.back()) return -std::numeric_limits<double>::infinity();
    const std::size_t j = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1;
    const double t = (x - x_[j]) / (x_[j + 1] - x_[j]);
    return (1.0 - t) * xs_[j].value + t * xs_[j + 1].value;
  }

  LogDensity h_;
  AdaptiveRejectionOptions opt_;
  std::vector<double> x_;
  std::vector<LogDensityPoint> xs_;
  std::vector<double> z_, log_mass_, cum_;
  long evaluations_ = 0;
};

template <class LogDensity>
AdaptiveRejectionSampler(LogDensity, const std::vector<double>&, AdaptiveRejectionOptions)
    -> AdaptiveRejectionSampler<LogDensity>;
template <class LogDensity>
AdaptiveRejectionSampler(LogDensity, const std::vector<double>&) -> AdaptiveRejectionSampler<LogDensity>;

}  // namespace garrt::stats
