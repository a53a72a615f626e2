#pragma once
/// @file
/// 10-point Gauss–Legendre rule on [−1, 1] (nodes and weights to 16+ digits, A&S Table 25.4).

namespace garrt::stats::detail {

inline constexpr int kGaussLegendreN = 10;
inline constexpr double kGaussLegendreX[kGaussLegendreN] = {
    -0.9739065285171717, -0.8650633666889845, -0.6794095682990244, -0.4333953941292472, -0.1488743389816312,
    0.1488743389816312,  0.4333953941292472,  0.6794095682990244,  0.8650633666889845,  0.9739065285171717};
inline constexpr double kGaussLegendreW[kGaussLegendreN] = {
    0.0666713443086881, 0.1494513491505806, 0.2190863625159820, 0.2692667193099963, 0.2955242247147529,
    0.2955242247147529, 0.2692667193099963, 0.2190863625159820, 0.1494513491505806, 0.0666713443086881};

/// ∫_a^b f by the 10-point rule on one panel.
template <class F>
double gauss_legendre(F&& f, double a, double b) {
  const double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double s = 0.0;
  for (int i = 0; i < kGaussLegendreN; ++i) s += kGaussLegendreW[i] * f(m + h * kGaussLegendreX[i]);
  return h * s;
}

}  // namespace garrt::stats::detail
