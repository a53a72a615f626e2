#pragma once
/// @file
/// Univariate slice sampling with stepping out and shrinkage (Neal 2003, §4, Figs. 3 and 5).

#include <cmath>
#include <limits>

#include "garrt/error.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::stats {

/// Options of slice_sample.
struct SliceOptions {
  double width = 1.0;       ///< initial interval width w
  int max_steps_out = 32;   ///< m: at most m·w of stepping out
  double lower = -std::numeric_limits<double>::infinity();  ///< support (lower, upper)
  double upper = std::numeric_limits<double>::infinity();
  int max_shrinks = 200;    ///< shrinkage steps before giving up (NumericalError)
};

/// One slice-sampling update of x0 for the density ∝ exp(log_f(x)): leaves that density
/// invariant. The interval is stepped out in units of `width`, clipped to the support, and shrunk
/// towards x0 on rejection.
/// @param log_f callable double → double, −∞ outside the support
/// @throws InvalidArgument if width ≤ 0; NumericalError if log_f(x0) is not finite (no finite
///         starting point) or shrinkage does not terminate within max_shrinks steps.
template <class LogF, class URBG>
double slice_sample(LogF&& log_f, double x0, URBG& g, const SliceOptions& opt = {}) {
  const double fx0 = log_f(x0);
  if (!std::isfinite(fx0)) {
    throw NumericalError(
        garrt::detail::concat("garrt::stats::slice_sample: log density at the current point is not finite, x0 = ", x0));
  }
  check_arg(opt.width > 0.0, "garrt::stats::slice_sample", "width must be > 0");
  const double y = fx0 - standard_exponential(g);
  auto inside = [&](double x) { return x > opt.lower && x < opt.upper && log_f(x) > y; };
  double left = x0 - opt.width * uniform01(g);
  double right = left + opt.width;
  int j = static_cast<int>(std::floor(opt.max_steps_out * uniform01(g)));
  int k = opt.max_steps_out - 1 - j;
  while (j-- > 0 && left > opt.lower && inside(left)) left -= opt.width;
  while (k-- > 0 && right < opt.upper && inside(right)) right += opt.width;
  left = std::max(left, opt.lower);
  right = std::min(right, opt.upper);
  for (int i = 0; i < opt.max_shrinks; ++i) {
    const double x1 = left + uniform01(g) * (right - left);
    if (x1 > opt.lower && x1 < opt.upper && log_f(x1) > y) return x1;
    (x1 < x0 ? left : right) = x1;
  }
  throw NumericalError("garrt::stats::slice_sample: shrinkage did not terminate (is log_f deterministic?)");
}

}  // namespace garrt::stats
