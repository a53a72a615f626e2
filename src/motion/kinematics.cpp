#include "garrt/motion/kinematics.hpp"

#include <cmath>
#include <cstddef>

#include "garrt/error.hpp"

namespace garrt::motion {

std::vector<double> derivative(const std::vector<double>& x, double sampling_rate_hz) {
  check_arg(x.size() >= 2, "garrt::motion::derivative", "need at least 2 samples, got ", x.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::derivative", "sampling rate must be positive");
  const std::size_t n = x.size();
  std::vector<double> d(n);
  d[0] = (x[1] - x[0]) * sampling_rate_hz;
  d[n - 1] = (x[n - 1] - x[n - 2]) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) * (0.5 * sampling_rate_hz);
  return d;
}

std::vector<Eigen::Vector3d> velocity(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz) {
  check_arg(p.size() >= 2, "garrt::motion::velocity", "need at least 2 samples, got ", p.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::velocity", "sampling rate must be positive");
  const std::size_t n = p.size();
  std::vector<Eigen::Vector3d> v(n);
  v[0] = (p[1] - p[0]) * sampling_rate_hz;
  v[n - 1] = (p[n - 1] - p[n - 2]) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) v[i] = (p[i + 1] - p[i - 1]) * (0.5 * sampling_rate_hz);
  return v;
}

std::vector<double> tangential_speed(const std::vector<Eigen::Vector3d>& p, double sampling_rate_hz) {
  const std::vector<Eigen::Vector3d> v = velocity(p, sampling_rate_hz);
  std::vector<double> s(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s[i] = v[i].norm();
  return s;
}

Eigen::Vector3d rotation_vector(const geometry::Quaternion& q) {
  const geometry::Quaternion c = q[0] < 0.0 ? geometry::Quaternion(-q) : q;
  const Eigen::Vector3d v = c.tail<3>();
  const double s = v.norm();
  if (s == 0.0) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(s, c[0]);
  return v * (angle / s);
}

std::vector<geometry::Quaternion> sign_continuous(std::vector<geometry::Quaternion> q) {
  if (!q.empty() && q[0][0] < 0.0) q[0] = -q[0];
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i].dot(q[i - 1]) < 0.0) q[i] = -q[i];
  }
  return q;
}

std::vector<Eigen::Vector3d> angular_velocity(const std::vector<geometry::Quaternion>& q,
                                              double sampling_rate_hz) {
  check_arg(q.size() >= 2, "garrt::motion::angular_velocity", "need at least 2 samples, got ", q.size());
  check_arg(sampling_rate_hz > 0.0, "garrt::motion::angular_velocity", "sampling rate must be positive");
  const std::size_t n = q.size();
  auto rel = [&](std::size_t later, std::size_t earlier) {
    return rotation_vector(geometry::multiply(q[later], geometry::conjugate(q[earlier])));
  };
  std::vector<Eigen::Vector3d> w(n);
  w[0] = rel(1, 0) * sampling_rate_hz;
  w[n - 1] = rel(n - 1, n - 2) * sampling_rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) w[i] = rel(i + 1, i - 1) * (0.5 * sampling_rate_hz);
  return w;
}

std::vector<double> angular_speed(const std::vector<geometry::Quaternion>& q, double sampling_rate_hz) {
  const std::vector<Eigen::Vector3d> w = angular_velocity(q, sampling_rate_hz);
  std::vector<double> s(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) s[i] = w[i].norm();
  return s;
}

std::vector<Eigen::Vector3d> filter_positions(const std::vector<Eigen::Vector3d>& p, const IirCoefficients& f,
                                              FiltfiltPadding padding) {
  std::vector<Eigen::Vector3d> out(p.size());
  std::vector<double> c(p.size());
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < p.size(); ++i) c[i] = p[i][k];
    const std::vector<double> y = filtfilt(f, c, padding);
    for (std::size_t i = 0; i < p.size(); ++i) out[i][k] = y[i];
  }
  return out;
}

std::vector<geometry::Quaternion> filter_orientations(const std::vector<geometry::Quaternion>& q,
                                                      const IirCoefficients& f,
                                                      FiltfiltPadding padding) {
  const std::vector<geometry::Quaternion> s = sign_continuous(q);
  std::vector<geometry::Quaternion> out(s.size());
  std::vector<double> c(s.size());
  for (int k = 0; k < 4; ++k) {
    for (std::size_t i = 0; i < s.size(); ++i) c[i] = s[i][k];
    const std::vector<double> y = filtfilt(f, c, padding);
    for (std::size_t i = 0; i < s.size(); ++i) out[i][k] = y[i];
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double n = out[i].norm();
    // A norm near zero would need a half turn between neighbouring samples: not a motion track.
    // Keep the unfiltered sample rather than divide by ~0.
    if (n > 1e-6) {
      out[i] /= n;
    } else {
      out[i] = s[i];
    }
  }
  return out;
}

}  // namespace garrt::motion
