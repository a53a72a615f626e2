#pragma once
// Synthetic reach-to-grasp trials with events known in closed form, for the segmentation and
// analysis tests.
//
// The wrist (M2) moves from `start` to `end` with a minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵
// over [t0, t0 + T], orientation fixed; the hand (M1) rotates by `hand_angle` about a fixed axis
// with a minimum-jerk profile over [h0, h0 + H]; the trunk (M5) moves forward by `trunk_shift`
// over the reach. Minimum-jerk speed is (D/T)·30τ²(1 − τ)², peak 1.875·D/T at τ = 1/2, so
//  - 10 % of the peak is crossed at τ = (1 ∓ √(1 − 4·√0.00625))/2 (onset, offset);
//  - 1 % of the peak angular speed is crossed on the way down at τ = (1 + √(1 − 4·√0.000625))/2.
// The expected sample is the first one at or after (onset) / strictly after (offset, closure)
// the crossing time.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>

#include "garrt/geometry/quaternion.hpp"
#include "garrt/motion/recording.hpp"
#include "garrt/stats/random.hpp"

namespace garrt::motion::testing {

struct SyntheticTrialSpec {
  double fs = 120.0;
  double duration = 2.5;  // recording length, s
  double t0 = 0.5, T = 1.0;
  Eigen::Vector3d start = Eigen::Vector3d(20.0, -10.0, -20.0);
  Eigen::Vector3d end = Eigen::Vector3d(5.0, 30.0, 10.0);  // cm
  geometry::Quaternion wrist_orientation = geometry::from_rpy(0.3, 0.2, 1.2);
  double h0 = 0.7, H = 1.0;
  double hand_angle = 1.5;  // rad
  Eigen::Vector3d hand_axis = Eigen::Vector3d(0.2, 1.0, 0.3).normalized();
  double trunk_shift = 4.0;  // cm, along y
  // Noise (0 = none): white jitter per axis and sample, plus a static offset per sensor.
  double jitter_cm = 0.0, jitter_deg = 0.0, static_cm = 0.0, static_deg = 0.0;
  std::uint64_t seed = 7;
  std::string target = "NC";
};

inline double min_jerk(double tau) {
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return 1.0;
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

/// Crossing of fraction f of the peak of 30τ²(1 − τ)²: τ(1 − τ) = √(f·1.875/30).
inline double rising_crossing(double f) { return 0.5 * (1.0 - std::sqrt(1.0 - 4.0 * std::sqrt(f * 1.875 / 30.0))); }
inline double falling_crossing(double f) { return 1.0 - rising_crossing(f); }

inline std::size_t first_sample_at_or_after(double t, double fs) { return static_cast<std::size_t>(std::ceil(t * fs - 1e-9)); }
inline std::size_t first_sample_after(double t, double fs) { return static_cast<std::size_t>(std::floor(t * fs + 1e-9)) + 1; }

struct ExpectedEvents {
  std::size_t onset, offset, closure;
};

inline ExpectedEvents expected_events(const SyntheticTrialSpec& s) {
  return {first_sample_at_or_after(s.t0 + rising_crossing(0.1) * s.T, s.fs),
          first_sample_after(s.t0 + falling_crossing(0.1) * s.T, s.fs),
          first_sample_after(s.h0 + falling_crossing(0.01) * s.H, s.fs)};
}

inline Eigen::Vector3d wrist_position(const SyntheticTrialSpec& s, double t) {
  return s.start + (s.end - s.start) * min_jerk((t - s.t0) / s.T);
}
inline geometry::Quaternion hand_orientation(const SyntheticTrialSpec& s, double t) {
  return geometry::multiply(geometry::from_axis_angle(s.hand_axis, s.hand_angle * min_jerk((t - s.h0) / s.H)),
                            s.wrist_orientation);
}

/// The trial as the reader would return it: sensors M1, M2, M5, frames 0..n−1, time k/fs.
inline TrialRecording make_trial(const SyntheticTrialSpec& s, const std::string& subject = "S1",
                                 const std::string& trial = "1") {
  TrialRecording tr;
  tr.subject = subject;
  tr.group = "control";
  tr.affected_side = "";
  tr.trial = trial;
  tr.target = s.target;
  stats::Engine g = stats::make_engine(s.seed);
  auto small_rotation = [&](double sd_deg) -> geometry::Quaternion {
    const Eigen::Vector3d v = Eigen::Vector3d(stats::standard_normal(g), stats::standard_normal(g), stats::standard_normal(g)) *
                              (sd_deg * 3.141592653589793 / 180.0);
    return v.norm() == 0.0 ? geometry::identity_quaternion() : geometry::from_axis_angle(v.normalized(), v.norm());
  };
  auto offset = [&](double sd) -> Eigen::Vector3d {
    return Eigen::Vector3d(stats::standard_normal(g), stats::standard_normal(g), stats::standard_normal(g)) * sd;
  };
  const auto n = static_cast<std::size_t>(std::llround(s.duration * s.fs));
  for (const char* name : {"M1", "M2", "M5"}) {
    SensorTrack& track = tr.sensor_or_add(name);
    const Eigen::Vector3d bias_p = offset(s.static_cm);
    const geometry::Quaternion bias_q = small_rotation(s.static_deg);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) / s.fs;
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      geometry::Quaternion q = geometry::identity_quaternion();
      const std::string sensor = name;
      if (sensor == "M2") {
        p = wrist_position(s, t);
        q = s.wrist_orientation;
      } else if (sensor == "M1") {
        p = wrist_position(s, t) + geometry::to_rotation_matrix(hand_orientation(s, t)) * Eigen::Vector3d(14.0, 0.0, 0.0);
        q = hand_orientation(s, t);
      } else {
        p = Eigen::Vector3d(0.0, -22.0, 28.0) + Eigen::Vector3d(0.0, s.trunk_shift, 0.0) * min_jerk((t - s.t0) / s.T);
        q = geometry::identity_quaternion();
      }
      p += bias_p + offset(s.jitter_cm);
      q = geometry::multiply(geometry::multiply(bias_q, small_rotation(s.jitter_deg)), q);
      track.push_back(static_cast<std::int64_t>(k), t, p, q.normalized());
    }
  }
  return tr;
}

inline RecordingHeader header(double fs = 120.0) {
  RecordingHeader h;
  h.sampling_rate_hz = fs;
  h.units = LengthUnit::cm;
  return h;
}

}  // namespace garrt::motion::testing
