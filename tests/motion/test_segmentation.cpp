#include "garrt/motion/segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "garrt/motion/butterworth.hpp"
#include "garrt/motion/kinematics.hpp"
#include "motion/synthetic_trial.hpp"

namespace {

using namespace garrt::motion;
namespace syn = garrt::motion::testing;

/// Wrist speed and hand angular speed of a synthetic trial after the default 6 Hz filtering.
struct Profiles {
  std::vector<double> speed, hand;
};

Profiles profiles_of(const syn::SyntheticTrialSpec& spec) {
  const TrialRecording t = syn::make_trial(spec);
  const IirCoefficients f = butterworth_lowpass(2, 6.0, spec.fs);
  Profiles p;
  p.speed = tangential_speed(filter_positions(t.sensor("M2")->position, f), spec.fs);
  p.hand = angular_speed(filter_orientations(t.sensor("M1")->orientation, f), spec.fs);
  return p;
}

long diff(std::size_t a, std::size_t b) { return static_cast<long>(a) - static_cast<long>(b); }

TEST(Segmentation, ExpectedEventsOfTheSyntheticTrial) {
  // Guards the closed-form expectations used below: τ = 0.0865 / 0.9135 at 10 %, 0.9743 at 1 %.
  EXPECT_NEAR(syn::rising_crossing(0.1), 0.0865, 1e-4);
  EXPECT_NEAR(syn::falling_crossing(0.1), 0.9135, 1e-4);
  EXPECT_NEAR(syn::falling_crossing(0.01), 0.9743, 1e-4);
  const syn::SyntheticTrialSpec s;
  const auto e = syn::expected_events(s);
  EXPECT_EQ(e.onset, 71u);    // ceil(120 · 0.5865)
  EXPECT_EQ(e.offset, 170u);  // first sample after 120 · 1.4135
  EXPECT_EQ(e.closure, 201u); // first sample after 120 · 1.6743
}

TEST(Segmentation, NoiselessTrialsWithinOneSample) {
  struct Case {
    double t0, T, h0, H, distance_scale;
  };
  const Case cases[] = {{0.5, 1.0, 0.7, 1.0, 1.0}, {0.4, 0.7, 0.5, 0.8, 0.6}, {0.6, 1.8, 0.9, 1.9, 1.3},
                        {0.5, 0.6, 0.55, 0.6, 0.5}, {0.8, 1.2, 0.8, 1.4, 1.0}};
  for (const Case& c : cases) {
    syn::SyntheticTrialSpec s;
    s.t0 = c.t0, s.T = c.T, s.h0 = c.h0, s.H = c.H;
    s.end = s.start + (s.end - s.start) * c.distance_scale;
    s.duration = c.h0 + c.H + 1.0;
    const Profiles p = profiles_of(s);
    const auto want = syn::expected_events(s);
    const MovementSegmentation seg = detect_movement(p.speed, s.fs);
    ASSERT_TRUE(seg) << seg.detail;
    EXPECT_LE(std::labs(diff(seg.events.onset, want.onset)), 1) << "T=" << c.T;
    EXPECT_LE(std::labs(diff(seg.events.offset, want.offset)), 1) << "T=" << c.T;
    EXPECT_NEAR(static_cast<double>(seg.events.peak), (c.t0 + 0.5 * c.T) * s.fs, 1.0);
    const ClosureDetection cl = detect_closure(p.hand, seg.events, s.fs);
    ASSERT_TRUE(cl) << cl.detail;
    EXPECT_LE(std::labs(diff(cl.index, want.closure)), 1) << "H=" << c.H;
    EXPECT_EQ(cl.threshold_fraction, 0.01);
  }
}

TEST(Segmentation, NoisyTrialsWithinThreeSamples) {
  // Tracker-like noise: 2 mm / 0.5° static error, 0.4 mm / 0.05° jitter; ten seeds.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    syn::SyntheticTrialSpec s;
    s.seed = seed;
    s.static_cm = 0.12, s.static_deg = 0.3, s.jitter_cm = 0.04, s.jitter_deg = 0.05;
    const Profiles p = profiles_of(s);
    const auto want = syn::expected_events(s);
    const MovementSegmentation seg = detect_movement(p.speed, s.fs);
    ASSERT_TRUE(seg) << seg.detail;
    EXPECT_LE(std::labs(diff(seg.events.onset, want.onset)), 3) << seed;
    EXPECT_LE(std::labs(diff(seg.events.offset, want.offset)), 3) << seed;
    const ClosureDetection cl = detect_closure(p.hand, seg.events, s.fs);
    ASSERT_TRUE(cl) << cl.detail;
    EXPECT_LE(std::labs(diff(cl.index, want.closure)), 3) << seed;
  }
}

TEST(Segmentation, MinimumDurationsSkipBriefExcursions) {
  // A 50 ms twitch above 10 % before the reach must not be the onset, and a 50 ms dip below 10 %
  // between two sub-movements must not be the offset.
  std::vector<double> v(300, 0.0);
  for (int i = 20; i < 26; ++i) v[i] = 30.0;                       // twitch, 6 samples
  for (int i = 60; i < 150; ++i) v[i] = 100.0 * std::sin(3.141592653589793 * (i - 60) / 90.0);
  for (int i = 150; i < 152; ++i) v[i] = 2.0;
  for (int i = 152; i < 216; ++i) v[i] = 40.0 * std::sin(3.141592653589793 * (i - 151) / 65.0);
  // Below 10 from 148 (100·sin(π·88/90) = 6.98) to 156 (40·sin(π·5/65) = 9.57): 9 samples < 12.
  MovementSegmentation seg = detect_movement(v, 120.0);
  ASSERT_TRUE(seg);
  EXPECT_EQ(seg.events.onset, 63u);   // first sample ≥ 10 (100·sin(π·3/90) = 10.45)
  EXPECT_EQ(seg.events.peak, 105u);
  EXPECT_EQ(seg.events.offset, 211u); // the second sub-movement's tail: 40·sin(π·60/65) = 9.57
  // With no minimum durations the twitch and the dip win.
  MovementOptions o;
  o.min_above_s = 0.0;
  o.min_below_s = 0.0;
  seg = detect_movement(v, 120.0, o);
  ASSERT_TRUE(seg);
  EXPECT_EQ(seg.events.onset, 20u);
  EXPECT_EQ(seg.events.offset, 148u);
}

TEST(Segmentation, ClosureThresholdIsRaisedUntilFound) {
  // The hand's angular speed never drops below 4.5 % of its peak: found at 5 %.
  std::vector<double> speed(200, 0.0), hand(200, 0.0);
  for (int i = 40; i < 120; ++i) speed[i] = 50.0 * std::sin(3.141592653589793 * (i - 40) / 80.0);
  for (int i = 0; i < 200; ++i) hand[i] = 4.5 + 95.5 * std::exp(-std::pow((i - 90) / 20.0, 2));
  const MovementSegmentation seg = detect_movement(speed, 120.0);
  ASSERT_TRUE(seg);
  const ClosureDetection c = detect_closure(hand, seg.events, 120.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c.threshold_fraction, 0.05, 1e-15);
  EXPECT_NEAR(c.peak_angular_speed, 100.0, 1e-12);
  EXPECT_LT(hand[c.index], 0.05 * 100.0);
  EXPECT_GE(hand[c.index - 1], 0.05 * 100.0);
  // Capped at 4 %: not found.
  ClosureOptions o;
  o.max_fraction = 0.04;
  const ClosureDetection none = detect_closure(hand, seg.events, 120.0, o);
  EXPECT_FALSE(none);
  EXPECT_FALSE(none.detail.empty());
}

TEST(Segmentation, ClosureSearchStartsAtPeakSpeed) {
  // A pause of the hand before peak wrist speed is not a closure.
  std::vector<double> speed(200, 0.0), hand(200, 50.0);
  for (int i = 40; i < 120; ++i) speed[i] = 50.0 * std::sin(3.141592653589793 * (i - 40) / 80.0);
  for (int i = 60; i < 65; ++i) hand[i] = 0.0;  // before the peak at 80
  for (int i = 130; i < 200; ++i) hand[i] = 0.1;
  const MovementSegmentation seg = detect_movement(speed, 120.0);
  ASSERT_TRUE(seg);
  const ClosureDetection c = detect_closure(hand, seg.events, 120.0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c.index, 130u);
}

TEST(Segmentation, Outcomes) {
  EXPECT_EQ(detect_movement({}, 120.0).status, MovementStatus::no_movement);
  EXPECT_EQ(detect_movement(std::vector<double>(100, 0.0), 120.0).status, MovementStatus::no_movement);
  MovementOptions slow;
  slow.min_peak_speed = 5.0;
  std::vector<double> v(100, 0.0);
  for (int i = 30; i < 60; ++i) v[i] = 4.0;
  EXPECT_EQ(detect_movement(v, 120.0, slow).status, MovementStatus::no_movement);
  EXPECT_EQ(detect_movement(v, 120.0).status, MovementStatus::ok);
  std::vector<double> late(100, 0.0);
  for (int i = 0; i < 40; ++i) late[i] = 50.0 - i;
  EXPECT_EQ(detect_movement(late, 120.0).status, MovementStatus::movement_at_start);
  std::vector<double> unfinished(100, 0.0);
  for (int i = 30; i < 100; ++i) unfinished[i] = 10.0 + i;
  const MovementSegmentation u = detect_movement(unfinished, 120.0);
  EXPECT_EQ(u.status, MovementStatus::no_offset);
  EXPECT_EQ(u.events.onset, 30u);
  std::vector<double> spike(100, 0.0);
  spike[50] = 100.0;
  EXPECT_EQ(detect_movement(spike, 120.0).status, MovementStatus::no_movement);
}

TEST(Segmentation, BadParametersThrow) {
  EXPECT_THROW(detect_movement({1.0}, 0.0), garrt::InvalidArgument);
  MovementOptions o;
  o.threshold_fraction = 1.5;
  EXPECT_THROW(detect_movement({1.0}, 120.0, o), garrt::InvalidArgument);
  MovementEvents e;
  e.onset = 5, e.peak = 3, e.offset = 8;
  EXPECT_THROW(detect_closure(std::vector<double>(10, 1.0), e, 120.0), garrt::InvalidArgument);
  e.onset = 1, e.peak = 3, e.offset = 10;
  EXPECT_THROW(detect_closure(std::vector<double>(10, 1.0), e, 120.0), garrt::InvalidArgument);
}

}  // namespace
