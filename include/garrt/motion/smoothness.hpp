#pragma once
/// @file
/// Movement smoothness of a speed profile: the spectral arc length (SPARC) and the log
/// dimensionless jerk (LDLJ) of Balasubramanian, Melendez-Calderon, Roby-Brami & Burdet, "On the
/// analysis of movement smoothness", J NeuroEng Rehabil 12:112 (2015), computed exactly as that
/// paper's reference code does (so values can be compared with published ones):
///
/// - SPARC: the magnitude of the FFT of the speed zero-padded to 2^(⌈log2 N⌉ + padlevel) points,
///   normalised by its maximum; the band 0..fc is cut at the last frequency whose magnitude is at
///   least amp_th (and starts at the first such one); SPARC = −Σ √((Δf / (f_c' − f_0'))² + ΔM²),
///   the arc length of that curve with the frequency axis normalised to the selected band.
/// - LDLJ = −ln |DJ|, DJ = −(T³ / v_peak²) · Σ (Δ²v / Δt²)² Δt, with T = N·Δt (N samples),
///   v_peak = max |v|, Δ²v the second difference of the speed (so the jerk of the position).
/// Smoother movements have values closer to zero (both are negative). For v = exp(−5t²),
/// t = −1, −0.99, …, 0.99 (fs = 100): SPARC = −1.41403, LDLJ = −5.81636.

#include <vector>
#include "garrt/error.hpp"  // the exceptions documented here

namespace garrt::motion {

/// Parameters of sparc(), defaults as in the reference code.
struct SparcOptions {
  int padlevel = 4;                   ///< zero padding: FFT length 2^(⌈log2 N⌉ + padlevel)
  double cutoff_hz = 10.0;            ///< upper end of the band considered (fc)
  double amplitude_threshold = 0.05;  ///< adaptive cut-off threshold on the normalised magnitude
};

/// Spectral arc length of a speed profile (see the file comment).
/// @param speed speed samples (any unit: the spectrum is normalised).
/// @param sampling_rate_hz samples per second.
/// @return SPARC ≤ 0; 0 when only one frequency bin passes the threshold.
/// @throws InvalidArgument for fewer than 2 samples, an all-zero or non-finite profile, a
///         non-positive rate, padlevel outside [0, 12], fc ≤ 0, or amp_th outside (0, 1].
double sparc(const std::vector<double>& speed, double sampling_rate_hz, const SparcOptions& options = {});

/// Dimensionless jerk DJ (negative) of a speed profile (see the file comment).
/// @throws InvalidArgument for fewer than 3 samples, an all-zero or non-finite profile, or a
///         non-positive rate.
double dimensionless_jerk(const std::vector<double>& speed, double sampling_rate_hz);

/// Log dimensionless jerk LDLJ = −ln |DJ| (see the file comment).
/// @throws InvalidArgument as dimensionless_jerk().
double log_dimensionless_jerk(const std::vector<double>& speed, double sampling_rate_hz);

}  // namespace garrt::motion
