#include "garrt/motion/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "garrt/stats/random.hpp"

namespace {

using garrt::geometry::Quaternion;
using namespace garrt::motion;

TEST(Kinematics, DerivativeIsNumpyGradient) {
  // numpy.gradient([1, 4, 9, 16, 25], 0.5) = [6, 8, 12, 16, 18]
  const std::vector<double> d = derivative({1, 4, 9, 16, 25}, 2.0);
  const std::vector<double> want = {6, 8, 12, 16, 18};
  ASSERT_EQ(d.size(), want.size());
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_DOUBLE_EQ(d[i], want[i]) << i;
  EXPECT_THROW(derivative({1.0}, 100.0), garrt::InvalidArgument);
  EXPECT_THROW(derivative({1.0, 2.0}, 0.0), garrt::InvalidArgument);
}

TEST(Kinematics, TangentialSpeedOfAUniformCircle) {
  // Radius 10, angular rate 2 rad/s: speed 20 everywhere (central differences: 20·sinc(h)).
  const double fs = 120.0;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 240; ++i) {
    const double t = i / fs;
    p.emplace_back(10.0 * std::cos(2.0 * t), 10.0 * std::sin(2.0 * t), 3.0);
  }
  const std::vector<double> s = tangential_speed(p, fs);
  const double h = 2.0 / fs;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) EXPECT_NEAR(s[i], 20.0 * std::sin(h) / h, 1e-9) << i;
}

TEST(Kinematics, AngularVelocityOfAConstantRotationIsExact) {
  const double fs = 100.0, rate = 3.0;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Quaternion q0 = garrt::geometry::from_rpy(0.4, -0.3, 2.0);
  std::vector<Quaternion> q;
  for (int i = 0; i < 50; ++i) {
    Quaternion qi = garrt::geometry::multiply(garrt::geometry::from_axis_angle(axis, rate * i / fs), q0);
    if (i % 3 == 1) qi = -qi;  // the sign of a quaternion must not matter
    q.push_back(qi);
  }
  const auto w = angular_velocity(q, fs);
  for (const auto& wi : w) EXPECT_TRUE(wi.isApprox(rate * axis, 1e-10)) << wi.transpose();
  const auto s = angular_speed(q, fs);
  for (double si : s) EXPECT_NEAR(si, rate, 1e-10);
}

TEST(Kinematics, RotationVector) {
  EXPECT_EQ(rotation_vector(garrt::geometry::identity_quaternion()), Eigen::Vector3d::Zero());
  const Eigen::Vector3d axis = Eigen::Vector3d(0, 0.6, 0.8);
  for (double a : {1e-9, 0.3, 3.0}) {
    const Quaternion q = garrt::geometry::from_axis_angle(axis, a);
    EXPECT_TRUE(rotation_vector(q).isApprox(a * axis, 1e-12)) << a;
    EXPECT_TRUE(rotation_vector(-q).isApprox(a * axis, 1e-12)) << a;
  }
}

TEST(Kinematics, SignContinuity) {
  std::vector<Quaternion> q = {Quaternion(-1, 0, 0, 0), Quaternion(0.9, 0.1, 0, 0).normalized(),
                               Quaternion(-0.8, -0.2, 0, 0).normalized()};
  const auto c = sign_continuous(q);
  EXPECT_GT(c[0][0], 0.0);
  EXPECT_GT(c[1].dot(c[0]), 0.0);
  EXPECT_GT(c[2].dot(c[1]), 0.0);
}

TEST(Kinematics, FilteringReducesNoiseAndKeepsUnitLength) {
  const double fs = 120.0;
  auto g = garrt::stats::make_engine(3);
  const IirCoefficients f = butterworth_lowpass(2, 6.0, fs);
  std::vector<Quaternion> q;
  std::vector<Eigen::Vector3d> p;
  const Quaternion base = garrt::geometry::from_rpy(0.1, 0.2, 0.3);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d v(garrt::stats::standard_normal(g), garrt::stats::standard_normal(g),
                            garrt::stats::standard_normal(g));
    Quaternion qi = garrt::geometry::multiply(garrt::geometry::from_axis_angle(v.normalized(), 0.01 * v.norm()), base);
    if (i % 2) qi = -qi;  // flips must be undone before filtering
    q.push_back(qi);
    p.push_back(0.1 * v);
  }
  const auto qf = filter_orientations(q, f);
  double raw = 0.0, filtered = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_NEAR(qf[i].norm(), 1.0, 1e-14);
    raw += std::pow(garrt::geometry::rotation_angle(q[i], base), 2);
    filtered += std::pow(garrt::geometry::rotation_angle(qf[i], base), 2);
  }
  // Six of sixty hertz of white noise pass: about a tenth of the power (bound 0.25).
  EXPECT_LT(filtered, 0.25 * raw);
  const auto pf = filter_positions(p, f);
  double rp = 0.0, fp = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rp += p[i].squaredNorm();
    fp += pf[i].squaredNorm();
  }
  EXPECT_LT(fp, 0.25 * rp);
}

}  // namespace
