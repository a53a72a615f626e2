#pragma once
/// @file
/// In-place iterative radix-2 complex FFT (Cooley–Tukey, decimation in time), forward sign
/// convention X_k = Σ x_n e^{−2πikn/N}, as numpy.fft.fft. Twiddle factors are computed directly
/// (cos/sin of each angle), not by recurrence, so rounding does not grow with N.

#include <complex>
#include <cstddef>
#include <vector>
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion::detail {

inline bool is_power_of_two(std::size_t n) { return n != 0 && (n & (n - 1)) == 0; }

/// Forward FFT of x (size a power of two), in place.
/// @throws InvalidArgument if the size is not a power of two.
void fft_in_place(std::vector<std::complex<double>>& x);

}  // namespace garrt::motion::detail
