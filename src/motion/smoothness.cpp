#include "garrt/motion/smoothness.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>

#include "garrt/error.hpp"
#include "garrt/motion/detail/fft.hpp"

namespace garrt::motion {

double sparc(const std::vector<double>& speed, double sampling_rate_hz, const SparcOptions& options) {
  constexpr const char* kWhere = "garrt::motion::sparc";
  check_arg(speed.size() >= 2, kWhere, "need at least 2 samples, got ", speed.size());
  check_arg(sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  check_arg(options.padlevel >= 0 && options.padlevel <= 12, kWhere, "padlevel must lie in [0, 12]");
  check_arg(options.cutoff_hz > 0.0, kWhere, "cut-off must be positive");
  check_arg(options.amplitude_threshold > 0.0 && options.amplitude_threshold <= 1.0, kWhere,
            "amplitude threshold must lie in (0, 1]");
  for (const double v : speed) check_arg(std::isfinite(v), kWhere, "the profile has a non-finite value");
  std::size_t bits = 0;
  while ((std::size_t{1} << bits) < speed.size()) ++bits;
  const std::size_t nfft = std::size_t{1} << (bits + static_cast<std::size_t>(options.padlevel));
  std::vector<std::complex<double>> x(nfft, std::complex<double>(0.0, 0.0));
  for (std::size_t i = 0; i < speed.size(); ++i) x[i] = speed[i];
  detail::fft_in_place(x);
  std::vector<double> mag(nfft);
  for (std::size_t k = 0; k < nfft; ++k) mag[k] = std::abs(x[k]);
  const double max_mag = *std::max_element(mag.begin(), mag.end());
  check_arg(max_mag > 0.0, kWhere, "the profile is zero everywhere");
  for (double& m : mag) m /= max_mag;
  const double df = sampling_rate_hz / static_cast<double>(nfft);
  // Band f ≤ fc (f_k = k·df as numpy.arange computes it), then its first..last bin ≥ threshold.
  std::size_t band = 0;
  while (band < nfft && static_cast<double>(band) * df <= options.cutoff_hz) ++band;
  std::size_t first = band, last = 0;
  for (std::size_t k = 0; k < band; ++k) {
    if (mag[k] >= options.amplitude_threshold) {
      if (first == band) first = k;
      last = k;
    }
  }
  if (first == band || last == first) return 0.0;
  const double f_range = static_cast<double>(last) * df - static_cast<double>(first) * df;
  double length = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    const double dfk = (static_cast<double>(k + 1) * df - static_cast<double>(k) * df) / f_range;
    const double dm = mag[k + 1] - mag[k];
    length += std::sqrt(dfk * dfk + dm * dm);
  }
  return -length;
}

double dimensionless_jerk(const std::vector<double>& speed, double sampling_rate_hz) {
  constexpr const char* kWhere = "garrt::motion::dimensionless_jerk";
  check_arg(speed.size() >= 3, kWhere, "need at least 3 samples, got ", speed.size());
  check_arg(sampling_rate_hz > 0.0, kWhere, "sampling rate must be positive");
  double peak = 0.0;
  for (const double v : speed) {
    check_arg(std::isfinite(v), kWhere, "the profile has a non-finite value");
    peak = std::max(peak, std::abs(v));
  }
  check_arg(peak > 0.0, kWhere, "the profile is zero everywhere");
  const double dt = 1.0 / sampling_rate_hz;
  const double duration = static_cast<double>(speed.size()) * dt;
  double sum = 0.0;
  for (std::size_t i = 0; i + 2 < speed.size(); ++i) {
    // Second difference as numpy.diff(v, 2) forms it: (v2 − v1) − (v1 − v0).
    const double jerk = ((speed[i + 2] - speed[i + 1]) - (speed[i + 1] - speed[i])) / (dt * dt);
    sum += jerk * jerk;
  }
  const double scale = std::pow(duration, 3) / (peak * peak);
  return -scale * sum * dt;
}

double log_dimensionless_jerk(const std::vector<double>& speed, double sampling_rate_hz) {
  return -std::log(std::abs(dimensionless_jerk(speed, sampling_rate_hz)));
}

}  // namespace garrt::motion
