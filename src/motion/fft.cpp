#include "garrt/motion/detail/fft.hpp"

#include <cmath>
#include <utility>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"

namespace garrt::motion::detail {

void fft_in_place(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  check_arg(is_power_of_two(n), "garrt::motion::detail::fft_in_place", "size ", n, " is not a power of two");
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  std::vector<std::complex<double>> twiddle(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double angle = -kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    twiddle[k] = std::complex<double>(std::cos(angle), std::sin(angle));
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2;
    const std::size_t stride = n / len;
    for (std::size_t start = 0; start < n; start += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const std::complex<double> t = twiddle[k * stride] * x[start + k + half];
        x[start + k + half] = x[start + k] - t;
        x[start + k] += t;
      }
    }
  }
}

}  // namespace garrt::motion::detail
