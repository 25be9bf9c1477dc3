// Tests of the safety arbiter's glove-gap ramp, with explicit times: a gap up to 60 ms changes
// nothing, a longer one scales the velocity down to exactly zero at 130 ms (so the 50 Hz tick sends
// zero within 150 ms), the next frame restores it at once; staleness and the stale action as before.
#include <gtest/gtest.h>

#include <cmath>

#include "g2u/safety_arbiter.hpp"

namespace g2u {
namespace {

constexpr TimeUs kMs = 1000;
constexpr TimeUs kT0 = 10'000 * kMs;  // arrival time of the last frame

Telemetry flying(TimeUs now_us, double alt_m = 2.0) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.pos_ned_m = {0, 0, -alt_m};
  return t;
}

/// A frame that arrived at frame_now_us asking for 3 m/s forward, -1 m/s right, 20 deg/s yaw.
SafetyInput frame_at(TimeUs frame_now_us, double step_m = 0.0) {
  SafetyInput in;
  in.has_intent = true;
  in.intent.forward_m_s = 3.0;
  in.intent.right_m_s = -1.0;
  in.intent.yaw_rate_deg_s = 20.0;
  in.intent.altitude_step_m = step_m;
  in.intent.motion_requested = true;
  in.glove_t_us = static_cast<std::uint64_t>(frame_now_us) + 4242;
  in.frame_now_us = frame_now_us;
  in.reference_set = true;
  return in;
}

/// The arbiter's decision `gap` after the frame arrived (a fresh arbiter that saw the frame at once).
SafetyOutput after_gap(TimeUs gap, const SafetyArbiterParams& p = {}) {
  SafetyArbiter sa(p);
  const SafetyInput in = frame_at(kT0);
  sa.update(in, flying(kT0), kT0);
  return sa.update(in, flying(kT0 + gap), kT0 + gap);
}

bool same_command(const FlightCommand& a, const FlightCommand& b) {
  return a.forward_m_s == b.forward_m_s && a.right_m_s == b.right_m_s &&
         a.yaw_rate_deg_s == b.yaw_rate_deg_s && a.down_m_s == b.down_m_s &&
         a.altitude_target_m == b.altitude_target_m && a.motion_enabled == b.motion_enabled &&
         a.glove_fresh == b.glove_fresh;
}

TEST(SafetyArbiterGap, DefaultsAreTheDocumentedOnes) {
  const SafetyArbiterParams p;
  EXPECT_EQ(p.ramp_after_ms, 60.0);   // 12 frames at 200 Hz
  EXPECT_EQ(p.zero_after_ms, 130.0);  // + one 20 ms tick = 150 ms
  EXPECT_EQ(p.stale_after_ms, 250.0);
}

TEST(SafetyArbiterGap, Gap40msChangesNothingAtAll) {
  const SafetyOutput at_frame = after_gap(0);
  for (TimeUs gap : {1 * kMs, 20 * kMs, 40 * kMs, 59 * kMs, 60 * kMs}) {
    const SafetyOutput o = after_gap(gap);
    EXPECT_TRUE(same_command(o.command, at_frame.command)) << gap;
    EXPECT_EQ(o.command.forward_m_s, 3.0) << gap;  // bit for bit, not "close"
    EXPECT_EQ(o.command.right_m_s, -1.0) << gap;
    EXPECT_EQ(o.command.yaw_rate_deg_s, 20.0) << gap;
    EXPECT_FALSE(o.alarms.glove_gap) << gap;
    EXPECT_FALSE(o.alarms.glove_stale) << gap;
    EXPECT_EQ(o.alarms.gap_scale, 1.0) << gap;
  }
}

TEST(SafetyArbiterGap, Gap100msIsRampedNotZero) {
  const SafetyOutput o = after_gap(100 * kMs);
  const double k = (130.0 - 100.0) / (130.0 - 60.0);
  EXPECT_DOUBLE_EQ(o.alarms.gap_scale, k);
  EXPECT_DOUBLE_EQ(o.command.forward_m_s, 3.0 * k);
  EXPECT_DOUBLE_EQ(o.command.right_m_s, -1.0 * k);
  EXPECT_DOUBLE_EQ(o.command.yaw_rate_deg_s, 20.0 * k);
  EXPECT_GT(o.command.forward_m_s, 0.0);
  EXPECT_TRUE(o.alarms.glove_gap);
  EXPECT_FALSE(o.alarms.glove_stale);  // not stale: no alarm, motion stays enabled
  EXPECT_TRUE(o.command.motion_enabled);
  EXPECT_TRUE(o.command.glove_fresh);
  // The ramp falls monotonically from 60 to 130 ms.
  double previous = 3.0;
  for (TimeUs gap = 61 * kMs; gap < 130 * kMs; gap += kMs) {
    const double f = after_gap(gap).command.forward_m_s;
    EXPECT_LT(f, previous) << gap;
    EXPECT_GT(f, 0.0) << gap;
    previous = f;
  }
}

TEST(SafetyArbiterGap, Gap150msIsExactlyZero) {
  for (TimeUs gap : {130 * kMs, 140 * kMs, 150 * kMs, 249 * kMs, 250 * kMs}) {
    const SafetyOutput o = after_gap(gap);
    EXPECT_EQ(o.command.forward_m_s, 0.0) << gap;
    EXPECT_EQ(o.command.right_m_s, 0.0) << gap;
    EXPECT_EQ(o.command.yaw_rate_deg_s, 0.0) << gap;
    EXPECT_FALSE(std::signbit(o.command.right_m_s)) << gap;  // +0, not -0 from -1 * 0
    EXPECT_EQ(o.alarms.gap_scale, 0.0) << gap;
    EXPECT_TRUE(o.alarms.glove_gap) << gap;
    EXPECT_FALSE(o.alarms.glove_stale) << gap;
    EXPECT_TRUE(o.command.motion_enabled) << gap;  // altitude hold continues
  }
  // Beyond stale_after_ms: stale as before (motion disabled, alarm), gap_scale 0, glove_gap off.
  const SafetyOutput stale = after_gap(251 * kMs);
  EXPECT_TRUE(stale.alarms.glove_stale);
  EXPECT_FALSE(stale.alarms.glove_gap);
  EXPECT_EQ(stale.alarms.gap_scale, 0.0);
  EXPECT_FALSE(stale.command.motion_enabled);
  EXPECT_EQ(stale.command.forward_m_s, 0.0);
}

TEST(SafetyArbiterGap, The50HzTickSendsZeroWithin150msWhateverItsPhase) {
  for (TimeUs phase = 0; phase < 20 * kMs; phase += 500) {
    SafetyArbiter sa;
    const SafetyInput in = frame_at(kT0);
    sa.update(in, flying(kT0), kT0);
    TimeUs zero_at = -1;
    for (TimeUs now = kT0 + phase; now <= kT0 + 300 * kMs && zero_at < 0; now += 20 * kMs) {
      if (sa.update(in, flying(now), now).command.forward_m_s == 0.0) zero_at = now - kT0;
    }
    EXPECT_GE(zero_at, 130 * kMs) << phase;
    EXPECT_LE(zero_at, 150 * kMs) << phase;
  }
}

TEST(SafetyArbiterGap, FramesBackRestoreTheCommandAtOnce) {
  for (TimeUs gap : {100 * kMs, 140 * kMs, 400 * kMs}) {
    SafetyArbiter sa;
    const SafetyOutput before = sa.update(frame_at(kT0), flying(kT0), kT0);
    sa.update(frame_at(kT0), flying(kT0 + gap - kMs), kT0 + gap - kMs);  // in the gap
    const SafetyOutput back = sa.update(frame_at(kT0 + gap), flying(kT0 + gap), kT0 + gap);
    EXPECT_EQ(back.command.forward_m_s, before.command.forward_m_s) << gap;
    EXPECT_EQ(back.command.right_m_s, before.command.right_m_s) << gap;
    EXPECT_EQ(back.command.yaw_rate_deg_s, before.command.yaw_rate_deg_s) << gap;
    EXPECT_TRUE(back.command.motion_enabled) << gap;
    EXPECT_FALSE(back.alarms.glove_gap) << gap;
    EXPECT_FALSE(back.alarms.glove_stale) << gap;
    EXPECT_EQ(back.alarms.gap_scale, 1.0) << gap;
  }
}

TEST(SafetyArbiterGap, AltitudeHoldAndStepsAreNotScaled) {
  SafetyArbiter sa;
  const SafetyInput in = frame_at(kT0, 0.5);  // one altitude step up at the frame
  const SafetyOutput at = sa.update(in, flying(kT0, 2.0), kT0);
  EXPECT_EQ(at.command.altitude_target_m, 2.5);
  EXPECT_DOUBLE_EQ(at.command.down_m_s, -0.5);
  for (TimeUs gap : {100 * kMs, 140 * kMs}) {
    const SafetyOutput o = sa.update(in, flying(kT0 + gap, 2.0), kT0 + gap);
    EXPECT_EQ(o.command.altitude_target_m, 2.5) << gap;  // the step is applied once, kept
    EXPECT_DOUBLE_EQ(o.command.down_m_s, -0.5) << gap;   // altitude hold is not ramped
  }
}

TEST(SafetyArbiterGap, LimitsApplyBeforeTheRamp) {
  SafetyArbiter sa;
  SafetyInput in = frame_at(kT0);
  in.intent.forward_m_s = 10.0;
  in.intent.right_m_s = 0.0;
  sa.update(in, flying(kT0), kT0);
  const SafetyOutput o = sa.update(in, flying(kT0 + 95 * kMs), kT0 + 95 * kMs);
  EXPECT_DOUBLE_EQ(o.command.forward_m_s, 4.0 * 0.5);  // limited to 4 m/s, then halfway down the ramp
  EXPECT_TRUE(o.alarms.limited);
}

TEST(SafetyArbiterGap, StaleAlarmAndStaleActionStillWork) {
  SafetyArbiterParams p;
  p.stale_action = StaleAction::land;
  SafetyArbiter sa(p);
  const SafetyInput last = frame_at(0);
  int edges = 0;
  for (TimeUs now = 0; now <= 5000 * kMs; now += 20 * kMs) {
    const SafetyOutput o = sa.update(last, flying(now), now);
    EXPECT_EQ(o.alarms.glove_stale, now > 250 * kMs) << now;
    EXPECT_EQ(o.alarms.glove_gap, now > 60 * kMs && now <= 250 * kMs) << now;
    EXPECT_EQ(o.alarms.stale_action_requested, now > 3000 * kMs) << now;
    EXPECT_EQ(o.alarms.stale_action, StaleAction::land);
    edges += o.alarms.stale_action_edge ? 1 : 0;
  }
  EXPECT_EQ(edges, 1);
}

TEST(SafetyArbiterGap, RampEqualToStaleIsTheOldRule) {
  SafetyArbiterParams p;
  p.ramp_after_ms = p.zero_after_ms = p.stale_after_ms = 250.0;
  for (TimeUs gap : {0 * kMs, 100 * kMs, 200 * kMs, 250 * kMs}) {
    const SafetyOutput o = after_gap(gap, p);
    EXPECT_EQ(o.command.forward_m_s, 3.0) << gap;
    EXPECT_FALSE(o.alarms.glove_gap) << gap;
  }
  EXPECT_EQ(after_gap(251 * kMs, p).command.forward_m_s, 0.0);
  // A step (ramp == zero): full up to the gap, zero after it.
  p.ramp_after_ms = p.zero_after_ms = 100.0;
  EXPECT_EQ(after_gap(100 * kMs, p).command.forward_m_s, 3.0);
  EXPECT_EQ(after_gap(100 * kMs + 1, p).command.forward_m_s, 0.0);
}

TEST(SafetyArbiterGap, GapScaleIsAPureFunctionOfTheArrivalTime) {
  const SafetyArbiterParams p;
  const SafetyInput in = frame_at(kT0);
  EXPECT_EQ(SafetyArbiter::gap_scale(in, kT0 + 60 * kMs, p), 1.0);
  EXPECT_DOUBLE_EQ(SafetyArbiter::gap_scale(in, kT0 + 95 * kMs, p), 0.5);
  EXPECT_EQ(SafetyArbiter::gap_scale(in, kT0 + 130 * kMs, p), 0.0);
  EXPECT_EQ(SafetyArbiter::gap_scale(in, kT0 - 10 * kMs, p), 1.0);  // clock step back: fresh as before
  EXPECT_EQ(SafetyArbiter::gap_scale(SafetyInput{}, kT0, p), 0.0);  // no intent yet
  // The glove's own clock does not matter: only the arrival time (frame_now_us).
  SafetyInput shifted = in;
  shifted.glove_t_us += 123'456'789;
  EXPECT_EQ(SafetyArbiter::gap_scale(shifted, kT0 + 100 * kMs, p),
            SafetyArbiter::gap_scale(in, kT0 + 100 * kMs, p));
}

}  // namespace
}  // namespace g2u
