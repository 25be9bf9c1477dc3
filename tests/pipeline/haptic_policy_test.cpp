// Tests of the haptic policy: graded levels, hysteresis, minimum on-time, link lost, refresh.
#include "g2u/haptic_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace g2u {
namespace {

constexpr TimeUs kMs = 1000;

Telemetry at_speed(TimeUs now_us, double speed_m_s) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.vel_ned_m_s = {speed_m_s * 0.6, speed_m_s * 0.8, -0.5};  // vertical speed does not count
  return t;
}

TEST(HapticPolicy, LevelsRiseAtEachThresholdAndFallWithHysteresis) {
  HapticPolicy hp;
  struct Change {
    double speed;
    int level;
  };
  std::vector<Change> changes;
  int level = 0;
  TimeUs now = 0;
  const auto feed = [&](double v) {
    const HapticDecision d = hp.update(at_speed(now, v), now);
    if (d.speed_level != level) changes.push_back({v, d.speed_level});
    level = d.speed_level;
    now += 50 * kMs;  // slow ramp: the minimum on-time never holds a level here
  };
  for (int k = 0; k <= 400; ++k) feed(0.01 * k);  // 0 -> 4 m/s
  for (int k = 400; k >= 0; --k) feed(0.01 * k);  // 4 -> 0 m/s
  const Change expected[] = {{1.50, 1}, {2.50, 2}, {3.50, 3}, {3.29, 2}, {2.29, 1}, {1.29, 0}};
  ASSERT_EQ(changes.size(), std::size(expected));
  for (std::size_t i = 0; i < changes.size(); ++i) {
    EXPECT_NEAR(changes[i].speed, expected[i].speed, 1e-9) << i;
    EXPECT_EQ(changes[i].level, expected[i].level) << i;
  }
}

TEST(HapticPolicy, MinimumOnTimeIsHonoured) {
  struct Case {
    double burst_speed;
    TimeUs burst_ms;
    int level;
    TimeUs off_at_ms;
  };
  // A short burst above a threshold, then speed 0, updates every 10 ms: the level shows for 300 ms.
  const Case cases[] = {{2.0, 20, 1, 300}, {3.0, 50, 2, 300}, {5.0, 10, 3, 300}, {2.0, 500, 1, 500}};
  for (const Case& c : cases) {
    HapticPolicy hp;
    TimeUs off_at = -1;
    for (TimeUs t = 0; t <= 1000 * kMs; t += 10 * kMs) {
      const double v = t < c.burst_ms * kMs ? c.burst_speed : 0.0;
      const HapticDecision d = hp.update(at_speed(t, v), t);
      if (t == 0) {
        EXPECT_EQ(d.speed_level, c.level);
        EXPECT_TRUE(d.send);
      }
      if (d.speed_level == 0 && off_at < 0) {
        off_at = t;
        EXPECT_TRUE(d.send);  // the change to off is sent
        EXPECT_EQ(d.cue.pattern, HapticPattern::off);
      }
    }
    EXPECT_EQ(off_at, c.off_at_ms * kMs) << c.burst_speed;
  }
}

TEST(HapticPolicy, NoChatterAroundAThreshold) {
  HapticPolicy hp;
  int changes = 0, level = 0;
  for (TimeUs t = 0; t <= 10'000 * kMs; t += 10 * kMs) {
    const double v = 1.5 + 0.15 * std::sin(2 * kPi * 3.0 * static_cast<double>(t) * 1e-6);
    const HapticDecision d = hp.update(at_speed(t, v), t);
    changes += d.speed_level != level ? 1 : 0;
    level = d.speed_level;
  }
  EXPECT_EQ(changes, 1);  // 0 -> 1 once, then held inside the hysteresis band
  EXPECT_EQ(level, 1);
}

TEST(HapticPolicy, CuesGrowWithLevelAndLinkLostIsDistinct) {
  HapticPolicy hp;
  double last = 0.0;
  for (int level = 1; level <= 3; ++level) {
    const HapticCue c = hp.cue_of(level);
    EXPECT_EQ(c.level, level);
    EXPECT_GT(c.intensity, last);
    EXPECT_EQ(c.ttl_ms, 600u);
    last = c.intensity;
  }
  EXPECT_EQ(hp.cue_of(1).pattern, HapticPattern::pulse);
  EXPECT_EQ(hp.cue_of(2).pattern, HapticPattern::pulse);
  EXPECT_LT(hp.cue_of(2).period_ms, hp.cue_of(1).period_ms);
  EXPECT_EQ(hp.cue_of(3).pattern, HapticPattern::continuous);
  const HapticCue lost = hp.cue_of(kHapticLinkLostLevel);
  EXPECT_EQ(lost.level, 4);
  EXPECT_FALSE(same_cue(lost, hp.cue_of(3)));
  EXPECT_EQ(lost.pattern, HapticPattern::pulse);
  EXPECT_LT(lost.period_ms, hp.cue_of(2).period_ms);

  struct Step {
    TimeUs t_ms;
    TimeUs tel_ms;
    bool link_ok;
    double speed;
    int cue_level;
  };
  const Step steps[] = {{0, 0, true, 3.0, 2},
                        {100, 100, false, 3.0, 4},
                        {200, 200, true, 0.5, 0},
                        {300, 300, true, 4.0, 3},
                        {2000, 300, true, 4.0, 4} /* telemetry 1.7 s old */,
                        {2100, 2100, true, 4.0, 3}};
  HapticPolicy seq;
  for (const Step& s : steps) {
    Telemetry t = at_speed(s.tel_ms * kMs, s.speed);
    t.link_ok = s.link_ok;
    const HapticDecision d = seq.update(t, s.t_ms * kMs);
    EXPECT_EQ(d.cue.level, s.cue_level) << s.t_ms;
    EXPECT_EQ(d.link_lost, s.cue_level == 4) << s.t_ms;
  }
}

TEST(HapticPolicy, RefreshKeepsALiveCueWithinTtl) {
  HapticPolicy hp;
  std::vector<TimeUs> sends;
  for (TimeUs t = 0; t <= 3000 * kMs; t += 40 * kMs) {
    const double v = t < 2000 * kMs ? 2.0 : 0.0;
    if (hp.update(at_speed(t, v), t).send) sends.push_back(t);
  }
  ASSERT_GE(sends.size(), 3u);
  EXPECT_EQ(sends.front(), 0);
  for (std::size_t i = 1; i < sends.size(); ++i) {
    EXPECT_LE(sends[i] - sends[i - 1], 340 * kMs);  // ttl/2 = 300 ms, on a 40 ms timer
  }
  // After the change to off at 2.0 s (on-time long satisfied), nothing more is sent.
  EXPECT_EQ(sends.back(), 2000 * kMs);
  // Off from the start sends nothing.
  HapticPolicy idle;
  for (TimeUs t = 0; t <= 1000 * kMs; t += 40 * kMs) EXPECT_FALSE(idle.update(at_speed(t, 0.3), t).send);
}

TEST(HapticPolicy, NonFiniteSpeedKeepsTheLevel) {
  HapticPolicy hp;
  hp.update(at_speed(0, 2.7), 0);
  Telemetry bad = at_speed(10 * kMs, 0.0);
  bad.vel_ned_m_s.x = std::numeric_limits<double>::quiet_NaN();
  const HapticDecision d = hp.update(bad, 10 * kMs);
  EXPECT_EQ(d.speed_level, 2);
  EXPECT_EQ(hp.state().rejected, 1u);
}

GeofenceParams warehouse_fence() {
  GeofenceParams g;
  g.enabled = true;
  g.min_ned_m = {-10.0, -20.0, -8.0};  // ceiling 8 m
  g.max_ned_m = {30.0, 20.0, 0.0};
  g.margin_m = 3.0;
  return g;
}

TEST(Geofence, NearestSideAndSignedDistance) {
  const GeofenceParams g = warehouse_fence();
  BoundsCheck b = check_bounds(g, {10.0, 0.0, -2.0});  // middle, 2 m up
  EXPECT_EQ(b.state, BoundsState::inside);
  EXPECT_STREQ(b.side, "ceiling");  // 6 m below the ceiling; 20 m from every side
  EXPECT_DOUBLE_EQ(b.distance_m, 6.0);

  b = check_bounds(g, {28.5, 0.0, -2.0});
  EXPECT_EQ(b.state, BoundsState::near);
  EXPECT_STREQ(b.side, "north");
  EXPECT_DOUBLE_EQ(b.distance_m, 1.5);

  b = check_bounds(g, {10.0, -21.0, -2.0});
  EXPECT_EQ(b.state, BoundsState::outside);
  EXPECT_STREQ(b.side, "west");
  EXPECT_DOUBLE_EQ(b.distance_m, -1.0);

  b = check_bounds(g, {30.0, 0.0, -2.0});  // on the fence, where the simulator stops a UAV
  EXPECT_EQ(b.state, BoundsState::outside);
  EXPECT_DOUBLE_EQ(b.distance_m, 0.0);

  b = check_bounds(g, {10.0, 0.0, -7.5});
  EXPECT_EQ(b.state, BoundsState::near);
  EXPECT_STREQ(b.side, "ceiling");

  // The ground is not a fence: a landed UAV far from the sides is inside.
  EXPECT_EQ(check_bounds(g, {10.0, 0.0, 0.0}).state, BoundsState::inside);
}

TEST(Geofence, OffWithoutAFenceOrAPosition) {
  EXPECT_EQ(check_bounds(GeofenceParams{}, {1e6, 0.0, 0.0}).state, BoundsState::off);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_bounds(warehouse_fence(), {nan, 0.0, 0.0}).state, BoundsState::off);
}

TEST(HapticPolicy, GeofenceCueOverridesSpeedAndYieldsToLinkLost) {
  HapticPolicyParams p;
  p.geofence = warehouse_fence();
  HapticPolicy hp(p);
  Telemetry t = at_speed(0, 4.0);  // level 3 by speed
  t.pos_ned_m = {10.0, 0.0, -2.0};
  HapticDecision d = hp.update(t, 0);
  EXPECT_EQ(d.cue.level, 3);
  EXPECT_EQ(d.bounds.state, BoundsState::inside);

  t.now_us = 100 * kMs;
  t.pos_ned_m = {29.0, 0.0, -2.0};  // 1 m from the north side
  d = hp.update(t, t.now_us);
  EXPECT_EQ(d.cue.level, kHapticBoundsLevel);
  EXPECT_EQ(d.cue.pattern, HapticPattern::pulse);
  EXPECT_EQ(d.cue.period_ms, 200u);
  EXPECT_TRUE(d.send);
  EXPECT_EQ(d.speed_level, 3);  // the speed level is still followed underneath

  t.now_us = 200 * kMs;
  t.pos_ned_m = {31.0, 0.0, -2.0};  // beyond it
  d = hp.update(t, t.now_us);
  EXPECT_EQ(d.bounds.state, BoundsState::outside);
  EXPECT_EQ(d.cue.level, kHapticBoundsLevel);

  t.now_us = 300 * kMs;
  t.link_ok = false;
  d = hp.update(t, t.now_us);
  EXPECT_EQ(d.cue.level, kHapticLinkLostLevel);
  EXPECT_EQ(d.bounds.state, BoundsState::off);

  t.now_us = 400 * kMs;
  t.link_ok = true;
  t.pos_ned_m = {10.0, 0.0, -2.0};  // back inside: the speed level again
  d = hp.update(t, t.now_us);
  EXPECT_EQ(d.bounds.state, BoundsState::inside);
  EXPECT_EQ(d.cue.level, 3);
}

TEST(HapticPolicy, OnTheGroundAFenceIsNoDanger) {
  HapticPolicyParams p;
  p.geofence = warehouse_fence();
  HapticPolicy hp(p);
  Telemetry t = at_speed(0, 0.0);
  t.landed = LandedState::on_ground;
  t.pos_ned_m = {29.5, 0.0, 0.0};  // 0.5 m from the north side, landed
  HapticDecision d = hp.update(t, 0);
  EXPECT_EQ(d.bounds.state, BoundsState::inside);
  EXPECT_DOUBLE_EQ(d.bounds.distance_m, 0.5);  // the distance is still told
  EXPECT_EQ(d.cue.level, 0);
  t.now_us = 100 * kMs;
  t.landed = LandedState::in_air;
  t.pos_ned_m.z = -1.0;
  d = hp.update(t, t.now_us);
  EXPECT_EQ(d.bounds.state, BoundsState::near);
  EXPECT_EQ(d.cue.level, kHapticBoundsLevel);
}

TEST(HapticPolicy, NoGeofenceNoBoundsCue) {
  HapticPolicy hp;  // default: no fence
  Telemetry t = at_speed(0, 0.0);
  t.pos_ned_m = {1e4, 1e4, -1e3};
  const HapticDecision d = hp.update(t, 0);
  EXPECT_EQ(d.bounds.state, BoundsState::off);
  EXPECT_EQ(d.cue.level, 0);
}

}  // namespace
}  // namespace g2u
