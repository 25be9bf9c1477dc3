// Tests of the reference pose: attitude signs, Reset pose, Zero-back, Finger Lock.
#include "g2u/reference_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace g2u {
namespace {

ReferencePoseInput input(std::uint64_t t_us, Quat q, Vec3 rate = {}, std::uint32_t btn = 0) {
  ReferencePoseInput in;
  in.t_us = t_us;
  in.wrist_q = q;
  in.wrist_rate_deg_s = rate;
  in.btn = btn;
  return in;
}

Quat deg_about(Vec3 axis, double deg) { return from_axis_angle(axis, deg * kDegToRad); }

// Explicit quaternions (hand -> earth ENU) against the mapping signs of docs/gestures.md ("Frames and
// signs").
TEST(ReferencePose, AttitudeSignsFromExplicitQuaternions) {
  struct Case {
    const char* what;
    Quat ref, q;
    double forward, right, yaw_left;
  };
  const double c10 = 0.98480775301220802, s10 = 0.17364817766693033;  // cos, sin of 10 deg
  const double c45 = 0.70710678118654757;                             // 90 deg heading reference
  const Quat east{1, 0, 0, 0};
  const Quat north{c45, 0, 0, c45};
  const Case cases[] = {
      {"+20 deg about +y: fingertips down", east, {c10, 0, s10, 0}, 20, 0, 0},
      {"-20 deg about +y: fingertips up", east, {c10, 0, -s10, 0}, -20, 0, 0},
      {"+20 deg about +x: right side down", east, {c10, s10, 0, 0}, 0, 20, 0},
      {"+20 deg about +z: counter-clockwise", east, {c10, 0, 0, s10}, 0, 0, 20},
      {"facing north, fingertips down", north, north * Quat{c10, 0, s10, 0}, 20, 0, 0},
      {"facing north, right side down", north, north * Quat{c10, s10, 0, 0}, 0, 20, 0},
      {"facing north, turned clockwise", north, north * Quat{c10, 0, 0, -s10}, 0, 0, -20},
  };
  for (const Case& c : cases) {
    ReferencePose rp;
    rp.set_reference(c.ref);
    const HandPose p = rp.update(input(1000, c.q));
    EXPECT_NEAR(p.tilt_forward_deg, c.forward, 1e-9) << c.what;
    EXPECT_NEAR(p.tilt_right_deg, c.right, 1e-9) << c.what;
    EXPECT_NEAR(p.yaw_left_deg, c.yaw_left, 1e-9) << c.what;
    EXPECT_TRUE(p.reference_set);
  }
  // The physical meaning, checked in the earth frame (reference east, hand flat).
  const Vec3 fingertip = rotate(Quat{c10, 0, s10, 0}, Vec3{1, 0, 0});
  EXPECT_LT(fingertip.z, 0.0);  // fingertips point down
  const Vec3 left = rotate(Quat{c10, s10, 0, 0}, Vec3{0, 1, 0});
  EXPECT_GT(left.z, 0.0);  // left side up = right side down
  const Vec3 ccw = rotate(Quat{c10, 0, 0, s10}, Vec3{1, 0, 0});
  EXPECT_GT(ccw.y, 0.0);  // fingertips swing from east toward north: counter-clockwise from above
}

TEST(ReferencePose, ButtonRisingEdgeAndRequestCaptureTheReference) {
  const Quat a{};
  const Quat b = deg_about({0, 1, 0}, 15);
  const Quat c = deg_about({1, 0, 0}, -25);
  struct Step {
    std::uint64_t t_us;
    Quat q;
    std::uint32_t btn;
    bool request;
    bool ref_set;
    double forward;
  };
  const Step steps[] = {
      {10'000, a, 1, false, false, 0},  // held at start: baseline, not a press
      {20'000, b, 0, false, false, 0},  {30'000, b, 1, false, true, 0},  // rising edge: reference = b
      {40'000, a, 1, false, true, -15},  // still held: no new capture; level is 15 deg "up" from b
      {50'000, c, 3, false, true, -15},  // bit 1 changes, bit 0 held: no capture
      {60'000, c, 0, true, true, 0},     // console request: reference = c
  };
  ReferencePose rp;
  for (const Step& s : steps) {
    ReferencePoseInput in = input(s.t_us, s.q, {}, s.btn);
    in.reset_requested = s.request;
    const HandPose p = rp.update(in);
    EXPECT_EQ(p.reference_set, s.ref_set) << s.t_us;
    if (s.ref_set) {
      EXPECT_NEAR(p.tilt_forward_deg, s.forward, 1e-6) << s.t_us;
    }
  }
  EXPECT_EQ(rp.state().counters.resets, 2u);
}

TEST(ReferencePose, ZeroBackPullsSlowlyOnlyWhenStillNearNeutralAndNotMoving) {
  struct Case {
    const char* what;
    double yaw_deg;  // constant offset from the reference
    Vec3 rate;       // wrist gyro
    bool motion_requested;
    double expect_after_deg;  // yaw_left after 3 s
  };
  // Quasi-static after 0.5 s, then 2.5 s at <= 0.5 deg/s: 1.25 deg of pull at most.
  const Case cases[] = {
      {"still near neutral", 2.0, {0.5, -0.5, 0.2}, false, 0.75},
      {"small offset is cancelled and stays", 1.0, {}, false, 0.0},
      {"moving hand", 2.0, {4.0, 0, 0}, false, 2.0},
      {"outside the zero-back angle", 4.0, {}, false, 4.0},
      {"intent requests motion", 2.0, {}, true, 2.0},
  };
  for (const Case& c : cases) {
    ReferencePose rp;
    rp.set_reference(Quat{});
    const Quat q = deg_about({0, 0, 1}, c.yaw_deg);
    HandPose p;
    double prev = c.yaw_deg;
    for (std::uint64_t t = 0; t <= 3'000'000u; t += 10'000) {
      ReferencePoseInput in = input(t, q, c.rate);
      in.motion_requested = c.motion_requested;
      p = rp.update(in);
      EXPECT_LE(prev - p.yaw_left_deg, 0.5 * 0.01 + 1e-9) << c.what << " rate bound at " << t;
      prev = p.yaw_left_deg;
    }
    EXPECT_NEAR(p.yaw_left_deg, c.expect_after_deg, 0.02) << c.what;
  }
}

TEST(ReferencePose, QuasiStaticNeedsTheMinimumStillTime) {
  // 10 ms frames at 0.5 deg/s; a one-frame 5 deg/s blip at 300 ms (tremor-like: not movement); the
  // hand moves at 5 deg/s from 510 to 810 ms; frames stop from 1.52 s to 2.0 s (gap > max_dt).
  // The still test judges the rate after two 2 Hz first-order stages: above 3 deg/s from 650 ms
  // to 900 ms (computed from a = 1 - exp(-2 pi 2 Hz 10 ms)), so quasi-static again 500 ms later.
  struct Check {
    std::uint64_t t_us;
    bool quasi_static;
  };
  const Check checks[] = {{0, false},         {490'000, false},   {500'000, true},    {640'000, true},
                          {650'000, false},   {900'000, false},   {1'400'000, false}, {1'410'000, true},
                          {2'000'000, false}, {2'490'000, false}, {2'500'000, true}};
  ReferencePose rp;
  std::uint64_t t = 0;
  for (const Check& c : checks) {
    HandPose p;
    for (; t <= c.t_us; t += 10'000) {
      if (t > 1'520'000 && t < 2'000'000) t = 2'000'000;
      const bool moving = (t >= 510'000 && t < 810'000) || t == 300'000;
      p = rp.update(input(t, Quat{}, moving ? Vec3{5, 0, 0} : Vec3{0.5, 0, 0}));
    }
    EXPECT_EQ(p.quasi_static, c.quasi_static) << c.t_us;
  }
}

TEST(ReferencePose, TremorAndBiasAreStillMovementIsNot) {
  // 3 s at 100 Hz; quasi-static at the end or not. Tremor: 0.2 deg at 9 Hz on every axis (11.3
  // deg/s peak, physiological), far above the 3 deg/s threshold before the low-pass.
  const double w = 2.0 * kPi * 9.0, tremor = 0.2 * w;  // deg/s peak
  struct Case {
    const char* what;
    Vec3 bias;           // added to the rate
    Vec3 bias_estimate;  // passed as wrist_bias_deg_s
    double move_deg_s;   // slow movement about x
    double wave_deg_s;   // 1 Hz waving about y, peak
    bool quasi_static;
  };
  const Case cases[] = {
      {"tremor and a small bias", {0, 0, -1.85}, {}, 0, 0, true},
      {"tremor, large bias, estimated", {2.5, 0, -2.5}, {2.5, 0, -2.5}, 0, 0, true},
      {"tremor, large bias, not estimated", {2.5, 0, -2.5}, {}, 0, 0, false},
      {"slow movement", {}, {}, 5.0, 0, false},
      {"waving the hand", {}, {}, 0, 20.0, false},
  };
  for (const Case& c : cases) {
    ReferencePose rp;
    HandPose p;
    for (std::uint64_t t = 0; t <= 3'000'000u; t += 10'000) {
      const double ts = static_cast<double>(t) * 1e-6;
      const Vec3 rate = Vec3{tremor * std::cos(w * ts), tremor * std::cos(1.07 * w * ts + 1.0),
                             tremor * std::cos(0.95 * w * ts + 2.0)} +
                        c.bias + Vec3{c.move_deg_s, c.wave_deg_s * std::sin(2.0 * kPi * ts), 0};
      ReferencePoseInput in = input(t, Quat{}, rate);
      in.wrist_bias_deg_s = c.bias_estimate;
      p = rp.update(in);
    }
    EXPECT_EQ(p.quasi_static, c.quasi_static) << c.what;
  }
}

TEST(ReferencePose, HeadingStepTurnsTheReferenceWithTheEstimator) {
  // The estimator turns its earth frame by +30 deg about up (a magnetometer alignment): the same
  // hand now reads 30 deg further counter-clockwise, and the relative attitude must not jump.
  const Quat ref = deg_about({0, 1, 0}, 2.0);
  const Quat hand = deg_about({0, 0, 1}, 3.0) * deg_about({1, 0, 0}, 1.0);
  const Quat turn = deg_about({0, 0, 1}, 30.0);
  ReferencePose rp;
  rp.set_reference(ref);
  const HandPose before = rp.update(input(10'000, hand));
  ReferencePoseInput in = input(20'000, turn * hand);
  in.heading_step_rad = 30.0 * kDegToRad;
  const HandPose after = rp.update(in);
  EXPECT_NEAR(after.yaw_left_deg, before.yaw_left_deg, 1e-9);
  EXPECT_NEAR(after.tilt_forward_deg, before.tilt_forward_deg, 1e-9);
  EXPECT_NEAR(after.tilt_right_deg, before.tilt_right_deg, 1e-9);
  EXPECT_EQ(rp.state().counters.heading_reanchors, 1u);
  // Without the step the same input is a 30 deg yaw (and the lock engages).
  ReferencePose plain;
  plain.set_reference(ref);
  plain.update(input(10'000, hand));
  const HandPose jumped = plain.update(input(20'000, turn * hand));
  EXPECT_GT(jumped.yaw_left_deg - before.yaw_left_deg, 29.0);
  EXPECT_TRUE(jumped.finger_lock);
  // No reference yet: nothing to turn, nothing counted.
  ReferencePose none;
  ReferencePoseInput first = input(10'000, hand);
  first.heading_step_rad = 0.5;
  none.update(first);
  EXPECT_EQ(none.state().counters.heading_reanchors, 0u);
}

TEST(ReferencePose, FingerLockWhileOutsideDeadzoneAndForTheHoldOff) {
  ReferencePose rp;  // deadzone 5 deg tilt / 8 deg yaw, hold-off 500 ms
  rp.set_reference(Quat{});
  struct Step {
    std::uint64_t t_us;
    Vec3 axis;
    double deg;
    bool lock;
  };
  const Step steps[] = {
      {0, {0, 1, 0}, 0, false},        {10'000, {0, 1, 0}, 4.9, false},  {20'000, {0, 1, 0}, 6, true},
      {30'000, {1, 0, 0}, -6, true},   {40'000, {0, 0, 1}, 7, true},     {529'000, {0, 0, 1}, 7, true},
      {530'000, {0, 0, 1}, 7, false},  {550'000, {0, 0, 1}, 9, true},    {560'000, {0, 1, 0}, 0, true},
      {1'049'000, {0, 1, 0}, 0, true}, {1'050'000, {0, 1, 0}, 0, false},
  };
  for (const Step& s : steps) {
    const HandPose p = rp.update(input(s.t_us, deg_about(s.axis, s.deg), {10, 0, 0}));
    EXPECT_EQ(p.finger_lock, s.lock) << s.t_us;
  }
}

TEST(ReferencePose, InvalidOrientationGivesNeutralLockedPose) {
  ReferencePose rp;
  rp.set_reference(Quat{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Quat bad[] = {{nan, 0, 0, 0}, {0.5, 0, 0, 0}, {2, 0, 0, 0}};
  std::uint64_t t = 0;
  for (const Quat& q : bad) {
    const HandPose p = rp.update(input(t += 10'000, q));
    EXPECT_TRUE(p.finger_lock);
    EXPECT_EQ(p.tilt_forward_deg, 0.0);
    EXPECT_EQ(p.yaw_left_deg, 0.0);
    EXPECT_FALSE(p.quasi_static);
  }
  EXPECT_EQ(rp.state().counters.rejected_q, 3u);
  // Without a reference there is no relative attitude and no lock.
  ReferencePose none;
  const HandPose p = none.update(input(0, deg_about({0, 1, 0}, 30)));
  EXPECT_FALSE(p.reference_set);
  EXPECT_EQ(p.tilt_forward_deg, 0.0);
  EXPECT_FALSE(p.finger_lock);
}

}  // namespace
}  // namespace g2u
