#pragma once
/// @file
/// Random variates from a caller-supplied uniform random bit generator (URBG).
///
/// Randomness is always passed in: every sampler takes a `URBG&` (checked by static_assert), so
/// one seed repeats a run bit for bit. The variates here are defined by this file, not by the
/// standard library's distributions (whose algorithms differ between implementations), so a seed
/// gives the same numbers with any compiler.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>

namespace garrt::stats {

/// The engine used by the tools: 64-bit Mersenne twister.
using Engine = std::mt19937_64;

namespace detail {
template <class URBG>
constexpr bool is_urbg_v = std::is_unsigned_v<typename URBG::result_type> &&
                           std::is_invocable_r_v<typename URBG::result_type, URBG&>;

template <class URBG>
inline std::uint64_t bits64(URBG& g) {
  static_assert(is_urbg_v<URBG>, "garrt: a uniform random bit generator is required");
  using R = typename URBG::result_type;
  if constexpr (URBG::min() == 0 && URBG::max() == std::numeric_limits<std::uint64_t>::max()) {
    return static_cast<std::uint64_t>(g());
  } else if constexpr (URBG::min() == 0 && URBG::max() == std::numeric_limits<std::uint32_t>::max()) {
    const std::uint64_t hi = static_cast<std::uint64_t>(g());
    return (hi << 32) | static_cast<std::uint64_t>(g());
  } else {
    static_assert(sizeof(R) == 0, "garrt: the URBG must produce full 32- or 64-bit words (e.g. std::mt19937_64)");
    return 0;
  }
}

/// SplitMix64 finaliser: a bijective mixing of 64-bit words.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace detail

/// An engine for stream `stream` of seed `seed`: distinct (seed, stream) pairs give independent
/// streams, so chains, threads or blocks get their own engine while one --seed drives them all.
inline Engine make_engine(std::uint64_t seed, std::uint64_t stream = 0) {
  const std::uint64_t a = detail::splitmix64(seed);
  const std::uint64_t b = detail::splitmix64(a ^ detail::splitmix64(stream + 0x632be59bd9b4e019ULL));
  std::seed_seq seq{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32),
                    static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32)};
  return Engine(seq);
}

/// Uniform on [0, 1): 53 random bits.
template <class URBG>
inline double uniform01(URBG& g) {
  return static_cast<double>(detail::bits64(g) >> 11) * 0x1.0p-53;
}

/// Uniform on (0, 1): never 0, so log(u) is finite.
template <class URBG>
inline double uniform_open01(URBG& g) {
  return (static_cast<double>(detail::bits64(g) >> 11) + 0.5) * 0x1.0p-53;
}

/// Uniform on [a, b).
template <class URBG>
inline double uniform(URBG& g, double a, double b) {
  return a + (b - a) * uniform01(g);
}

/// Uniform integer in {0, …, n−1}, n ≥ 1 (Lemire's multiply-shift with rejection: unbiased).
template <class URBG>
inline std::uint64_t uniform_index(URBG& g, std::uint64_t n) {
  std::uint64_t x = detail::bits64(g);
  __uint128_t m = static_cast<__uint128_t>(x) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      x = detail::bits64(g);
      m = static_cast<__uint128_t>(x) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

/// A uniform point (u, v) of the open unit disc, by rejection from the square [−1, 1)²; returns
/// s = u² + v². With `reject_centre`, s = 0 is rejected too (where log s / s must be finite).
template <class URBG>
inline double uniform_in_disc(URBG& g, double& u, double& v, bool reject_centre = true) {
  double s;
  do {
    u = 2.0 * uniform01(g) - 1.0;
    v = 2.0 * uniform01(g) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || (reject_centre && s == 0.0));
  return s;
}

/// Two independent standard normal variates (Marsaglia's polar method).
template <class URBG>
inline void standard_normal_pair(URBG& g, double& z1, double& z2) {
  double u, v;
  const double s = uniform_in_disc(g, u, v);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  z1 = u * f;
  z2 = v * f;
}

/// One standard normal variate.
template <class URBG>
inline double standard_normal(URBG& g) {
  double z1, z2;
  standard_normal_pair(g, z1, z2);
  return z1;
}

/// Fills `out[0..n)` with independent standard normals, using both values of every polar pair.
template <class URBG, class Out>
inline void standard_normals(URBG& g, Out& out, int n) {
  int i = 0;
  for (; i + 1 < n; i += 2) standard_normal_pair(g, out[i], out[i + 1]);
  if (i < n) out[i] = standard_normal(g);
}

/// Standard exponential variate.
template <class URBG>
inline double standard_exponential(URBG& g) {
  return -std::log(uniform_open01(g));
}

}  // namespace garrt::stats
